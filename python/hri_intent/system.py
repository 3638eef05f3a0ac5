"""The whole system a robot runs (thesis Ch. 4, Fig. 4.4-4.6): frames in;
per person a stable id, potential intent, engagement and gestures; the
robot's behaviour out, and every step as an event.

Per frame: the tracker gives each skeleton an id (people without a skeleton
but with a face keep the face's slot); the potential-intent detector scores
everyone; engagement smooths it with hysteresis; a person's gestures are
analysed only while that person is engaged (the thesis's gate; ``gate="open"``
forces it open for everybody seen); the behaviour serves one partner, the
engaged person with the highest fused score, until that person leaves or
disengages.

Events are dicts with ``type``, ``t`` (s) and ``person``:
``person_appeared``, ``person_left``, ``intent_changed`` (``intent``,
``score`` = fused score or None, ``state``), ``gesture`` (``label``,
``score``, ``start_s``, ``end_s``), ``robot_action`` (``action``, ``args``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Iterator

import numpy as np

from .bundle import load_bundle
from .config import IntentConfig
from .detector import IntentResult, PersonObservation, PotentialIntentDetector
from .engagement import Engagement, EngagementConfig
from .gestures import GestureDetector, GestureEvent, GestureSettings
from .openpose import PersonTracker
from .robot import Behaviour, BehaviourConfig, ConsoleRobot, Robot
from .sources import Frame

__all__ = ["SystemConfig", "PersonState", "InteractionSystem"]


@dataclass(frozen=True)
class SystemConfig:
    intent: IntentConfig = field(default_factory=IntentConfig)
    engagement: EngagementConfig = field(default_factory=EngagementConfig)
    behaviour: BehaviourConfig = field(default_factory=BehaviourConfig)
    gestures: GestureSettings = field(default_factory=GestureSettings)
    gate: str = "intent"  # "intent": gestures only while engaged (thesis); "open": always
    person_unseen_s: float = 1.0  # an id retires after this long unseen (s)
    max_people: int = 16  # skeletons beyond this many per frame are ignored (largest first)

    def validate(self) -> SystemConfig:
        if self.gate not in ("intent", "open"):
            raise ValueError(f"gate must be 'intent' or 'open', got {self.gate!r}")
        if not (self.person_unseen_s > 0) or not (1 <= self.max_people <= 256):
            raise ValueError("person_unseen_s must be > 0 and max_people in 1..256")
        self.engagement.validate()
        self.behaviour.validate()
        return self


@dataclass
class PersonState:
    pid: int
    engagement: Engagement
    first_t: float
    last_t: float
    intent: IntentResult | None = None
    joints: np.ndarray | None = None
    last_gesture: GestureEvent | None = None


def _num(x: float) -> float | None:
    return round(float(x), 4) if math.isfinite(x) else None


class InteractionSystem:
    """Feed it :class:`~hri_intent.sources.Frame` objects in time order."""

    def __init__(self, bundle: str | Path | dict | None = None, config: SystemConfig | None = None,
                 robot: Robot | None = None):
        self.config = (config or SystemConfig()).validate()
        b = bundle if isinstance(bundle, dict) else load_bundle(bundle)
        self.intent = PotentialIntentDetector(b, self.config.intent)
        self.gestures = GestureDetector(b, self.config.gestures)
        self.robot = robot if robot is not None else ConsoleRobot()
        self.behaviour = Behaviour(self.robot, self.config.behaviour)
        self.tracker = PersonTracker(max_unseen_s=self.config.person_unseen_s)
        self.people: dict[int, PersonState] = {}
        self.t = 0.0
        self.frames = 0
        self.skipped_frames = 0  # frames with a non-finite or backward timestamp

    # ------------------------------------------------------------ helpers
    def _engaged(self, pid: int) -> bool:
        return self.config.gate == "open" or self.people[pid].engagement.engaged

    def partner(self) -> int | None:
        """The person the robot serves: the current one while engaged, else the best-scored engaged one."""
        cur = self.behaviour.person
        if cur is not None and cur in self.people and self._engaged(cur):
            return cur
        best, best_score = None, -math.inf
        for pid, st in sorted(self.people.items()):
            if not self._engaged(pid):
                continue
            s = st.intent.fused if st.intent is not None and math.isfinite(st.intent.fused) else 0.0
            if s > best_score:
                best, best_score = pid, s
        return best

    def _robot_events(self, t: float, actions: list[tuple[str, tuple]]) -> list[dict[str, Any]]:
        return [{"type": "robot_action", "t": round(t, 3), "person": self.behaviour.person, "action": a, "args": list(args)}
                for a, args in actions]

    def _gesture_event(self, e: GestureEvent, t: float) -> dict[str, Any]:
        return {"type": "gesture", "t": round(t, 3), "person": e.person, "label": e.label, "score": _num(e.score),
                "start_s": round(e.start_s, 3), "end_s": round(e.end_s, 3), "rule": e.rule}

    def _leave(self, pid: int, t: float, events: list) -> list[GestureEvent]:
        st = self.people.pop(pid)
        self.gestures.forget(pid)  # a half-seen movement is dropped with its person
        events.append({"type": "person_left", "t": round(t, 3), "person": pid, "seen_s": round(st.last_t - st.first_t, 3)})
        return []

    # ------------------------------------------------------------ the loop
    def step(self, frame: Frame) -> list[dict[str, Any]]:
        """One frame in; the events it caused out (in order)."""
        t = float(frame.t_s)
        if not math.isfinite(t) or (self.frames > 0 and t <= self.t):
            self.skipped_frames += 1
            return []
        self.t, self.frames = t, self.frames + 1
        events: list[dict[str, Any]] = []
        people = [p for p in frame.people if p.joints is not None][: self.config.max_people]
        ids = self.tracker.update(t, [np.asarray(p.joints, float) for p in people])
        for pid in sorted(set(self.people) - self.tracker.active_ids()):
            self._leave(pid, t, events)
        seen = [(pid, p) for pid, p in zip(ids, people) if pid >= 0]
        results = self.intent.score([p for _, p in seen]) if seen else []
        gestures: list[GestureEvent] = []
        for (pid, obs), r in zip(seen, results):
            st = self.people.get(pid)
            if st is None:
                st = self.people[pid] = PersonState(pid, Engagement(self.config.engagement), t, t)
                events.append({"type": "person_appeared", "t": round(t, 3), "person": pid})
                if self.config.gate == "open":
                    events.append({"type": "intent_changed", "t": round(t, 3), "person": pid, "intent": True,
                                   "score": _num(r.fused), "state": "gate_open"})
            st.last_t, st.intent, st.joints = t, r, obs.joints
            if st.engagement.update(t, r.potential_intent) and self.config.gate != "open":
                events.append({"type": "intent_changed", "t": round(t, 3), "person": pid, "intent": st.engagement.engaged,
                               "score": _num(r.fused), "state": st.engagement.state.value})
                if not st.engagement.engaged:
                    self.gestures.forget(pid)  # the gate closed: drop the movement in progress
            if self._engaged(pid):
                for g in self.gestures.feed(pid, t, obs.joints):
                    st.last_gesture = g
                    gestures.append(g)
        events.extend(self._gesture_event(g, t) for g in gestures)
        events.extend(self._drive(t, gestures))
        return events

    def _drive(self, t: float, gestures: list[GestureEvent]) -> list[dict[str, Any]]:
        partner = self.partner()
        mine = [g for g in gestures if g.person == partner]
        out = []
        acts = self.behaviour.step(t, partner, mine[-1].label if mine else None)
        out.extend(self._robot_events(t, acts))
        return out

    def finish(self, settle_s: float | None = None) -> list[dict[str, Any]]:
        """End of the source: classify the movements in progress, then let the
        robot finish its behaviour (time advanced by at most ``settle_s``)."""
        events: list[dict[str, Any]] = []
        gestures = []
        for pid in sorted(self.people):
            if self._engaged(pid):
                for g in self.gestures.flush(pid):
                    self.people[pid].last_gesture = g
                    gestures.append(g)
        events.extend(self._gesture_event(g, self.t) for g in gestures)
        events.extend(self._drive(self.t, gestures))
        c = self.config.behaviour
        horizon = self.t + (settle_s if settle_s is not None else c.touch_timeout_s + c.shake_s + c.hold_s)
        t = self.t
        while self.behaviour.state == Behaviour.DO_GESTURE and t < horizon:
            t = min(horizon, t + 0.1)
            events.extend(self._robot_events(t, self.behaviour.step(t, self.behaviour.person)))
        return events

    def run(self, frames: Iterable[Frame]) -> Iterator[dict[str, Any]]:
        for f in frames:
            yield from self.step(f)
        yield from self.finish()
