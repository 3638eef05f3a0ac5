"""The live loop pinned to one core (issue 16: a weak board gives the detector one core or less).

Each setting runs in its own process under ``taskset -c 0`` (one core of this
machine, shared with whatever else the scheduler puts there): the MediaPipe
front end + InteractionSystem on 640x480 frames of one person (skimage's
astronaut, panning +-24 px sideways over 2 s, so the trackers have something
to follow), frames handed over in memory (no video decoding: a camera's
frames arrive decoded). Per run: wall frames per second and CPU ms per frame
(process time, every thread) over the frames after a warm-up; the settings
run interleaved, several times, and the rows are the medians.

    python benchmarks/bench_onecore.py            # the rows alone
    python benchmarks/bench_onecore.py --child pose_every_3 --frames 150   # one run (what the parent starts)
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

# VisionConfig values per setting; the rest are the defaults (max_faces 6, workers 2). The default
# first (the others' reference), then lighter and lighter; last the heavier pose on every frame
SETTINGS = {
    "default": {},
    "no_iris": {"refine_landmarks": False},
    "pose_every_3": {"pose_every": 3},
    "no_iris_pose_every_3": {"refine_landmarks": False, "pose_every": 3},
    "pose_every_1": {"pose_every": 1},
}
QUICK_SETTINGS = ("default", "pose_every_1")  # the default (pose_every 2) and a pose on every frame
WARM_UP = 15  # frames before the timing starts (graph start-up, the detectors' first finds)


def _frames(n: int):
    import cv2
    import numpy as np
    from skimage import data

    img = cv2.resize(cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR), (640, 480))
    out = []
    for i in range(n):
        dx = 24.0 * np.sin(2 * np.pi * i / 60)  # px, one period per 2 s at 30 FPS
        m = np.float32([[1, 0, dx], [0, 1, 0]])
        out.append(cv2.warpAffine(img, m, (640, 480), borderMode=cv2.BORDER_REPLICATE))
    return out


def child(setting: str, n: int) -> dict:
    """One run of one setting in this process: {fps, cpu_ms, faces}."""
    from hri_intent.config import VisionConfig
    from hri_intent.live.robot import RecordingRobot
    from hri_intent.live.system import InteractionSystem
    from hri_intent.vision import MediaPipeFrontEnd

    v = VisionConfig(**SETTINGS[setting]).validate()
    frames = _frames(WARM_UP + n)
    fe = MediaPipeFrontEnd(v)
    s = InteractionSystem(robot=RecordingRobot())
    faces, c0, t0 = 0, 0.0, 0.0
    for i, img in enumerate(frames):
        if i == WARM_UP:
            c0, t0 = time.process_time(), time.perf_counter()
        f = fe.process(img, i / 30, i)
        s.step(f)
        if i >= WARM_UP:
            faces += sum(p.face is not None for p in f.people)
    cpu, wall = time.process_time() - c0, time.perf_counter() - t0
    fe.close()
    return {"fps": n / wall, "cpu_ms": cpu / n * 1e3, "faces": faces / n}


def run(quick: bool) -> list[dict]:
    names = QUICK_SETTINGS if quick else tuple(SETTINGS)
    if shutil.which("taskset") is None or not hasattr(os, "sched_getaffinity"):
        return [
            {
                "name": "live_one_core",
                "ours_us": None,
                "reference_us": None,
                "ratio": None,
                "reference": "skipped: no taskset (util-linux) here",
            }
        ]
    try:
        import cv2  # noqa: F401
        import mediapipe  # noqa: F401
    except ImportError:
        return [
            {
                "name": "live_one_core",
                "ours_us": None,
                "reference_us": None,
                "ratio": None,
                "reference": "skipped: the vision extra is not installed",
            }
        ]
    repeats, n = (3, 90) if quick else (5, 150)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    runs: dict[str, list[dict]] = {s: [] for s in names}
    load = [os.getloadavg()[0]]
    for _ in range(repeats):
        for s in names:  # interleaved: a neighbour's burst hits every setting alike
            out = subprocess.run(
                ["taskset", "-c", "0", sys.executable, str(Path(__file__).resolve()), "--child", s, "--frames", str(n)],
                env=env,
                capture_output=True,
                text=True,
                check=True,
            )
            runs[s].append(json.loads(out.stdout.strip().splitlines()[-1]))
        load.append(os.getloadavg()[0])
    rows, base = [], None
    for s in names:
        cpu_us = statistics.median(r["cpu_ms"] for r in runs[s]) * 1e3
        fps = [r["fps"] for r in runs[s]]
        base = base or cpu_us
        what = ", ".join(f"{k} {v}" for k, v in SETTINGS[s].items()) or "VisionConfig defaults (max_faces 6, workers 2)"
        rows.append(
            {
                "name": f"live_one_core_{s}",
                "ours_us": cpu_us,
                "reference_us": None if s == "default" else base,
                "ratio": None if s == "default" else base / cpu_us,
                "reference": f"taskset -c 0, 640x480, 1 person: {what}; CPU time per frame, median of {repeats} runs "
                f"x {n} frames; wall {statistics.median(fps):.1f} FPS (runs {min(fps):.1f}-{max(fps):.1f}); "
                f"{statistics.median(r['faces'] for r in runs[s]):.2f} faces/frame"
                + ("" if s == "default" else "; reference = default, same run")
                + f"; load avg {min(load):.1f}-{max(load):.1f}",
            }
        )
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--child", choices=tuple(SETTINGS), help="measure this setting once, in this process (JSON out)")
    ap.add_argument("--frames", type=int, default=150)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.child, args.frames)))
        return 0
    for r in run(args.quick):
        ratio = f"{r['ratio']:.2f}" if r["ratio"] is not None else "-"
        ours = f"{r['ours_us'] / 1e3:.1f} ms" if r["ours_us"] is not None else "-"
        print(f"{r['name']:30s} {ours:>9s} {ratio:>6s}  {r['reference']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
