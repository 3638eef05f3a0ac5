"""OpenPose --write_json folders, the tracker, and the gestures CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hri_intent import RecordingError, read_thesis_recording
from hri_intent.cli import main
from hri_intent.io.openpose import read_openpose_folder
from hri_intent.live.tracker import PersonTracker, track_people

from .test_segment_angles import body


def write_frames(folder, frames):
    folder.mkdir(parents=True, exist_ok=True)
    for i, people in enumerate(frames):
        data = {
            "version": 1.3,
            "people": [{"person_id": [-1], "pose_keypoints_2d": p.reshape(-1).tolist()} for p in people],
        }
        (folder / f"clip_{i:012d}_keypoints.json").write_text(json.dumps(data))


def shifted(j, dx):
    out = j.copy()
    present = ~((out[:, 0] == 0) & (out[:, 1] == 0))
    out[present, 0] += dx
    return out


def test_two_people_crossing_keep_their_ids(tmp_path):
    # A walks right, B walks left; they pass each other (OpenPose lists them in
    # arbitrary order each frame). Steps of 10 px = 0.1 shoulder widths per frame.
    frames = []
    for k in range(40):
        a = shifted(body(), -200 + 10 * k)
        b = shifted(body(), 200 - 10 * k)
        b[:, 1] += np.where(b[:, 1] != 0, 15, 0)  # B stands a little lower
        frames.append([a, b] if k % 3 else [b, a])
    write_frames(tmp_path / "cross", frames)
    loaded, errors = read_openpose_folder(tmp_path / "cross", fps=10)
    assert errors == [] and len(loaded) == 40
    per = track_people(loaded)
    assert len(per) == 2
    tracks = sorted(per.values(), key=lambda tj: tj[1][0, 1, 0])  # by starting neck x
    xs_a = tracks[0][1][:, 1, 0]
    xs_b = tracks[1][1][:, 1, 0]
    assert np.all(np.diff(xs_a) > 0) and np.all(np.diff(xs_b) < 0)  # each id kept its own walker


def test_ids_retire_after_being_unseen():
    tr = PersonTracker(max_unseen_s=1.0)
    j = body()
    assert tr.update(0.0, [j]) == [0]
    assert tr.update(0.5, []) == []
    assert tr.update(0.9, [j]) == [0]
    assert tr.update(2.5, [j]) == [1]  # unseen for 1.6 s: a new person


def test_bad_files_are_reported_or_skipped(tmp_path):
    write_frames(tmp_path / "f", [[body()], [body()], []])
    (tmp_path / "f" / "clip_000000000003_keypoints.json").write_text('{"people": [{"pose_keypoints_2d": [1, 2')
    (tmp_path / "f" / "clip_000000000004_keypoints.json").write_text('{"people": [{"pose_keypoints_2d": [1, 2, 3]}]}')
    with pytest.raises(RecordingError, match="not valid JSON"):
        read_openpose_folder(tmp_path / "f")
    frames, errors = read_openpose_folder(tmp_path / "f", on_error="skip")
    assert len(frames) == 3 and len(errors) == 2 and "75 numbers" in errors[1]
    assert frames[2].people == []
    with pytest.raises(RecordingError, match="not found"):
        read_openpose_folder(tmp_path / "missing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(RecordingError, match="no OpenPose"):
        read_openpose_folder(tmp_path / "empty")


def test_nan_joints_count_as_missing(tmp_path):
    j = body()
    j[4] = np.nan
    write_frames(tmp_path / "n", [[j]])
    (frame,), _ = read_openpose_folder(tmp_path / "n")
    assert np.all(frame.people[0][4] == 0)


def test_thesis_csv_reader_errors(tmp_path):
    f = tmp_path / "empty.csv"
    f.write_text("")
    with pytest.raises(RecordingError, match="empty"):
        read_thesis_recording(f)
    f.write_text("a,b\n1,2\n")
    with pytest.raises(RecordingError, match="pose_keypoints_2d"):
        read_thesis_recording(f)
    header = ",".join(f"pose_keypoints_2d/{i}" for i in range(75))
    f.write_text(header + "\n" + ",".join(["1"] * 75) + "\n" + ",".join(["1"] * 10) + "\n")
    with pytest.raises(RecordingError, match=":3: 10 columns"):
        read_thesis_recording(f)
    f.write_text(header + "\n")
    with pytest.raises(RecordingError, match="no frames"):
        read_thesis_recording(f)


def test_gestures_cli_json_lines(thesis_dir, capsys):
    assert main(["gestures", str(thesis_dir / "bow_gesture" / "bow.csv"), "--json"]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.strip().splitlines()]
    assert lines and all({"person", "start_s", "end_s", "label", "score"} <= set(x) for x in lines)
    assert {x["label"] for x in lines} == {"bow"}


def test_gestures_cli_on_an_openpose_folder(tmp_path, thesis_dir, capsys):
    rec = read_thesis_recording(thesis_dir / "bow_gesture" / "bow.csv")
    n = 400
    write_frames(tmp_path / "bow", [[rec.joints[i]] for i in range(n)])
    assert main(["gestures", str(tmp_path / "bow"), "--fps", "10"]) == 0
    out = capsys.readouterr()
    assert "bow" in out.out and "1 person(s)" in out.err
