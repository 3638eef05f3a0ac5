"""Each script of examples/ runs as a user would run it (a subprocess, a timeout) and does what it says."""

from __future__ import annotations

import inspect
import json
import subprocess
import sys
from pathlib import Path

import pytest

from hri_intent import Frame

from .package_run import ENV, demo_lines

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def run_example(name: str, *args: str, timeout: float = 120, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(EXAMPLES / name), *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=check,
        cwd=ROOT,
        env=ENV,
    )


def test_own_landmarks_scores_a_face_and_a_body_and_says_when_posture_alone_counts():
    out = run_example("own_landmarks.py").stdout
    assert "face and body: potential_intent=True" in out
    assert "body only, no face channel: potential_intent=True fused=1.00" in out
    # The safe default (a face is required unless the source has no face channel) comes with
    # Frame(face_channel=True) as the default; where it is in, posture alone gives no intent.
    if inspect.signature(Frame).parameters["face_channel"].default is True:
        assert "body only, default: potential_intent=False" in out


def test_greet_on_engagement_greets_each_engaged_person_and_hears_the_demo_gestures():
    out = run_example("greet_on_engagement.py").stdout.splitlines()
    greetings = [line for line in out if "engaged: say 'Hello" in line]
    engaged_events = [e for e in map(json.loads, demo_lines()) if e["type"] == "intent_changed" and e["intent"]]
    assert len(greetings) == len(engaged_events) > 0
    labels = [line.rsplit(" ", 1)[1] for line in out if "greeted with" in line]
    assert labels == ["wave_right", "handshake_right", "wave_left", "bow"]


def test_replay_recording_prints_the_demo_s_events():
    proc = run_example("replay_recording.py")
    assert proc.stdout.splitlines() == demo_lines()
    assert "4 gesture" in proc.stderr


def test_batch_videos_summarises_each_video_of_a_folder(tmp_path):
    cv2 = pytest.importorskip("cv2")
    pytest.importorskip("mediapipe")
    import numpy as np

    folder = tmp_path / "videos"
    folder.mkdir()
    writer = cv2.VideoWriter(str(folder / "empty_room.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 10, (160, 120))
    for i in range(10):  # a grey gradient that drifts: nobody in view
        writer.write(np.full((120, 160, 3), 60 + 5 * i, np.uint8))
    writer.release()
    (folder / "notes.txt").write_text("not a video")
    summary = tmp_path / "summary.json"
    out = run_example("batch_videos.py", str(folder), "--json", str(summary), timeout=300).stdout
    assert out.splitlines() == ["empty_room.avi: 0 people, 0 engaged, gestures: none"]
    assert json.loads(summary.read_text()) == [{"video": "empty_room.avi", "people": 0, "engaged": 0, "gestures": []}]


def test_batch_videos_says_when_a_folder_has_no_video(tmp_path):
    proc = run_example("batch_videos.py", str(tmp_path), check=False)
    assert proc.returncode != 0
    assert "no video" in proc.stderr
