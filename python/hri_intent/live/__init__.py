"""The live system: people tracked over frames, potential intent with
engagement hysteresis, gestures, the robot's behaviour (thesis Ch. 4).

``system``: :class:`InteractionSystem`, one call per frame; ``tracker``:
person ids; ``engagement``: the engagement state machine; ``robot``: the
behaviour of Fig. 4.6 and robot back ends; ``runner``: a source through the
system into JSON-lines events; ``annotate``: the annotated video.
"""

from __future__ import annotations

from .engagement import EngagementConfig, EngagementState
from .robot import Behaviour, BehaviourConfig, CallbackRobot, ConsoleRobot, RecordingRobot, Robot
from .system import InteractionSystem, PersonState, SystemConfig
from .tracker import PersonTracker, track_people

__all__ = ["EngagementConfig", "EngagementState", "Behaviour", "BehaviourConfig", "CallbackRobot", "ConsoleRobot",
           "RecordingRobot", "Robot", "InteractionSystem", "PersonState", "SystemConfig", "PersonTracker", "track_people"]
