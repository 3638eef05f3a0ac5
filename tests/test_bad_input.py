"""Bad input everywhere it enters the live system, a test per case: a clear
error naming the file / line, or a documented skip that is counted; never a
crash, a hang or garbage (issue 6)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hri_intent.cli import main
from hri_intent.config import SystemConfig, VisionConfig
from hri_intent.io.openface import read_openface_csv
from hri_intent.io.recordings import read_thesis_recording
from hri_intent.io.sources import openpose_frames, thesis_csv_frames
from hri_intent.live.robot import RecordingRobot
from hri_intent.live.system import InteractionSystem
from hri_intent.observations import (
    FaceObservation,
    Frame,
    PersonObservation,
    RecordingError,
    SourceStats,
)


def body(cx=320.0, cy=200.0):
    j = np.zeros((25, 3))
    j[[0, 1, 2, 5, 8], :] = [
        [cx, cy - 60, 0.9],
        [cx, cy, 0.9],
        [cx - 50, cy, 0.9],
        [cx + 50, cy, 0.9],
        [cx, cy + 150, 0.9],
    ]
    return j


def run_frames(people_per_frame, gate="open", fps=10.0):
    s = InteractionSystem(config=SystemConfig(gate=gate), robot=RecordingRobot())
    events = []
    for i, people in enumerate(people_per_frame):
        events += s.step(Frame(i / fps, (640, 480), tuple(PersonObservation(joints=j) for j in people), i))
    events += s.finish()
    return s, events


def _scores_are_sane(s):
    for st in s.people.values():
        r = st.intent
        assert r is not None
        for v in (r.gaze, r.head, r.posture, r.fused):
            assert math.isnan(v) or 0.0 <= v <= 1.0


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_coordinates(value):
    j = body()
    j[4] = (value, 100, 0.9)  # right wrist
    j[2, 0] = value  # right shoulder
    s, events = run_frames([[j]] * 30)
    assert [e["type"] for e in events][:1] == ["person_appeared"]
    _scores_are_sane(s)


def test_negative_and_huge_coordinates():
    j = body()
    j[3] = (-500, -800, 0.9)
    j[4] = (1e300, -1e300, 0.9)
    with np.errstate(over="ignore"):
        huge = j * 1e10  # 1e300 * 1e10 = inf
    s, events = run_frames([[j], [huge], [body()]] * 10)
    _scores_are_sane(s)
    assert all(math.isfinite(e["t"]) for e in events)


def test_all_zero_and_one_joint_frames():
    zero = np.zeros((25, 3))
    one = np.zeros((25, 3))
    one[0] = (320, 200, 0.9)
    s, events = run_frames([[zero]] * 5 + [[one]] * 20 + [[]] * 20)
    # an all-zero skeleton is nobody; a one-joint one is a person with nothing measurable
    kinds = [e["type"] for e in events]
    assert kinds.count("person_appeared") == 1 and kinds.count("person_left") == 1


def test_empty_people_lists():
    s, events = run_frames([[]] * 50)
    assert events == [] and s.frames == 50


def test_repeated_and_non_finite_stamps_are_skipped_and_backward_ones_cut():
    s = InteractionSystem(robot=RecordingRobot())
    for t in (0.0, 0.1, 0.1, 0.05, -3.0, 0.2, float("nan"), float("inf"), 1e300, 0.3):
        s.step(Frame(t, (640, 480), (PersonObservation(joints=body()),)))
    # 0.1 again, nan, inf and 1e300 are skipped; 0.05 and -3.0 go back in time: two cuts
    assert (s.frames, s.skipped_frames, s.time_cuts) == (6, 4, 2)


def test_a_face_with_broken_geometry():
    bad = FaceObservation(np.array([0.0, 0.0, -1.0]), np.full((3, 3), np.nan), np.array([np.nan] * 3), np.zeros(3))
    s = InteractionSystem(robot=RecordingRobot())
    s.step(Frame(0.0, (640, 480), (PersonObservation(face=bad, joints=body()),)))
    r = next(iter(s.people.values())).intent
    assert "gaze" not in r.measured and "head" not in r.measured and "posture" in r.measured


def test_wrong_joint_shapes_are_an_error():
    s = InteractionSystem(robot=RecordingRobot())
    with pytest.raises(ValueError, match="25, 3"):
        s.step(Frame(0.0, (640, 480), (PersonObservation(joints=np.zeros((18, 3))),)))


@pytest.mark.parametrize(
    "text,match",
    [
        ('{"people": [{"pose_keypoints_2d": [1, 2, 3', "not valid JSON"),  # truncated
        ("\x00\xff garbage", "not valid JSON"),
        ('{"people": [{"pose_keypoints_2d": [1, 2, 3]}]}', "75 numbers"),  # wrong count
        ('{"people": [{"pose_keypoints_2d": ' + json.dumps(["a"] * 75) + "}]}", "non-numbers"),
        ('{"version": 1.3}', "no 'people' list"),
    ],
)
def test_bad_openpose_files_are_skipped_and_counted(tmp_path, text, match):
    d = tmp_path / "op"
    d.mkdir()
    good = {"people": [{"pose_keypoints_2d": body().ravel().tolist()}]}
    (d / "a_000.json").write_text(json.dumps(good))
    (d / "a_001.json").write_bytes(text.encode("latin-1"))
    (d / "a_002.json").write_text(json.dumps(good))
    stats = SourceStats()
    frames = list(openpose_frames(d, fps=10, stats=stats))
    assert len(frames) == 2 and len(stats.skipped) == 1
    assert "a_001.json" in stats.skipped[0] and match in stats.skipped[0]


@pytest.mark.parametrize(
    "text,match,row_fault",
    [
        ("", "empty file", False),
        ("time,x\n1,2\n", "missing column", False),
        (
            ",".join(f"pose_keypoints_2d/{i}" for i in range(75)) + "\n" + ",".join(["1"] * 40) + "\n",
            r":2: 40 columns",
            True,
        ),
        (
            ",".join(f"pose_keypoints_2d/{i}" for i in range(75)) + "\n" + ",".join(["x"] * 75) + "\n",
            r":2: not a number",
            True,
        ),
        (",".join(f"pose_keypoints_2d/{i}" for i in range(75)) + "\n", "no frames", False),
    ],
)
def test_bad_thesis_csv_is_an_error_naming_file_and_line(tmp_path, text, match, row_fault):
    p = tmp_path / "rec.csv"
    p.write_text(text)
    with pytest.raises(RecordingError, match=match) as e:
        read_thesis_recording(p)
    assert "rec.csv" in str(e.value)
    if row_fault:  # the live source skips and counts a row it cannot read
        stats = SourceStats()
        assert list(thesis_csv_frames(p, stats=stats)) == [] and stats.bad == {"unreadable CSV row": 1}
        assert "rec.csv:2" in stats.skipped[0]
    else:
        with pytest.raises(RecordingError):
            list(thesis_csv_frames(p))


def test_openface_failed_frames_are_counted(tmp_path):
    header = "frame, face_id, timestamp, confidence, success, pose_Tx, pose_Ty, pose_Tz, pose_Rx, pose_Ry, pose_Rz"
    p = tmp_path / "of.csv"
    p.write_text(
        header + "\n1, 0, 0.0, 0.9, 1, 0, 0, 800, 0, 0, 0\n2, 0, 0.1, 0.0, 0, 0, 0, 0, 0, 0, 0\n"
        "3, 0, 0.2, 0.9, 1, 0, 0, -5, 0, 0, 0\n"
    )
    rows = read_openface_csv(p)
    assert rows[1].face is not None and rows[2].face is None and rows[3].face is None  # z <= 0: no face


def test_run_cli_reports_bad_files_with_their_name(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("nonsense\n")
    assert main(["run", "--source", str(bad), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "bad.csv" in err and "missing column" in err


def test_a_video_that_ends_early_stops_cleanly(tmp_path):
    cv2 = pytest.importorskip("cv2")
    pytest.importorskip("mediapipe")
    from hri_intent.vision import video_frames

    p = tmp_path / "cut.mp4"
    w = cv2.VideoWriter(str(p), cv2.VideoWriter_fourcc(*"mp4v"), 10, (64, 48))
    for _ in range(5):
        w.write(np.zeros((48, 64, 3), np.uint8))
    w.release()
    data = p.read_bytes()
    p.write_bytes(data[: len(data) // 2])  # truncated file
    stats = SourceStats()
    try:
        frames = list(video_frames(p, stats=stats, vision=VisionConfig(max_faces=1)))
    except RecordingError as e:
        assert "cut.mp4" in str(e)  # nothing readable: a clear error
    else:
        assert len(frames) == stats.frames <= 5
