"""Peak resident memory (VmHWM) of ``hri-intent run`` on a 640x480 video of one person or four
(scikit-image's astronaut with +-3 grey levels of sensor noise; four smaller copies side by side),
for the default [vision] settings and lighter ones, and what each part of the front end holds.

    python experiments/live_memory.py [--frames 300]

Two tables go to stdout (Markdown). The first: each variant's ``run`` in a process of its own, its
peak resident memory (the kernel's high-water mark of the finished process) and frame rate. The
second: the memory each part adds (MediaPipe's graphs when made and once run, the HOG people
detector, the interaction system's step), the front end and InteractionSystem in this process
with ``workers = 1`` (the same graphs as with 2; one call at a time, so each growth of the resident
memory belongs to the call that made it), against the process's own baseline (interpreter, numpy,
hri_intent with its core and bundle, OpenCV and MediaPipe imported).
"""

from __future__ import annotations

import argparse
import collections
import itertools
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

VARIANTS = {
    "defaults": [],
    "--low-memory": ["--low-memory"],
    "--max-faces 1": ["--max-faces", "1"],
}


def rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def scene(people: int):
    """The 640x480 BGR still: the astronaut 360 px tall, or ``people`` copies side by side."""
    import cv2
    import numpy as np
    from skimage import data

    astronaut = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    canvas = np.full((480, 640, 3), 90, np.uint8)
    if people == 1:
        canvas[60:420, 140:500] = cv2.resize(astronaut, (360, 360))
    else:
        side = 640 // people
        for k in range(people):
            canvas[160 : 160 + side, k * side : (k + 1) * side] = cv2.resize(astronaut, (side, side))
    return canvas


def noisy_frames(people: int, frames: int):
    import numpy as np

    canvas = scene(people)
    rng = np.random.default_rng(0)
    for _ in range(frames):
        yield np.clip(canvas.astype(np.int16) + rng.integers(-3, 4, canvas.shape), 0, 255).astype(np.uint8)


def write_video(path: Path, people: int, frames: int) -> None:
    import cv2

    out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 30, (640, 480))
    for image in noisy_frames(people, frames):
        out.write(image)
    out.release()


def run_peak(video: Path, flags: list[str]) -> tuple[float, str]:
    """(peak resident MB, frame rate) of ``hri-intent run`` on ``video`` in a child process."""
    command = [sys.executable, "-m", "hri_intent", "run", "--source", str(video), "--robot", "none"]
    with tempfile.TemporaryFile("w+") as err:  # a file, not a pipe: the child is reaped by wait4 (its rusage)
        child = subprocess.Popen([*command, "--events", os.devnull, "--no-progress", *flags], stderr=err)
        _, status, usage = os.wait4(child.pid, 0)
        child.returncode = os.waitstatus_to_exitcode(status)
        err.seek(0)
        log = err.read()
    if child.returncode != 0:
        raise SystemExit(log)
    fps = re.search(r"\(([\d.]+) FPS\)", log)
    return usage.ru_maxrss / 1024, fps.group(1) if fps else "?"


GRAPHS = {  # module of mediapipe.solutions, class
    "pose": "Pose",
    "face_mesh": "FaceMesh",
    "face_detection": "FaceDetection",
    "hands": "Hands",
}


def graphs_made(people: int, frames: int, options: dict) -> dict:
    """The MediaPipe graphs the front end makes on the video (their keywords, how many) and the
    process's peak and baseline (interpreter, numpy, hri_intent with core and bundle, OpenCV,
    MediaPipe, scikit-image), MB: the front end and InteractionSystem in this process."""
    import resource

    import mediapipe as mp

    from hri_intent.live.robot import RecordingRobot
    from hri_intent.live.system import InteractionSystem
    from hri_intent.vision import MediaPipeFrontEnd
    from hri_intent.vision.config import VisionConfig

    made = collections.Counter()
    for module, cls in GRAPHS.items():
        graph_class = getattr(getattr(mp.solutions, module), cls)

        def init(self, _init=graph_class.__init__, _name=f"{module}.{cls}", **keywords):
            made[json.dumps([_name, keywords], sort_keys=True)] += 1
            _init(self, **keywords)

        graph_class.__init__ = init
    images = noisy_frames(people, frames)
    first = next(images)  # scikit-image loaded before the baseline; one frame in memory at a time
    system = InteractionSystem(robot=RecordingRobot())
    baseline = rss_mb()
    with MediaPipeFrontEnd(VisionConfig(**options)) as front_end:
        for i, image in enumerate(itertools.chain([first], images)):
            system.step(front_end.process(image, i / 30, i))
        after = rss_mb()
    system.close()
    return {
        "baseline": baseline,
        "after all frames": after,
        "peak": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "graphs": dict(made),
    }


