"""The live system: people tracked over frames, potential intent with
engagement hysteresis, gestures, the robot's behaviour (thesis Ch. 4).

``system``: :class:`InteractionSystem`, one call per frame; ``tracker``:
person ids; ``engagement``: the engagement state machine; ``robot``: the
behaviour of Fig. 4.6 and robot back ends; ``runner``: a source through the
system into JSON-lines events; ``annotate``: the annotated video.
"""

from __future__ import annotations

from .engagement import EngagementState
from .robot import Behaviour, CallbackRobot, ConsoleRobot, RecordingRobot, Robot
from .system import InteractionSystem, PersonState
from .tracker import PersonTracker, track_people

__all__ = [
    "EngagementState",
    "Behaviour",
    "CallbackRobot",
    "ConsoleRobot",
    "RecordingRobot",
    "Robot",
    "InteractionSystem",
    "PersonState",
    "PersonTracker",
    "track_people",
]
