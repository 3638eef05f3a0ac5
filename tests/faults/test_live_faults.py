"""Faults in the live loop: clocks that jump, robots that raise or block, stop signals, full disks.

Each test does the fault and checks what was kept: every event line whole, the people in view closed with
``person_left``, the video readable, one line of error (no traceback), and no hang (every subprocess has a
timeout)."""

from __future__ import annotations

import csv
import json
import logging
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import hri_intent
from hri_intent.config import SystemConfig
from hri_intent.io.sources import thesis_csv_frames
from hri_intent.live.robot import CallbackRobot, RecordingRobot
from hri_intent.live.runner import StopSignals, run_system
from hri_intent.live.system import InteractionSystem
from hri_intent.observations import Frame, PersonObservation

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "python" / "hri_intent" / "data" / "demo_recording.csv"
# the hri_intent this test imports (installed, or the source tree with its built core), for the subprocesses
PYTHON_PATH = str(Path(hri_intent.__file__).resolve().parents[1])


def _cli(*args: str, timeout: float = 120, preexec=None, **kw) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": PYTHON_PATH + os.pathsep + os.environ.get("PYTHONPATH", "")}
    return subprocess.Popen(
        [sys.executable, "-m", "hri_intent", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        preexec_fn=preexec,
        **kw,
    )


def _events(path: Path) -> list[dict]:
    """Every line of an events file, each one whole JSON (a cut-off line fails here)."""
    text = path.read_text(encoding="utf-8")
    assert text == "" or text.endswith("\n"), "the last event line is cut off"
    return [json.loads(line) for line in text.splitlines()]


def _long_recording(path: Path, repeats: int) -> Path:
    """The demo recording ``repeats`` times one after another (the time column shifted), for runs long enough to
    be stopped."""
    with DEMO.open(newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    t_col = header.index("time")
    times = [float(r[t_col]) for r in body]
    span = times[-1] - times[0] + 1.0
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for k in range(repeats):
            for r in body:
                r = list(r)
                r[t_col] = f"{float(r[t_col]) + k * span:.3f}"
                w.writerow(r)
    return path


def _video_frames(path: Path) -> int:
    import cv2

    cap = cv2.VideoCapture(str(path))
    try:
        return int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) if cap.isOpened() else 0
    finally:
        cap.release()


def _skeleton(x: float = 320.0, y: float = 240.0) -> np.ndarray:
    j = np.zeros((25, 3))
    for i, (dx, dy) in {
        0: (0, -60),
        1: (0, 0),
        2: (-40, 0),
        5: (40, 0),
        8: (0, 120),
        3: (-50, 60),
        6: (50, 60),
    }.items():
        j[i] = (x + dx, y + dy, 0.9)
    return j


# ------------------------------------------------------------------ time


def test_a_clock_jump_back_is_a_cut_in_time_not_a_blind_spot():
    """A camera restart: the stamps start again from 0 after 6 s. Everybody leaves at the jump, the frames
    after it are tracked (a new id, engaged again with the gate open), nothing is skipped."""
    s = InteractionSystem(config=SystemConfig(gate="open"), robot=RecordingRobot())
    frames = [Frame(i / 10, (640, 480), (PersonObservation(joints=_skeleton()),), i) for i in range(60)]
    frames += [Frame(i / 10, (640, 480), (PersonObservation(joints=_skeleton()),), 60 + i) for i in range(60)]
    events = list(s.run(frames))
    people = [(e["type"], e["person"]) for e in events if e["type"].startswith("person")]
    assert people == [("person_appeared", 0), ("person_left", 0), ("person_appeared", 1), ("person_left", 1)]
    assert s.frames == 120 and s.skipped_frames == 0 and s.time_cuts == 1


def test_a_clock_jump_ahead_beyond_the_gap_is_a_cut_and_an_absurd_stamp_is_skipped():
    s = InteractionSystem(config=SystemConfig(max_time_gap_s=5.0), robot=RecordingRobot())
    times = [i / 10 for i in range(20)] + [1e300, float("nan")] + [60 + i / 10 for i in range(20)]
    for i, t in enumerate(times):
        s.step(Frame(t, (640, 480), (PersonObservation(joints=_skeleton()),), i))
    assert (s.frames, s.skipped_frames, s.time_cuts) == (40, 2, 1)


def test_one_absurd_time_in_a_recording_costs_one_frame(tmp_path):
    rec = tmp_path / "rec.csv"
    lines = DEMO.read_text().splitlines()
    t_col = lines[0].split(",").index("time")
    row = lines[100].split(",")
    row[t_col] = "1e300"
    lines[100] = ",".join(row)
    rec.write_text("\n".join(lines) + "\n")
    s = InteractionSystem(robot=RecordingRobot())
    gestures = [e for e in s.run(thesis_csv_frames(rec)) if e["type"] == "gesture"]
    assert s.frames >= len(lines) - 1 - 2 and s.time_cuts == 0
    assert len(gestures) == 4  # the demo's four greetings, as without the bad row


# ------------------------------------------------------------------ the robot


def _demo_gestures(robot) -> tuple[list[dict], InteractionSystem]:
    with InteractionSystem(robot=robot) as s:
        events = list(s.run(thesis_csv_frames(DEMO)))
    return events, s


def test_a_robot_callback_that_raises_is_logged_once_and_the_loop_goes_on(caplog):
    reference, _ = _demo_gestures(RecordingRobot())

    def broken(*_):
        raise RuntimeError("servo bus timeout")

    with caplog.at_level(logging.ERROR, logger="hri_intent"):
        events, s = _demo_gestures(CallbackRobot(raise_arm=broken, say=broken, show_image=broken))
    gestures = [(e["label"], e["t"]) for e in events if e["type"] == "gesture"]
    assert gestures == [(e["label"], e["t"]) for e in reference if e["type"] == "gesture"] and len(gestures) == 4
    assert s.robot_thread.errors >= 4 and s.behaviour.state == "rest"
    raised = [r for r in caplog.records if "raised" in r.getMessage()]
    assert {r.getMessage().split("'s ")[1].split(" ")[0] for r in raised} <= {"raise_arm", "say", "show_image"}
    assert len(raised) == len({r.getMessage() for r in raised})  # once per action, with its traceback
    assert all(r.exc_info is not None for r in raised)


def test_a_robot_callback_that_blocks_delays_only_the_robot():
    """Each ``say`` blocks 1 s: the frames and their events do not wait for it."""
    reference, _ = _demo_gestures(RecordingRobot())
    s = InteractionSystem(robot=CallbackRobot(say=lambda _text: time.sleep(1.0)))
    t0 = time.monotonic()
    events = [e for f in thesis_csv_frames(DEMO) for e in s.step(f)]
    stepping_s = time.monotonic() - t0
    events += s.finish()
    s.close()
    assert [e["label"] for e in events if e["type"] == "gesture"] == [
        e["label"] for e in reference if e["type"] == "gesture"
    ]
    assert stepping_s < 1.0  # three greetings say "Hi": 3 s if the robot ran inside the step


# ------------------------------------------------------------------ stops


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_a_stop_signal_finishes_the_run(tmp_path, sig):
    """systemd, docker stop, roslaunch, a closed terminal, Ctrl-C: exit 0, every event line whole, everybody in
    view left, the video readable, the summary said."""
    rec = _long_recording(tmp_path / "long.csv", 30)
    events, video = tmp_path / "events.jsonl", tmp_path / "out.mp4"
    p = _cli("run", "--source", str(rec), "--events", str(events), "--save-video", str(video), "--robot", "none",
             "--no-progress")  # fmt: skip
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not events.exists() or events.stat().st_size < 500):
        time.sleep(0.05)
    time.sleep(0.3)
    p.send_signal(sig)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 0, err
    assert f"stopped by {sig.name}" in err and "Traceback" not in err
    lines = _events(events)
    kinds = [e["type"] for e in lines]
    assert kinds.count("person_appeared") == kinds.count("person_left") >= 1
    assert 0 < _video_frames(video)


