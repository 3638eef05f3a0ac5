"""Engagement: potential intent smoothed over time with hysteresis.

The per-frame potential intent (thesis Sec. 3.3) flickers near the fused
threshold. As ROS4HRI's engagement node does, a person's state only changes
after the evidence has held for a while. Here the evidence is a level
``e`` in [0, 1] integrated over time (seconds, so independent of frame rate):
it rises by ``dt / engage_after_s`` on a frame with potential intent and
falls by ``dt / disengage_after_s`` on one without. A person becomes
``ENGAGED`` when ``e`` reaches 1 and ``DISENGAGED`` when it reaches 0; in
between the state is ``ENGAGING`` (rising, not yet engaged) or
``DISENGAGING`` (engaged, evidence falling). A frame gap longer than
``max_gap_s`` counts only ``max_gap_s``. :meth:`Engagement.restart` sets the
evidence of a person not yet engaged back to 0: the live system calls it (in
the core's pipeline) on a frame where that person's face is lost, and a scene
cut gives everybody a new id with a fresh engagement, so the second of
potential intent that engages is one unbroken look at the camera.
"""

from __future__ import annotations

from enum import Enum

from .. import _core
from ..config import EngagementConfig

__all__ = ["EngagementConfig", "EngagementState", "Engagement", "state_from_core"]


class EngagementState(str, Enum):
    UNKNOWN = "unknown"
    DISENGAGED = "disengaged"
    ENGAGING = "engaging"
    ENGAGED = "engaged"
    DISENGAGING = "disengaging"


def state_from_core(state: _core.EngagementState) -> EngagementState:
    return EngagementState(state.name)


class Engagement:
    """One person's engagement (the core's, hri_intent._core.Engagement); feed it each frame's potential intent."""

    def __init__(self, config: EngagementConfig | None = None):
        self.config = (config or EngagementConfig()).validate()
        self._core = _core.Engagement()
        self._params = self.config.core()

    @property
    def level(self) -> float:
        return self._core.level

    @property
    def engaged(self) -> bool:
        return self._core.engaged

    @property
    def state(self) -> EngagementState:
        return state_from_core(self._core.state)

    def restart(self) -> None:
        """The evidence starts again from 0 unless the person is engaged (its hysteresis holds)."""
        self._core.restart()

    def update(self, t: float, potential_intent: bool) -> bool:
        """Advance to time ``t`` (s); returns True when ``engaged`` changed."""
        return self._core.update(self._params, float(t), bool(potential_intent))
