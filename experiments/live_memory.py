"""Resident memory of the live system at 640x480, one person (scikit-image's astronaut with +-3 grey levels
of sensor noise), stage by stage, for the default [vision] settings and lighter ones.

    python experiments/live_memory.py [--frames 300]

Each variant runs in a process of its own; the table goes to stdout (Markdown). The stages: the
interpreter with numpy; hri_intent and its core; OpenCV and MediaPipe imported; the front end made (its
graphs loaded); after the first frame; after all frames (warm: every graph and buffer made); the peak.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

VARIANTS = {
    "defaults": {},
    "max_faces = 1 (no face detector, body detector, face tiles)": {"max_faces": 1},
    "max_faces = 1, workers = 1": {"max_faces": 1, "workers": 1},
    "max_faces = 1, workers = 1, mirror_mesh = false": {"max_faces": 1, "workers": 1, "mirror_mesh": False},
    "body_every = 0 (no body detector, no tiles)": {"body_every": 0},
    "face_tiles = false": {"face_tiles": False},
    "refine_landmarks = false": {"refine_landmarks": False},
}


def rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def measure(options: dict, frames: int) -> dict:
    import resource

    import numpy as np

    row = {"python + numpy": rss_mb()}
    from hri_intent.live.robot import RecordingRobot
    from hri_intent.live.system import InteractionSystem

    system = InteractionSystem(robot=RecordingRobot())
    row["+ hri_intent (core, bundle)"] = rss_mb()
    import cv2
    import mediapipe  # noqa: F401
    from skimage import data

    row["+ OpenCV, MediaPipe"] = rss_mb()
    from hri_intent.vision import MediaPipeFrontEnd
    from hri_intent.vision.config import VisionConfig

    canvas = np.full((480, 640, 3), 90, np.uint8)
    canvas[60:420, 140:500] = cv2.resize(cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR), (360, 360))
    front_end = MediaPipeFrontEnd(VisionConfig(**options))
    row["+ front end made"] = rss_mb()
    rng = np.random.default_rng(0)
    for i in range(frames):
        noisy = np.clip(canvas.astype(np.int16) + rng.integers(-3, 4, canvas.shape), 0, 255).astype(np.uint8)
        system.step(front_end.process(noisy, i / 30, i))
        if i == 0:
            row["after the first frame"] = rss_mb()
        if i == frames // 2:
            row["half-way"] = rss_mb()
    row["after all frames"] = rss_mb()
    row["peak"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    front_end.close()
    system.close()
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--one", help=argparse.SUPPRESS)  # a variant's options (JSON): run in this process
    args = ap.parse_args()
    if args.one is not None:
        print(json.dumps(measure(json.loads(args.one), args.frames)))
        return
    rows = {}
    for name, options in VARIANTS.items():
        out = subprocess.run(
            [sys.executable, __file__, "--frames", str(args.frames), "--one", json.dumps(options)],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        rows[name] = json.loads(out.strip().splitlines()[-1])
    stages = list(next(iter(rows.values())))
    print("| [vision] | " + " | ".join(stages) + " |")
    print("|---|" + "---:|" * len(stages))
    for name, row in rows.items():
        print(f"| {name} | " + " | ".join(f"{row[s]:.0f}" for s in stages) + " |")


if __name__ == "__main__":
    main()
