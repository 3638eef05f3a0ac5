"""The live system's events: one typed dataclass per kind, serialised to the
JSON lines of ``--events`` by :meth:`Event.to_dict` (``type``, ``t`` in
seconds rounded to 1 ms, ``person`` id, then the kind's own fields).

An event is also a read-only mapping of that dict (``event["type"]``,
``dict(event)``, ``event == {...}``), so code written against the dicts of
earlier versions keeps working.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, fields
from typing import Any, ClassVar

__all__ = ["Event", "PersonAppeared", "PersonLeft", "IntentChanged", "GestureDetected", "RobotAction", "score_or_none"]


def score_or_none(x: float) -> float | None:
    """A score as the JSON carries it: rounded to 1e-4, None when not measured (NaN)."""
    return round(float(x), 4) if math.isfinite(x) else None


@dataclass(frozen=True, eq=False)
class Event(Mapping[str, Any]):
    type: ClassVar[str]
    t: float  # s since the start of the source
    person: int | None  # tracker id (robot actions: the partner, None at rest)

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"type": self.type, "t": round(self.t, 3), "person": self.person}
        for f in fields(self)[2:]:
            v = getattr(self, f.name)
            d[f.name] = list(v) if isinstance(v, tuple) else v
        return d

    def __getitem__(self, key: str) -> Any:
        return self.to_dict()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.to_dict())

    def __len__(self) -> int:
        return len(self.to_dict())

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.to_dict()})"


@dataclass(frozen=True, eq=False)
class PersonAppeared(Event):
    type: ClassVar[str] = "person_appeared"


@dataclass(frozen=True, eq=False)
class PersonLeft(Event):
    type: ClassVar[str] = "person_left"
    seen_s: float | None  # how long the person was in view (s); None if never scored


@dataclass(frozen=True, eq=False)
class IntentChanged(Event):
    type: ClassVar[str] = "intent_changed"
    intent: bool  # engaged (True) or disengaged (False)
    score: float | None  # the fused score at the change; None when the gate is open
    state: str  # the engagement state (EngagementState value) or "gate_open"


@dataclass(frozen=True, eq=False)
class GestureDetected(Event):
    type: ClassVar[str] = "gesture"
    label: str  # handshake_right / handshake_left / wave_right / wave_left / bow / pray
    score: float | None  # posterior of the winning model among all models (equal priors), in [0, 1]
    start_s: float  # where the movement began (s)
    end_s: float  # the last frame the decision used (s)
    rule: str | None  # a rule that changed the HMM's label (e.g. "hand_above_shoulder"), else None


@dataclass(frozen=True, eq=False)
class RobotAction(Event):
    type: ClassVar[str] = "robot_action"
    action: str  # raise_arm / lower_arms / shake / say / show_image / wait_touch ...
    args: tuple[Any, ...]  # the action's arguments (a side, a text, an image name)