def test_a_stop_before_the_video_opens_still_writes_the_frames(tmp_path):
    """The video opens after 30 frames (their times give its rate): a stop at frame 10 writes those 10."""

    def frames():
        for i in range(100):
            if i == 10:
                os.kill(os.getpid(), signal.SIGINT)
            yield Frame(i / 10, (640, 480), (PersonObservation(joints=_skeleton()),), i)

    video = tmp_path / "early.mp4"
    out = tmp_path / "events.jsonl"
    with out.open("w") as f, StopSignals() as stop:
        summary = run_system(InteractionSystem(robot=RecordingRobot()), frames(), f, save_video=video, stop=stop)
    assert summary["stopped"] == "SIGINT" and summary["frames"] == 10
    assert _video_frames(video) == 10
    assert [e["type"] for e in _events(out)] == ["person_appeared", "person_left"]


def test_a_second_signal_ends_at_once(tmp_path):
    """A stop that takes too long (here a sink that hangs while closing) ends at the second signal: 143."""
    script = tmp_path / "hang.py"
    script.write_text(
        "import os, signal, sys, time\n"
        "from hri_intent.io.sources import thesis_csv_frames\n"
        "from hri_intent.live.runner import StopSignals, run_system\n"
        "from hri_intent.live.system import InteractionSystem\n"
        "from hri_intent.live.robot import RecordingRobot\n"
        "class Hang:\n"
        "    def on_frame(self, f, s): pass\n"
        "    def on_events(self, e): pass\n"
        "    def close(self):\n"
        "        print('closing', flush=True)\n"
        "        time.sleep(30)\n"
        "def frames():\n"
        f"    for i, f in enumerate(thesis_csv_frames({str(DEMO)!r})):\n"
        "        if i == 5: os.kill(os.getpid(), signal.SIGTERM)\n"
        "        yield f\n"
        "with StopSignals() as stop:\n"
        "    run_system(InteractionSystem(robot=RecordingRobot()), frames(), sys.stderr, sinks=[Hang()], stop=stop)\n"
    )
    env = {**os.environ, "PYTHONPATH": PYTHON_PATH}
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=env)  # fmt: skip
    assert p.stdout.readline().strip() == "closing"
    t0 = time.monotonic()
    p.send_signal(signal.SIGTERM)
    p.communicate(timeout=20)
    assert p.returncode == 128 + signal.SIGTERM and time.monotonic() - t0 < 10


