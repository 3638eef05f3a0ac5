"""Fault soak: the live system for minutes on a camera that is unplugged and replugged, a ROS master that is
killed and restarted, and a SIGTERM at the end; then checks what was kept.

    python tools/fault_soak.py [--minutes 10] [--out DIR] [--no-ros]

The camera is simulated (``camera_frames``' capture factory): a 640x480, 30 FPS view of scikit-image's
astronaut with +-3 grey levels of sensor noise that moves sideways now and then; it stops delivering twice for
8 s (reads fail, reopening fails until it is back). With ROS 1 (rospy, roscore), the node publishes to a
private roscore on a loopback port that is killed at 40 % of the run and restarted at 50 %. Outputs: the events
(JSON lines), the annotated video, an MCAP bag. At the end of the run the process sends itself SIGTERM.

Printed (JSON on stdout): frames, events, people, the faults seen; whether every event line is whole and every
person who appeared left; the video's and the bag's frame / message counts; resident memory every 10 s and its
slope after the first minute (MB per 10 minutes, least squares).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np


def rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


class SimulatedCamera:
    """A cv2.VideoCapture look-alike paced at ``fps``; ``outages`` are (start_s, end_s) of the run when it
    delivers nothing and cannot be opened."""

    def __init__(self, clock0: float, outages: list[tuple[float, float]], fps: float = 30.0):
        import cv2
        from skimage import data

        self.clock0, self.outages, self.fps = clock0, outages, fps
        self.canvas = np.full((480, 640, 3), 90, np.uint8)
        self.person = cv2.resize(cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR), (300, 300))
        self.rng = np.random.default_rng(0)
        self.n = 0
        self.next_t = time.monotonic()

    def _out(self) -> bool:
        t = time.monotonic() - self.clock0
        return any(a <= t < b for a, b in self.outages)

    def isOpened(self) -> bool:  # noqa: N802 (OpenCV's name)
        return not self._out()

    def read(self):
        self.next_t += 1 / self.fps
        wait = self.next_t - time.monotonic()
        if wait > 0:
            time.sleep(wait)
        else:
            self.next_t = time.monotonic()
        if self._out():
            return False, None
        self.n += 1
        x = 170 + int(120 * np.sin(self.n / 300))  # walks sideways and back every 60 s or so
        img = self.canvas.copy()
        img[90:390, x : x + 300] = self.person
        noise = self.rng.integers(-3, 4, img.shape, dtype=np.int16)
        return True, np.clip(img.astype(np.int16) + noise, 0, 255).astype(np.uint8)

    def set(self, *_):
        return True

    def get(self, *_):
        return 0.0

    def release(self) -> None:
        pass


def kill_roscore(roscore: subprocess.Popen, sig: int) -> None:
    """roscore, its rosmaster and rosout (roslaunch starts them in process groups of their own)."""
    children = subprocess.run(["pgrep", "-P", str(roscore.pid)], capture_output=True, text=True).stdout.split()
    for pid in [roscore.pid, *map(int, children)]:
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            pass
    roscore.wait()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--out", type=Path, default=Path("fault_soak_out"))
    ap.add_argument("--no-ros", action="store_true", help="without the ROS 1 node (no rospy here)")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s", stream=sys.stderr)
    log = logging.getLogger("hri_intent")
    run_s = 60 * args.minutes

    from hri_intent.config import SystemConfig
    from hri_intent.live.robot import RecordingRobot
    from hri_intent.live.runner import JsonLinesWriter, StopSignals, run_system
    from hri_intent.live.system import InteractionSystem
    from hri_intent.observations import FrameSource, SourceStats
    from hri_intent.ros.mcap_io import McapSink
    from hri_intent.vision.sources import camera_frames

    roscore = None
    sinks = []
    if not args.no_ros:
        port = free_port()
        os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{port}"
        os.environ["ROS_IP"] = "127.0.0.1"

        def start_roscore():
            return subprocess.Popen(
                ["roscore", "-p", str(port)],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                start_new_session=True,
            )

        roscore = start_roscore()
        import rosgraph

        t0 = time.monotonic()
        while not rosgraph.is_master_online() and time.monotonic() - t0 < 30:
            time.sleep(0.2)
        from hri_intent.ros.node import Ros1Sink

    clock0 = time.monotonic()
    outages = [(0.25 * run_s, 0.25 * run_s + 8), (0.7 * run_s, 0.7 * run_s + 8)]
    stats = SourceStats()
    frames = FrameSource(
        camera_frames(0, stats=stats, reconnect=True, capture_factory=lambda _i: SimulatedCamera(clock0, outages))
    )
    if not args.no_ros:
        sinks.append(Ros1Sink(camera_frame="camera", pace=False, full_wait_s=0.0))
    sinks.append(McapSink(args.out / "run.mcap", camera_frame="camera"))
    rss: list[tuple[float, float]] = []
    done = threading.Event()

    def sample() -> None:
        while not done.wait(10.0):
            rss.append((time.monotonic() - clock0, rss_mb()))

    def faults() -> None:
        nonlocal roscore
        if roscore is not None:
            if done.wait(0.4 * run_s):
                return
            log.warning("fault soak: killing roscore")
            kill_roscore(roscore, signal.SIGKILL)
            if done.wait(0.1 * run_s):
                return
            log.warning("fault soak: restarting roscore")
            roscore = start_roscore()
            if done.wait(0.5 * run_s):
                return
        elif done.wait(run_s):
            return
        log.warning("fault soak: SIGTERM")
        os.kill(os.getpid(), signal.SIGTERM)

    class Collect(logging.Handler):  # the run's warnings, for the report (rospy reconfigures the root logger)
        def emit(self, record: logging.LogRecord) -> None:
            notes.append([round(time.monotonic() - clock0), record.getMessage()[:160]])

    notes: list[list] = []
    collector = Collect(logging.WARNING)
    log.addHandler(collector)
    threading.Thread(target=sample, daemon=True).start()
    threading.Thread(target=faults, daemon=True).start()
    system = InteractionSystem(None, SystemConfig(), RecordingRobot())
    events_path, video = args.out / "events.jsonl", args.out / "run.mp4"
    with events_path.open("wb", buffering=0) as out, StopSignals() as stop, frames:
        summary = run_system(
            system, frames, JsonLinesWriter(out, str(events_path)), save_video=video, sinks=sinks, stop=stop
        )
    done.set()
    if roscore is not None:
        kill_roscore(roscore, signal.SIGTERM)

    text = events_path.read_text()
    lines = [json.loads(x) for x in text.splitlines()]
    kinds = [e["type"] for e in lines]
    import cv2

    cap = cv2.VideoCapture(str(video))
    video_frames = int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) if cap.isOpened() else 0
    cap.release()
    from mcap.reader import make_reader

    with (args.out / "run.mcap").open("rb") as f:
        bag_messages = sum(1 for _ in make_reader(f).iter_messages())
    warm = [(t, m) for t, m in rss if t >= 60]
    slope = float(np.polyfit([t for t, _ in warm], [m for _, m in warm], 1)[0]) * 600 if len(warm) > 2 else None
    report = {
        "minutes": args.minutes,
        "frames": summary["frames"],
        "stopped": summary["stopped"],
        "events": summary["events"],
        "people_appeared": kinds.count("person_appeared"),
        "people_left": kinds.count("person_left"),
        "lines_whole": text.endswith("\n"),
        "bad_frames": stats.bad,
        "dropped_frames": stats.dropped,
        "time_cuts": system.time_cuts,
        "video_frames": video_frames,
        "bag_messages": bag_messages,
        "rss_mb": [[round(t), round(m, 1)] for t, m in rss],
        "rss_slope_mb_per_10_min_after_1_min": None if slope is None else round(slope, 2),
        "ros_sink": sinks[0].summary() if not args.no_ros else None,
        "warnings": notes,
    }
    print(json.dumps(report, indent=1))
    ok = report["lines_whole"] and report["people_appeared"] == report["people_left"] and video_frames > 0
    return 0 if ok and bag_messages > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
