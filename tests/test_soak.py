"""A short soak (tools/soak.py runs the long one): a synthetic stream with
people coming and going, through the core pipeline and the whole system."""

from __future__ import annotations

import hashlib
import importlib.util
import json
from pathlib import Path

from hri_intent import _core
from hri_intent.config import SystemConfig
from hri_intent.live.robot import RecordingRobot
from hri_intent.live.system import InteractionSystem
from hri_intent.observations import Frame, PersonObservation

_spec = importlib.util.spec_from_file_location("soak", Path(__file__).resolve().parents[1] / "tools" / "soak.py")
soak = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(soak)


def _core_run(frames, people):
    s = InteractionSystem(config=SystemConfig(gate="open"), robot=RecordingRobot())
    p = _core.Pipeline(s.intent.model, s.gestures.classifier, _core.PipelineConfig(gate_open=True, max_people=people))
    h, kinds, present = hashlib.sha256(), {}, set()
    for T, pids, J in soak.chunks(frames, people, seed=1):
        for e in p.replay(T, pids, J, finish=False):
            kinds[e["type"]] = kinds.get(e["type"], 0) + 1
            if e["type"] == "person_appeared":
                present.add(e["person"])
            elif e["type"] == "person_left":
                present.discard(e["person"])
            if e["type"] == "gesture":
                e = {**e, "gesture": {k: e["gesture"][k] for k in ("model", "start_s", "end_s", "log_likelihoods")}}
            h.update(json.dumps(e, sort_keys=True).encode())
    return h.hexdigest(), kinds, present, p.n_active


def test_core_stream_is_deterministic_and_forgets_who_left():
    a = _core_run(30_000, 4)
    b = _core_run(30_000, 4)
    assert a[0] == b[0]  # bit-identical events for the same input
    digest, kinds, present, active = a
    assert kinds["person_appeared"] > 100 and kinds["gesture"] > 50
    assert kinds["person_appeared"] - kinds["person_left"] == active == len(present) <= 4


def test_system_forgets_who_left():
    s = InteractionSystem(config=SystemConfig(gate="open"), robot=RecordingRobot())
    n = 0
    for T, pids, J in soak.chunks(6_000, 3, seed=2):
        for f in range(len(T)):
            people = tuple(PersonObservation(joints=J[f, k]) for k in range(3) if pids[f, k] >= 0)
            s.step(Frame(float(T[f]), (1920, 1080), people, n))
            n += 1
    assert len(s.people) <= 3 and len(s.tracker.active_ids()) <= 3
    assert s.pipeline.n_active == len(s.people)
    assert set(s.gestures._streams) == set()  # the system's streams live in the core pipeline
