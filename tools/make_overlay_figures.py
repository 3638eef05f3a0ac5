"""Draws the annotated-video figures (docs/figures/overlay_*.png) with the real
system: the MediaPipe front end on synthetic scenes built from scikit-image's
sample images, and the bundled demo recording (thesis CSV, no image).

    python tools/make_overlay_figures.py [--prefix overlay_] [--out docs/figures]

* overlay_astronaut.png: the astronaut on a 640x480 frame, 3 s of frames
  (she is engaged by then);
* overlay_demo.png: the demo recording just after its first gesture (a blank canvas);
* overlay_group.png: several astronauts at different sizes on a textured
  background, 640x480; overlay_1080p.jpg: the same scene at 1920x1080.

Needs the vision extra and scikit-image.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import cv2
import numpy as np
from skimage import data

from hri_intent.io.sources import open_source
from hri_intent.live.annotate import draw_frame
from hri_intent.live.system import InteractionSystem
from hri_intent.vision import MediaPipeFrontEnd

FPS = 30.0
DEMO = Path(__file__).resolve().parents[1] / "python" / "hri_intent" / "data" / "demo_recording.csv"


def _bgr(rgb: np.ndarray) -> np.ndarray:
    return cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)


def astronaut_scene(size: tuple[int, int] = (640, 480)) -> np.ndarray:
    """The astronaut scaled to the frame's height, centred on a grey frame."""
    w, h = size
    img = np.full((h, w, 3), 90, np.uint8)
    a = cv2.resize(_bgr(data.astronaut()), (h, h), interpolation=cv2.INTER_AREA)
    x0 = (w - h) // 2
    img[:, x0 : x0 + h] = a
    return img


def group_scene(size: tuple[int, int]) -> np.ndarray:
    """A busy street-like scene: a brick and coffee texture, four astronauts
    side by side at different sizes (the smallest face too small to measure)."""
    w, h = size
    brick = cv2.cvtColor(data.brick(), cv2.COLOR_GRAY2BGR)
    tex = np.tile(brick, (h // brick.shape[0] + 1, w // brick.shape[1] + 1, 1))[:h, :w]
    coffee = cv2.resize(_bgr(data.coffee()), (w, h // 3))
    img = tex.copy()
    img[h - h // 3 :] = coffee  # a colourful, busy lower third
    a = _bgr(data.astronaut())[:, 110:400]  # a portrait: her head and shoulders, less of the background
    # (x centre, height) as fractions of the frame; the last one's face is too small to measure at 640x480
    for cx, fh in ((0.15, 0.70), (0.45, 0.85), (0.72, 0.55), (0.91, 0.31)):
        s = int(fh * h)
        sw = int(s * a.shape[1] / a.shape[0])
        p = cv2.resize(a, (sw, s), interpolation=cv2.INTER_AREA)
        x0 = int(cx * w - sw / 2)
        x0c, x1c = max(x0, 0), min(x0 + sw, w)
        img[h - s : h, x0c:x1c] = p[:, x0c - x0 : x1c - x0]
    return img


def run_still(image: np.ndarray, seconds: float) -> tuple[np.ndarray, float]:
    """The system on ``seconds`` of frames of one still image; the last frame
    annotated, and draw_frame's mean time (ms)."""
    system = InteractionSystem()
    events: list = []
    ms: list[float] = []
    img = None
    with MediaPipeFrontEnd(system.config.vision) as fe:
        for i in range(int(seconds * FPS)):
            f = fe.process(image, i / FPS, i)
            ev = system.step(f)
            events = (events + ev)[-6:]  # as the runner keeps them
            t0 = time.perf_counter()
            img = draw_frame(f, system, events)
            ms.append((time.perf_counter() - t0) * 1000)
    system.close()
    return img, float(np.mean(ms[len(ms) // 2 :]))


def run_demo() -> tuple[np.ndarray, float]:
    """The demo recording up to 1 s after its first gesture."""
    system = InteractionSystem()
    events: list = []
    ms: list[float] = []
    t_stop = None
    img = None
    with open_source(DEMO) as frames:
        for f in frames:
            ev = system.step(f)
            events = (events + ev)[-6:]
            t0 = time.perf_counter()
            img = draw_frame(f, system, events)
            ms.append((time.perf_counter() - t0) * 1000)
            if t_stop is None and any(e["type"] == "gesture" for e in ev):
                t_stop = f.t_s + 1.0
            if t_stop is not None and f.t_s >= t_stop:
                break
    system.close()
    return img, float(np.mean(ms))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--prefix", default="overlay_", help="file name prefix (overlay_before_ for the old drawing)")
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "docs" / "figures")
    ap.add_argument("--only", choices=["astronaut", "demo", "group", "1080p"], action="append", help="only these")
    args = ap.parse_args()
    jobs = {
        "astronaut": lambda: run_still(astronaut_scene(), 3.0),
        "demo": run_demo,
        "group": lambda: run_still(group_scene((640, 480)), 3.0),
        "1080p": lambda: run_still(group_scene((1920, 1080)), 2.0),
    }
    for name, job in jobs.items():
        if args.only and name not in args.only:
            continue
        img, ms = job()
        if name == "1080p":  # a photo-like frame of this size is ~2 MB as PNG, ~0.5 MB as JPEG
            path = args.out / f"{args.prefix}{name}.jpg"
            cv2.imwrite(str(path), img, [cv2.IMWRITE_JPEG_QUALITY, 88])
        else:
            path = args.out / f"{args.prefix}{name}.png"
            cv2.imwrite(str(path), img, [cv2.IMWRITE_PNG_COMPRESSION, 9])
        print(f"{path}: {img.shape[1]}x{img.shape[0]}, draw_frame {ms:.2f} ms per frame")


if __name__ == "__main__":
    main()