def graph_cost(graph: str, people: int) -> float:
    """Resident MB one graph (``graph``: graphs_made's key) holds once made and run 10 times on the
    scene (RGB; two graphs made, their mean)."""
    import cv2
    import mediapipe as mp

    name, keywords = json.loads(graph)
    module, cls = name.split(".")
    rgb = cv2.cvtColor(scene(people), cv2.COLOR_BGR2RGB)
    before = rss_mb()
    graphs = []
    for _ in range(2):
        graphs.append(getattr(getattr(mp.solutions, module), cls)(**keywords))
        for _ in range(10):
            graphs[-1].process(rgb)
    return (rss_mb() - before) / 2


def in_child(*args: str) -> object:
    out = subprocess.run([sys.executable, __file__, *args], capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--graphs", help=argparse.SUPPRESS)  # people and [vision] options (JSON): graphs_made here
    ap.add_argument("--cost", help=argparse.SUPPRESS)  # a graph and people (JSON): graph_cost here
    args = ap.parse_args()
    if args.graphs is not None:
        print(json.dumps(graphs_made(*json.loads(args.graphs)[:1], args.frames, json.loads(args.graphs)[1])))
        return
    if args.cost is not None:
        print(json.dumps(graph_cost(*json.loads(args.cost))))
        return
    print("| `run` (640x480, 300 frames) | one person: peak MB | FPS | four people: peak MB | FPS |")
    print("|---|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        videos = {n: Path(tmp) / f"astronaut{n}.avi" for n in (1, 4)}
        for n, path in videos.items():
            write_video(path, n, args.frames)
        for name, flags in VARIANTS.items():
            cells = []
            for path in videos.values():
                peak, fps = run_peak(path, flags)
                cells += [f"{peak:.0f}", fps]
            print(f"| {name} | " + " | ".join(cells) + " |", flush=True)
    runs = {
        f"{'one person' if n == 1 else 'four people'}, {label}": in_child(
            "--frames", str(args.frames), "--graphs", json.dumps([n, options])
        )
        for n in (1, 4)
        for label, options in (("defaults", {}), ("low_memory", {"low_memory": True}))
    }
    kinds = sorted({g for run in runs.values() for g in run["graphs"]})
    cost = {g: in_child("--cost", json.dumps([g, 1])) for g in kinds}
    print()
    print("| part (MB; graphs: how many x MB each) | " + " | ".join(runs) + " |")
    print("|---|" + "---:|" * len(runs))
    print(
        "| baseline: python, numpy, hri_intent (core, bundle), OpenCV, MediaPipe | "
        + " | ".join(f"{run['baseline']:.0f}" for run in runs.values())
        + " |"
    )
    for g in kinds:
        name, keywords = json.loads(g)
        shown = ", ".join(f"{k}={v}" for k, v in keywords.items())
        cells = [f"{run['graphs'].get(g, 0)} x {cost[g]:.0f}" if g in run["graphs"] else "-" for run in runs.values()]
        print(f"| {name}({shown}) | " + " | ".join(cells) + " |")
    for label in ("the rest (HOG, frames, crops, thread heaps)", "after all frames", "peak"):
        cells = []
        for run in runs.values():
            graphs = sum(k * cost[g] for g, k in run["graphs"].items())
            value = run["after all frames"] - run["baseline"] - graphs if label.startswith("the rest") else run[label]
            cells.append(f"{value:.0f}")
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
