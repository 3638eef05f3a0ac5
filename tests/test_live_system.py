"""The live system without a camera: engagement, the behaviour state machine,
tracking, OpenFace matching, the whole loop on thesis recordings, the demo."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hri_intent.cli import main
from hri_intent.config import BehaviourConfig, EngagementConfig, SystemConfig
from hri_intent.io.openface import read_openface_csv
from hri_intent.io.sources import openpose_frames, thesis_csv_frames
from hri_intent.live.engagement import Engagement
from hri_intent.live.robot import Behaviour, CallbackRobot, RecordingRobot
from hri_intent.live.system import InteractionSystem
from hri_intent.observations import Frame, PersonObservation, RecordingError

# ------------------------------------------------------------ engagement


@pytest.mark.parametrize("fps", [10, 30])
def test_engaged_only_after_the_evidence_held(fps):
    e = Engagement(EngagementConfig(engage_after_s=1.0, disengage_after_s=1.5))
    changes = [t for t in np.arange(0, 5, 1 / fps) if e.update(t, True)]
    assert changes and abs(changes[0] - 1.0) < 1.5 / fps and e.engaged
    # one frame without intent does not disengage; 1.5 s of it does
    e.update(5.0, False)
    assert e.engaged and e.state.value == "disengaging"
    off = [t for t in np.arange(5.0, 9, 1 / fps) if e.update(t, False)]
    assert off and abs(off[0] - 6.5) < 1.5 / fps and not e.engaged


def test_engagement_rejects_bad_config():
    with pytest.raises(ValueError, match="engage_after_s"):
        Engagement(EngagementConfig(engage_after_s=0))


# ------------------------------------------------------------ behaviour

EXPECTED = {
    "handshake_right": [("raise_arm", ("right",)), ("shake", ("right",)), ("lower_arms", ())],
    "handshake_left": [("raise_arm", ("left",)), ("shake", ("left",)), ("lower_arms", ())],
    "wave_right": [("raise_arm", ("right",)), ("say", ("Hi",)), ("lower_arms", ())],
    "wave_left": [("raise_arm", ("left",)), ("say", ("Hi",)), ("lower_arms", ())],
    "bow": [("raise_arm", ("both",)), ("say", ("Hi",)), ("lower_arms", ())],
    "pray": [("show_image", ("namaste.png",))],
}


def drive(b, gesture, person=0, until=10.0, leave_at=None):
    for t in np.arange(0, until, 0.1):
        engaged = None if leave_at is not None and t >= leave_at else person
        b.step(float(t), engaged, gesture if abs(t - 1.0) < 1e-9 else None)


@pytest.mark.parametrize("gesture", sorted(EXPECTED))
def test_each_gesture_gives_its_behaviour_then_rest(gesture):
    r = RecordingRobot(touch=True)
    b = Behaviour(r, BehaviourConfig(hold_s=2.0, shake_s=1.0))
    states = []
    for t in np.arange(0, 8, 0.1):
        b.step(float(t), 0, gesture if abs(t - 1.0) < 1e-9 else None)
        states.append(b.state)
    assert r.actions == EXPECTED[gesture]
    assert "do_gesture" in states and states[-1] in ("rest", "intent")


def test_handshake_waits_for_the_touch_then_times_out():
    r = RecordingRobot(touch=False)
    b = Behaviour(r, BehaviourConfig(touch_timeout_s=3.0))
    b.step(0.0, 0)
    b.step(1.0, 0, "handshake_right")
    for t in np.arange(1.1, 3.95, 0.1):
        b.step(float(t), 0)
        assert b.phase == "await_touch"
    b.step(4.05, 0)
    assert r.actions == [("raise_arm", ("right",)), ("lower_arms", ())] and b.state == "rest"
    # a touch arriving in time is shaken
    r2 = RecordingRobot(touch=False)
    b2 = Behaviour(r2, BehaviourConfig(touch_timeout_s=3.0))
    b2.step(0.0, 0, None)
    b2.step(1.0, 0, "handshake_left")
    b2.step(2.0, 0)
    r2.touch = True
    b2.step(2.1, 0)
    assert r2.actions[-1] == ("shake", ("left",))


def test_a_person_leaving_mid_behaviour_returns_to_rest():
    r = RecordingRobot(touch=False)
    b = Behaviour(r, BehaviourConfig(touch_timeout_s=10.0))
    drive(b, "handshake_right", leave_at=2.0, until=3.0)
    assert r.actions == [("raise_arm", ("right",)), ("lower_arms", ())]
    assert b.state == "rest" and b.person is None


def test_callback_robot_calls_the_users_functions():
    said = []
    b = Behaviour(CallbackRobot(say=said.append))
    b.step(0.0, 3)
    b.step(0.1, 3, "wave_left")
    assert said == ["Hi"]


# ------------------------------------------------------------ tracking, OpenFace


def _skeleton(cx, cy, bw=100.0):
    j = np.zeros((25, 3))
    j[0] = (cx, cy - 60, 0.9)
    j[1] = (cx, cy, 0.9)
    j[2] = (cx - bw / 2, cy, 0.9)
    j[5] = (cx + bw / 2, cy, 0.9)
    j[8] = (cx, cy + 150, 0.9)
    return j


def _write_openpose(folder, frames):
    folder.mkdir()
    for i, people in enumerate(frames):
        data = {
            "version": 1.3,
            "people": [{"person_id": [-1], "pose_keypoints_2d": p.ravel().tolist()} for p in people],
        }
        (folder / f"clip_{i:012d}_keypoints.json").write_text(json.dumps(data))


def test_two_people_who_cross_keep_their_ids(tmp_path):
    frames = []
    for i in range(41):
        a = _skeleton(100 + 10 * i, 200)  # walks right
        b = _skeleton(500 - 10 * i, 280)  # walks left, a bit lower (nearer the camera)
        frames.append([a, b] if i % 2 else [b, a])  # OpenPose's order means nothing
    _write_openpose(tmp_path / "op", frames)
    s = InteractionSystem(config=SystemConfig(gate="open"), robot=RecordingRobot())
    xs: dict[int, list[float]] = {}
    for f in openpose_frames(tmp_path / "op", fps=10):
        s.step(f)
        for pid, st in s.people.items():
            xs.setdefault(pid, []).append(st.joints[1, 0])
    assert sorted(xs) == [0, 1]
    moves = {pid: np.diff(v) for pid, v in xs.items()}
    assert {pid: bool(np.all(m > 0)) or bool(np.all(m < 0)) for pid, m in moves.items()} == {0: True, 1: True}


OPENFACE_HEADER = (
    "frame, face_id, timestamp, confidence, success, gaze_0_x, gaze_0_y, gaze_0_z, gaze_1_x, gaze_1_y, "
    "gaze_1_z, pose_Tx, pose_Ty, pose_Tz, pose_Rx, pose_Ry, pose_Rz, x_30, y_30"
)


def test_openface_face_goes_to_the_nearest_person_and_failed_rows_count(tmp_path):
    csv = tmp_path / "of.csv"
    csv.write_text(
        OPENFACE_HEADER + "\n"
        "1, 0, 0.0, 0.98, 1, 0, 0, -1, 0, 0, -1, 10, -50, 900, 0.05, 0.02, 0.0, 402, 141\n"
        "2, 0, 0.1, 0.10, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0\n"
    )
    rows = read_openface_csv(csv)
    assert rows[1].face is not None and rows[2].face is None
    assert np.allclose(rows[1].face.head_position_m, [0.01, -0.05, 0.9])
    _write_openpose(tmp_path / "op", [[_skeleton(150, 200), _skeleton(400, 200)]] * 2)
    from hri_intent.observations import SourceStats

    stats = SourceStats()
    frames = list(openpose_frames(tmp_path / "op", fps=10, openface_csv=csv, stats=stats))
    assert [p.face is not None for p in frames[0].people] == [False, True]
    assert all(p.face is None for p in frames[1].people) and stats.faces_failed == 1


def test_openface_rows_can_be_matched_by_timestamp(tmp_path):
    csv = tmp_path / "of.csv"
    # OpenFace started 0.2 s late: its frame 1 is OpenPose frame 2 (t = 0.2 s at 10 FPS)
    csv.write_text(
        OPENFACE_HEADER + "\n1, 0, 0.2, 0.98, 1, 0, 0, -1, 0, 0, -1, 10, -50, 900, 0.05, 0.02, 0.0, 402, 141\n"
    )
    _write_openpose(tmp_path / "op", [[_skeleton(400, 200)]] * 4)
    by_frame = [bool(f.people[0].face) for f in openpose_frames(tmp_path / "op", fps=10, openface_csv=csv)]
    by_time = [
        bool(f.people[0].face) for f in openpose_frames(tmp_path / "op", fps=10, openface_csv=csv, match="timestamp")
    ]
    assert by_frame == [True, False, False, False] and by_time == [False, False, True, False]


def test_openface_reader_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("frame, confidence\n1, 0.9\n")
    with pytest.raises(RecordingError, match="bad.csv.*missing pose_Tx"):
        read_openface_csv(bad)
    bad.write_text(OPENFACE_HEADER + "\n1, 0, 0.0\n")
    with pytest.raises(RecordingError, match=r"bad.csv:2: 3 columns"):
        read_openface_csv(bad)


# ------------------------------------------------------------ the whole loop


def run(frames, **cfg):
    robot = RecordingRobot()
    events = list(InteractionSystem(config=SystemConfig(**cfg), robot=robot).run(frames))
    return events, robot


@pytest.mark.parametrize(
    "rel,label,first_action",
    [
        ("hi_rigth_gesture/hi_r1.csv", "wave_right", ("raise_arm", ("right",))),
        ("handshake_rigth_gesture/handshake_r2.csv", "handshake_right", ("raise_arm", ("right",))),
        ("bow_gesture/bow.csv", "bow", ("raise_arm", ("both",))),
    ],
)
def test_run_on_thesis_recordings_gate_open(thesis_dir, rel, label, first_action):
    events, robot = run(thesis_csv_frames(thesis_dir / rel), gate="open")
    gestures = [e["label"] for e in events if e["type"] == "gesture"]
    assert gestures and set(gestures) == {label}
    assert robot.actions[0] == first_action
    assert all(set(e) >= {"type", "t", "person"} for e in events)
    ts = [e["t"] for e in events]
    assert ts == sorted(ts)


def test_gate_closed_until_engaged(thesis_dir):
    events, _ = run(thesis_csv_frames(thesis_dir / "hi_rigth_gesture/hi_r1.csv"))
    kinds = [e["type"] for e in events]
    assert kinds[:2] == ["person_appeared", "intent_changed"] and events[1]["intent"] is True
    g = next(e for e in events if e["type"] == "gesture")
    assert g["label"] == "wave_right" and g["start_s"] >= events[1]["t"]


def test_nobody_in_view_retires_the_id_and_the_robot_rests():
    j = _skeleton(320, 240)
    frames = [Frame(i / 10, (640, 480), (PersonObservation(joints=j),), i) for i in range(30)]
    frames += [Frame(3 + i / 10, (640, 480), (), 30 + i) for i in range(20)]
    events, _ = run(frames, gate="open")
    assert [e["type"] for e in events if e["type"].startswith("person")] == ["person_appeared", "person_left"]


def test_bad_timestamps_are_skipped_not_fatal():
    j = _skeleton(320, 240)
    s = InteractionSystem(robot=RecordingRobot())
    for t in (0.0, 0.1, 0.1, float("nan"), 0.2):
        s.step(Frame(t, (640, 480), (PersonObservation(joints=j),)))
    assert s.skipped_frames == 2 and s.frames == 3 and s.time_cuts == 0


def test_demo_runs_the_whole_system(tmp_path, capsys):
    out = tmp_path / "events.jsonl"
    assert main(["demo", "--events", str(out), "--no-progress"]) == 0
    events = [json.loads(line) for line in out.read_text().splitlines()]
    labels = [e["label"] for e in events if e["type"] == "gesture"]
    assert labels[:3] == ["wave_right", "handshake_right", "wave_left"] and set(labels[3:]) == {"bow"}
    actions = [(e["action"], e["args"]) for e in events if e["type"] == "robot_action"]
    assert ("shake", ["right"]) in actions and ("raise_arm", ["left"]) in actions and ("raise_arm", ["both"]) in actions
    kinds = [e["type"] for e in events]
    assert kinds.count("person_appeared") == kinds.count("person_left") == 4
    err = capsys.readouterr().err
    assert "[robot] raise right arm" in err and "frames in" in err


def test_run_cli_errors_cleanly(tmp_path, capsys):
    assert main(["run", "--source", str(tmp_path / "nothing.csv")]) == 2
    assert "source not found" in capsys.readouterr().err


def test_core_replay_gives_the_systems_gestures(thesis_dir):
    # The core pipeline over whole recordings (the replay benchmark's path)
    # finds the same gestures at the same times as InteractionSystem.
    from hri_intent import _core
    from hri_intent.io.recordings import read_thesis_recording

    for rel in ("hi_rigth_gesture/hi_r1.csv", "handshake_rigth_gesture/handshake_r2.csv", "bow_gesture/bow.csv"):
        rec = read_thesis_recording(thesis_dir / rel)
        s = InteractionSystem(config=SystemConfig(gate="open"), robot=RecordingRobot())
        events = list(s.run(thesis_csv_frames(thesis_dir / rel)))
        want = [(e["label"], e["start_s"]) for e in events if e["type"] == "gesture"]
        ids = np.where((rec.joints[..., :2] != 0).any(axis=(1, 2)), 0, -1)[:, None].astype(np.int32)
        p = _core.Pipeline(s.intent.model, s.gestures.classifier, _core.PipelineConfig(gate_open=True))
        got = [
            (s.gestures.names[e["gesture"]["model"]], round(e["gesture"]["start_s"], 3))
            for e in p.replay(rec.time_s, ids, rec.joints[:, None].copy())
            if e["type"] == "gesture"
        ]
        assert got == want and len(got) >= 1, rel


def test_core_pipeline_rejects_bad_arrays():
    from hri_intent import _core

    s = InteractionSystem(robot=RecordingRobot())
    with pytest.raises(ValueError, match="joints: expected shape"):
        s.pipeline.replay(np.zeros(3), np.zeros((3, 1), np.int32), np.zeros((3, 1, 24, 3)))
    with pytest.raises(ValueError, match="engagement times"):
        _core.Pipeline(
            s.intent.model,
            s.gestures.classifier,
            _core.PipelineConfig(engagement=_core.EngagementParams(engage_after_s=0.0)),
        )


def test_events_are_typed_and_serialise_to_the_json_contract():
    from hri_intent.live.events import (
        GestureDetected,
        IntentChanged,
        PersonAppeared,
        PersonLeft,
        RobotAction,
    )

    e = GestureDetected(1.23456, 2, "wave_right", 0.9876, 0.5, 1.2, None)
    assert e.to_dict() == {
        "type": "gesture",
        "t": 1.235,
        "person": 2,
        "label": "wave_right",
        "score": 0.9876,
        "start_s": 0.5,
        "end_s": 1.2,
        "rule": None,
    }
    assert e["label"] == "wave_right" and dict(e) == e.to_dict() and e == e.to_dict()  # the mapping of earlier versions
    assert list(RobotAction(2.0, None, "raise_arm", ("right",)).to_dict()) == ["type", "t", "person", "action", "args"]
    assert RobotAction(2.0, 1, "raise_arm", ("right",))["args"] == ["right"]
    assert PersonLeft(3.0, 1, 2.5).to_dict() == {"type": "person_left", "t": 3.0, "person": 1, "seen_s": 2.5}
    assert IntentChanged(1.0, 0, True, None, "gate_open")["state"] == "gate_open"
    s = InteractionSystem(config=SystemConfig(gate="open"), robot=RecordingRobot())
    j = np.zeros((25, 3))
    j[[1, 2, 5, 8]] = [[320, 200, 0.9], [260, 200, 0.9], [380, 200, 0.9], [320, 380, 0.9]]
    first = s.step(Frame(0.0, (640, 480), (PersonObservation(joints=j),)))
    assert [type(e) for e in first] == [PersonAppeared, IntentChanged]
