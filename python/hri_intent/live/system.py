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

Faces (documented rule): the fusion's default ``face_required`` holds on a
source that looks for faces (``Frame.face_channel``, True unless the source
says otherwise: a camera, a video, images, OpenPose with OpenFace, your own
frames): a person without a face scores gaze and head 0, and potential intent
needs the face's own score (gaze and head) to reach the threshold, so posture
alone (which cannot see where a person looks) never gives it. A source without
a face channel (``face_channel=False``: the thesis CSV, OpenPose alone) turns
the default into ``renormalize`` from its first frame on: the body-only
fallback. A rule the configuration sets other than the default stays.
A face the front end misses for at most ``face_hold_s`` (0.3 s) is held at
its last measurement: a small or blurred face that drops out every other
frame would otherwise count against intent half the time. A face lost for
longer restarts the engagement of a person not yet engaged (where intent
needs a face: ``face_required``): the second of looking that engages is one unbroken look,
not glances added up. A scene cut (the tracker's, ``vision.scene``) retires
every id: nobody's evidence, held face or scores cross it, and the people
after it start from nothing under new ids.
Eyes: on a source that gives eye vectors only for eyes it could measure
(``Frame.eyes_checked``: the camera front end) they are used at any distance
unless ``gaze.eye_max_distance_m`` was set to other than its default;
elsewhere (OpenFace) only nearer than ``gaze.eye_max_distance_m``.

Time: frames come in time order. A stamp that goes back, or jumps ahead by
more than ``max_time_gap_s``, is a cut in time (a camera restart, a clock
set): everybody leaves and tracking starts again; a stamp that is no time
(non-finite, beyond ``MAX_STAMP_S``) or repeats the last is skipped. The end
of the source (:meth:`InteractionSystem.finish`) lets everybody still in view
leave. The robot's calls run on a thread of their own (``RobotThread``):
``close()`` (or a ``with`` block) lets it finish and ends it.

Events are the typed dataclasses of :mod:`.events` (``type``, ``t`` in s,
``person``): ``person_appeared``, ``person_left``, ``intent_changed``
(``intent``, ``score`` = fused score or None, ``state``), ``gesture``
(``label``, ``score``, ``start_s``, ``end_s``), ``robot_action``
(``action``, ``args``); ``event.to_dict()`` is the JSON line.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import _core
from ..bundle import load_bundle
from ..config import FusionConfig, GazeConfig, IntentConfig, SystemConfig
from ..detector import (
    IntentResult,
    PotentialIntentDetector,
    observation_arrays,
    results_from_arrays,
)
from ..gestures import GestureDetector, GestureEvent
from ..hand_shape import HandShapeLog, wave_made_with_open_hand
from ..observations import FaceObservation, Frame, PersonObservation
from .engagement import EngagementState, state_from_core
from .events import (
    Event,
    GestureDetected,
    IntentChanged,
    PersonAppeared,
    PersonLeft,
    RobotAction,
    score_or_none,
)
from .robot import Behaviour, ConsoleRobot, Robot, RobotThread
from .tracker import PersonTracker, same_body

__all__ = ["SystemConfig", "PersonState", "InteractionSystem", "MAX_STAMP_S"]

log = logging.getLogger("hri_intent")

MAX_STAMP_S = 1e9  # a source's time (s since its start) beyond about 30 years is no time
FINISH_ROBOT_WAIT_S = 2.0  # at the end of a source the robot gets this long (wall clock) to finish its answer


@dataclass
class PersonState:
    pid: int
    first_t: float
    last_t: float
    engaged: bool = False
    state: EngagementState = EngagementState.UNKNOWN
    intent: IntentResult | None = None
    joints: np.ndarray | None = None
    face: FaceObservation | None = None  # this frame's face (None when not seen)
    last_face: FaceObservation | None = None  # the face last measured, and when (s)
    last_face_t: float = -math.inf
    last_gesture: GestureEvent | None = None
    hands: HandShapeLog = field(default_factory=HandShapeLog)  # the shape of the raised hands seen


def _one_per_body(people: list[PersonObservation]) -> list[PersonObservation]:
    """No two ids on one body: of skeletons on the same body keep one, the one with a face."""
    kept: list[PersonObservation] = []
    for p in people:
        j = np.asarray(p.joints, float)
        twin = next((k for k, q in enumerate(kept) if same_body(j, np.asarray(q.joints, float))), None)
        if twin is None:
            kept.append(p)
        elif kept[twin].face is None and p.face is not None:
            kept[twin] = p
    return kept


class InteractionSystem:
    """Feed it :class:`~hri_intent.observations.Frame` objects in time order.

    The per-person work (potential intent, engagement, gesture streams) runs
    in the core (``hri_intent._core.Pipeline``); ids come from the tracker
    here and the behaviour runs here.

    Parameters
    ----------
    bundle : path, dict or None
        A model bundle; None: the shipped one.
    config : SystemConfig or None
        Every section of the configuration (validated here); None: the defaults.
    robot : Robot or None
        What carries out the behaviour's actions; None: the console robot (logs them).
    on_engaged : callable or None
        ``on_engaged(person, t_s)``: a person became engaged (their ``intent_changed`` to True).
    on_disengaged : callable or None
        ``on_disengaged(person, t_s)``: an engaged person disengaged or left.
    on_gesture : callable or None
        ``on_gesture(person, label, event)``: a gesture was recognised (``event``: the
        :class:`~hri_intent.live.events.GestureDetected`), whether or not the person is the
        robot's partner.

    The hooks run on the robot's thread, in order with the robot's actions, never
    inside :meth:`step`: a slow hook delays only the robot. A hook that raises is logged
    with its traceback (once per hook) and counted in ``robot_thread.errors``; the run
    and the robot's answer go on.

    >>> system = InteractionSystem(on_engaged=lambda person, t_s: print("hello", person))
    """

    def __init__(
        self,
        bundle: str | Path | dict | None = None,
        config: SystemConfig | None = None,
        robot: Robot | None = None,
        *,
        on_engaged: Callable[[int, float], Any] | None = None,
        on_disengaged: Callable[[int, float], Any] | None = None,
        on_gesture: Callable[[int, str, GestureDetected], Any] | None = None,
    ):
        self.config = (config or SystemConfig()).validate()
        b = bundle if isinstance(bundle, dict) else load_bundle(bundle)
        self._bundle = b
        self.gestures = GestureDetector(b, self.config.gestures)
        self._use_intent(self.config.intent)
        self.robot = robot if robot is not None else ConsoleRobot()
        self.robot_thread = RobotThread(self.robot)  # the robot runs beside perception, never inside step
        self.behaviour = Behaviour(self.robot_thread, self.config.behaviour)
        self.tracker = PersonTracker(max_unseen_s=self.config.person_unseen_s, reid_window_s=self.config.reid_window_s)
        self.people: dict[int, PersonState] = {}
        self.t = 0.0
        self.frames = 0
        self.skipped_frames = 0  # frames whose stamp is no time (non-finite, absurd) or a repeat
        self.time_cuts = 0  # stamps that went back or jumped ahead by more than max_time_gap_s
        self.waves_without_open_hand = 0  # waves dropped because their hand was seen closed (hand_shape)
        self.on_engaged, self.on_disengaged, self.on_gesture = on_engaged, on_disengaged, on_gesture
        self._hook_engaged: set[int] = set()  # the people on_engaged was called for, not yet on_disengaged

    def _use_intent(self, intent: IntentConfig) -> None:
        self.intent = PotentialIntentDetector(self._bundle, intent)
        self._new_pipeline()

    def _new_pipeline(self) -> None:
        core = self.config.core()
        # where potential intent needs a face (face_required: a source that looks for faces), the second
        # of looking that engages is one unbroken look: a frame whose face is lost (beyond face_hold_s)
        # restarts the engagement of a person not yet engaged
        core.restart_without_face = self.intent.config.fusion.missing == "face_required"
        self.pipeline = _core.Pipeline(self.intent.model, self.gestures.classifier, core)

    def _with_held_faces(self, t: float, ids: list[int], people: list[PersonObservation]) -> list[PersonObservation]:
        """The people as scored: one whose face was missed this frame but measured within
        ``face_hold_s`` keeps that face (its body is this frame's)."""
        out = []
        for pid, obs in zip(ids, people):
            st = self.people.get(pid)
            if (
                obs.face is None
                and st is not None
                and st.last_face is not None
                and t - st.last_face_t <= self.config.face_hold_s
            ):
                obs = PersonObservation(face=st.last_face, joints=obs.joints)
            out.append(obs)
        return out

    def _adapt_to_source(self, frame: Frame) -> None:
        c = self.config.intent
        if not frame.face_channel and c.fusion.missing == FusionConfig().missing:
            # the source has no face channel: posture is all there is (the body-only fallback)
            c = dataclasses.replace(c, fusion=dataclasses.replace(c.fusion, missing="renormalize"))
        if frame.eyes_checked and c.gaze.eye_max_distance_m == GazeConfig().eye_max_distance_m:
            # the source gives eye vectors only for eyes it could measure: no distance limit (a limit
            # the user set other than the default stays)
            c = dataclasses.replace(c, gaze=dataclasses.replace(c.gaze, eye_max_distance_m=math.inf))
        if c is not self.config.intent:
            self._use_intent(c)

    # ------------------------------------------------------------ helpers
    def _engaged(self, pid: int) -> bool:
        return self.config.gate == "open" or self.people[pid].engaged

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

    def _robot_events(self, t: float, actions: list[tuple[str, tuple]]) -> list[Event]:
        return [RobotAction(t, self.behaviour.person, a, tuple(args)) for a, args in actions]

    def _gesture_event(self, e: GestureEvent, t: float) -> GestureDetected:
        return GestureDetected(
            t, e.person, e.label, score_or_none(e.score), round(e.start_s, 3), round(e.end_s, 3), e.rule
        )

    def _core_events(self, evs: list[dict], gestures: list[GestureEvent]) -> list[Event]:
        out: list[Event] = []
        for e in evs:
            kind, t, pid = e["type"], e["t"], e["person"]
            if kind == "person_appeared":
                self.people[pid] = PersonState(pid, t, t)
                out.append(PersonAppeared(t, pid))
                if self.config.gate == "open":
                    out.append(IntentChanged(t, pid, True, None, "gate_open"))
            elif kind == "person_left":
                st = self.people.pop(pid, None)
                out.append(PersonLeft(t, pid, round(st.last_t - st.first_t, 3) if st is not None else None))
            elif kind == "intent_changed":
                out.append(
                    IntentChanged(t, pid, e["intent"], score_or_none(e["score"]), state_from_core(e["state"]).value)
                )
            else:  # the core reports recognised gestures only (never the no-gesture model)
                g = self.gestures.event_from_result(pid, e["gesture"])
                if not self._made_with_open_hand(g):
                    self.waves_without_open_hand += 1
                    log.debug(f"person {pid}: {g.label} at {t:.2f} s dropped: the hand was not open")
                    continue
                gestures.append(g)
                if pid in self.people:
                    self.people[pid].last_gesture = g
        return out

    def _made_with_open_hand(self, g: GestureEvent) -> bool:
        """A wave passes unless its hand was seen and not open (gestures.wave_min_open_hand_fraction)."""
        fraction = self.config.gestures.wave_min_open_hand_fraction
        st = self.people.get(g.person)
        if fraction <= 0 or st is None or g.label not in ("wave_right", "wave_left"):
            return True
        return wave_made_with_open_hand(st.hands, 0 if g.label == "wave_right" else 1, g.start_s, g.end_s, fraction)

    # ------------------------------------------------------------ the loop
    def step(self, frame: Frame) -> list[Event]:
        """One frame in; the events it caused out (in order)."""
        t = float(frame.t_s)
        events: list[Event] = []
        if not (abs(t) <= MAX_STAMP_S) or (self.frames > 0 and t == self.t):
            self._skip(frame, t)
            return []
        if self.frames == 0:
            self._adapt_to_source(frame)
        elif t < self.t or t - self.t > self.config.max_time_gap_s:
            events = self._cut_in_time(t)
        self.t, self.frames = t, self.frames + 1
        people = _one_per_body([p for p in frame.people if p.joints is not None])[: self.config.max_skeletons]
        ids = self.tracker.update(t, [np.asarray(p.joints, float) for p in people], frame.image, frame.scene)
        scored = self._with_held_faces(t, ids, people)
        gestures: list[GestureEvent] = []
        if self.tracker.retired_at_cut:  # a scene cut retired every id: they leave now, not person_unseen_s later
            events += self._core_events(
                self.pipeline.leave(t, np.asarray(self.tracker.retired_at_cut, np.int32)), gestures
            )
        for pid, obs in zip(ids, people):
            st = self.people.get(pid)
            if st is not None:
                st.hands.update(t, obs.hands)
        scores, evs = self.pipeline.step(t, np.asarray(ids, np.int32), observation_arrays(scored))
        events += self._core_events(evs, gestures)
        results = results_from_arrays(scores, len(people))
        for pid, r, obs in zip(ids, results, people):
            st = self.people.get(pid)
            if st is None:
                continue
            st.last_t, st.intent, st.joints, st.face = t, r, obs.joints, obs.face
            if obs.face is not None:
                st.last_face, st.last_face_t = obs.face, t
            eng = self.pipeline.engagement(pid)
            if eng is not None:
                st.engaged, st.state = eng[0], state_from_core(eng[1])
        events.extend(self._gesture_event(g, t) for g in gestures)
        events.extend(self._drive(t, gestures))
        self._call_hooks(events)
        return events

    def _call_hooks(self, events: list[Event]) -> None:
        """Queue the users' hooks for these events on the robot's thread."""
        q = self.robot_thread
        for e in events:
            if e.person is None:  # a robot action at rest
                continue
            if isinstance(e, IntentChanged) and e.intent and e.person not in self._hook_engaged:
                self._hook_engaged.add(e.person)
                if self.on_engaged is not None:
                    q.call("on_engaged", self.on_engaged, e.person, e.t)
            elif isinstance(e, (IntentChanged, PersonLeft)) and e.person in self._hook_engaged:
                if isinstance(e, PersonLeft) or not e.intent:
                    self._hook_engaged.discard(e.person)
                    if self.on_disengaged is not None:
                        q.call("on_disengaged", self.on_disengaged, e.person, e.t)
            elif isinstance(e, GestureDetected) and self.on_gesture is not None:
                q.call("on_gesture", self.on_gesture, e.person, e.label, e)

    def _skip(self, frame: Frame, t: float) -> None:
        """A frame whose stamp is no time (non-finite, absurd) or the previous frame's again."""
        self.skipped_frames += 1
        if self.skipped_frames == 1:
            why = "the previous frame's stamp again" if t == self.t else "not a time"
            log.warning(f"frame {frame.index}: stamp {t!r} s is {why}; skipped (further such frames are counted)")

    def _cut_in_time(self, t: float) -> list[Event]:
        """The clock went back or jumped ahead (a camera restart, a clock set): what was seen before is no
        guide to what comes after. Everybody leaves at the last time, the movements in progress are dropped,
        and tracking starts again (ids stay unique: the tracker's counter goes on)."""
        self.time_cuts += 1
        log.info(f"time jumped from {self.t:.3f} s to {t:.3f} s: a cut in time, everybody in view leaves")
        gestures: list[GestureEvent] = []
        ids = sorted(set(self.tracker.cut()) | set(self.people))
        events = self._core_events(self.pipeline.leave(self.t, np.asarray(ids, np.int32)), gestures) if ids else []
        events.extend(self._drive(self.t, []))
        self._new_pipeline()
        return events

    def _drive(self, t: float, gestures: list[GestureEvent]) -> list[Event]:
        if self.robot_thread.take_failure():  # a robot call raised: the answer in progress is void
            return self._robot_events(t, self.behaviour.abort())
        partner = self.partner()
        mine = [g for g in gestures if g.person == partner]
        acts = self.behaviour.step(t, partner, mine[-1].label if mine else None)
        return self._robot_events(t, acts)

    def finish(self, settle_s: float | None = None) -> list[Event]:
        """End of the source: classify the movements in progress, let the robot finish its behaviour (time
        advanced by at most ``settle_s``), then everybody still in view leaves (``person_left``)."""
        gestures: list[GestureEvent] = []
        events = self._core_events(self.pipeline.finish(), gestures)
        events.extend(self._gesture_event(g, self.t) for g in gestures)
        events.extend(self._drive(self.t, gestures))
        c = self.config.behaviour
        horizon = self.t + (settle_s if settle_s is not None else c.touch_timeout_s + c.shake_s + c.hold_s)
        t = self.t
        budget_end = time.monotonic() + FINISH_ROBOT_WAIT_S
        while self.behaviour.state == Behaviour.DO_GESTURE and t < horizon:
            t = min(horizon, t + 0.1)
            # the source's time runs ahead of the robot's here: let the robot act before the next step
            self.robot_thread.drain(max(0.0, budget_end - time.monotonic()))
            events.extend(self._robot_events(t, self.behaviour.step(t, self.behaviour.person)))
        # the source ended (or the run was stopped): whoever is still in view leaves with it
        ids = sorted(set(self.tracker.cut()) | set(self.people))
        if ids:
            events.extend(self._core_events(self.pipeline.leave(t, np.asarray(ids, np.int32)), []))
            events.extend(self._robot_events(t, self.behaviour.step(t, None)))
        self._call_hooks(events)
        self.robot_thread.drain(max(0.0, budget_end - time.monotonic()))
        return events

    def close(self) -> None:
        """Let the robot finish its queued actions (at most 2 s) and end its thread."""
        self.robot_thread.close()

    def __enter__(self) -> InteractionSystem:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def run(self, frames: Iterable[Frame]) -> Iterator[Event]:
        """Every frame of a source through the system, lazily: the events of each frame as it is stepped,
        then those of :meth:`finish` (the robot's answer settled, everybody still in view leaving).

        Parameters
        ----------
        frames : iterable of Frame
            In time order: a source of :func:`~hri_intent.io.sources.open_source`, or frames of your own.

        Yields
        ------
        Event
            ``person_appeared``, ``intent_changed``, ``gesture``, ``robot_action``, ``person_left``
            (see :mod:`hri_intent.live.events`); ``event.to_dict()`` is its JSON line.

        Examples
        --------
        >>> with InteractionSystem(on_engaged=greet) as system, open_source("0") as frames:
        ...     for event in system.run(frames):
        ...         print(event.to_dict())
        """
        for f in frames:
            yield from self.step(f)
        yield from self.finish()