# ------------------------------------------------------------------ outputs


def _limit_file_size(max_bytes: int):
    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails with EFBIG, as on a full disk
        resource.setrlimit(resource.RLIMIT_FSIZE, (max_bytes, max_bytes))

    return limit


def test_a_full_disk_under_the_events_is_one_error_and_no_cut_line(tmp_path):
    events = tmp_path / "events.jsonl"
    p = _cli("demo", "--events", str(events), "--robot", "none", "--no-progress", preexec=_limit_file_size(1000))
    _, err = p.communicate(timeout=120)
    assert p.returncode == 2, err
    error = [line for line in err.splitlines() if "error" in line.lower()]
    assert len(error) == 1 and str(events) in error[0] and "File too large" in error[0], err
    assert "Traceback" not in err
    assert 0 < len(_events(events))  # whole lines only, up to the limit


def test_events_to_a_device_that_is_full(tmp_path):
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full on this system")
    p = _cli("demo", "--events", "/dev/full", "--robot", "none", "--no-progress")
    _, err = p.communicate(timeout=120)
    assert p.returncode == 2 and "/dev/full" in err and "No space left on device" in err and "Traceback" not in err


@pytest.mark.parametrize("where", ["directory", "read-only"])
def test_events_that_cannot_be_written_there(tmp_path, where):
    if where == "directory":
        target = tmp_path
    else:
        if os.geteuid() == 0:
            pytest.skip("root writes into read-only folders")
        folder = tmp_path / "ro"
        folder.mkdir()
        folder.chmod(0o500)
        target = folder / "events.jsonl"
    p = _cli("demo", "--events", str(target), "--robot", "none", "--no-progress")
    _, err = p.communicate(timeout=120)
    assert p.returncode == 2 and str(target) in err and "unexpected" not in err and "Traceback" not in err


def test_a_video_that_cannot_be_finished_is_reported(tmp_path):
    pytest.importorskip("cv2")
    video, events = tmp_path / "out.mp4", tmp_path / "events.jsonl"
    p = _cli("demo", "--events", str(events), "--save-video", str(video), "--robot", "none", "--no-progress",
             preexec=_limit_file_size(20_000))  # fmt: skip
    _, err = p.communicate(timeout=180)
    assert p.returncode == 2, err
    assert "could not be finished" in err and str(video) in err and "Traceback" not in err
    assert len(_events(events)) == 28  # the events are all there


def test_max_seconds_ends_the_run_as_its_end_does(tmp_path):
    events = tmp_path / "events.jsonl"
    p = _cli("demo", "--max-seconds", "12", "--events", str(events), "--robot", "none", "--no-progress")
    _, err = p.communicate(timeout=120)
    assert p.returncode == 0, err
    lines = _events(events)
    assert lines[-1]["type"] == "person_left" and lines[-1]["t"] <= 12.5
    assert [e["type"] for e in lines].count("person_appeared") == [e["type"] for e in lines].count("person_left")


def test_reconnect_reaches_the_camera(monkeypatch):
    """--reconnect is the camera's reconnect (tests/faults/test_video_faults.py checks what the camera does)."""
    import hri_intent.io.sources as sources
    from hri_intent.cli import main

    seen = {}

    def fake_open_source(spec, **kw):
        seen.update(kw)
        return sources.FrameSource(iter(()))

    monkeypatch.setattr(sources, "open_source", fake_open_source)
    assert main(["run", "--source", "0", "--reconnect", "--robot", "none", "--no-progress"]) == 0
    assert seen["reconnect"] is True
