"""Scaled and perturbed copies of the footage of an evaluate-footage manifest,
with the ground truth moved to match, for the README's robustness figures:

    python experiments/footage/variants.py experiments/footage/dev-footage.json OUT_DIR
    hri-intent evaluate-footage OUT_DIR/scaled.json --max-faces 2
    hri-intent evaluate-footage OUT_DIR/perturbed.json --max-faces 2

scaled.json: every item at 0.6 and 0.8 of its size, the stills at 1.25 too.
perturbed.json: each still with Gaussian noise (sigma 8), dimmed to 45 %,
blurred (sigma 1.5 px), as JPEG quality 25; each video blurred, as JPEG 25 and
at half its frame rate. Videos are written as MJPG at quality 95 (OpenCV).
The copies keep their sources' terms: write them outside the repository.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import cv2
import numpy as np

from hri_intent.observations import IMAGE_SUFFIXES


def _frames(src: Path):
    cap = cv2.VideoCapture(str(src))
    if not cap.isOpened():
        sys.exit(f"variants: cannot read the video {src}")
    fps = cap.get(cv2.CAP_PROP_FPS) or 30.0
    frames = []
    while True:
        ok, im = cap.read()
        if not ok:
            break
        frames.append(im)
    cap.release()
    if not frames:
        sys.exit(f"variants: no frames in {src}")
    return frames, fps


def _write_video(path: Path, frames: list[np.ndarray], fps: float) -> None:
    h, w = frames[0].shape[:2]
    out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), fps, (w, h))
    out.set(cv2.VIDEOWRITER_PROP_QUALITY, 95)
    for f in frames:
        out.write(f)
    out.release()


def _jpeg(im: np.ndarray, quality: int = 25) -> np.ndarray:
    return cv2.imdecode(cv2.imencode(".jpg", im, [cv2.IMWRITE_JPEG_QUALITY, quality])[1], cv2.IMREAD_COLOR)


def _noise(im: np.ndarray, rng: np.random.Generator, sigma: float = 8.0) -> np.ndarray:
    return np.clip(im + rng.normal(0.0, sigma, im.shape), 0, 255).astype(np.uint8)


def _scaled_persons(persons: list[dict], s: float) -> list[dict]:
    return [{**p, "boxes": {k: [v * s for v in b] for k, b in p["boxes"].items()}} for p in persons]


def _half_rate_persons(persons: list[dict]) -> list[dict]:
    """Ground truth of every second frame (frame i becomes i // 2)."""

    def fac(f):
        return f if f == "all" else [[a // 2, b // 2] for a, b in f]

    return [
        {**p, "boxes": {str(int(k) // 2): b for k, b in p["boxes"].items()}, "facing": fac(p.get("facing", []))}
        for p in persons
    ]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("manifest", type=Path)
    ap.add_argument("out", type=Path, help="folder for the copies and the two manifests (outside the repository)")
    a = ap.parse_args(argv)
    items = json.loads(a.manifest.read_text())["items"]
    repo = Path(__file__).resolve().parents[2]
    if a.out.resolve() == repo or repo in a.out.resolve().parents:
        sys.exit(
            f"variants: {a.out} is inside the repository; the copies keep their sources' terms: write them outside"
        )
    a.out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(0)
    scaled, perturbed = [], []
    for it in items:
        src = (a.manifest.parent / it["source"]).resolve()
        persons, still = it.get("persons", []), src.suffix.lower() in IMAGE_SUFFIXES
        if still:
            im = cv2.imread(str(src))
            if im is None:
                sys.exit(f"variants: cannot read the image {src}")
            for s in (0.6, 0.8, 1.25):
                name = f"{src.stem}_x{s}.png"
                cv2.imwrite(
                    str(a.out / name),
                    cv2.resize(im, None, fx=s, fy=s, interpolation=cv2.INTER_AREA if s < 1 else cv2.INTER_CUBIC),
                )
                scaled.append({**it, "source": name, "persons": _scaled_persons(persons, s)})
            for tag, p in (
                ("noise8", _noise(im, rng)),
                ("dim45", (im * 0.45).astype(np.uint8)),
                ("blur1.5", cv2.GaussianBlur(im, (0, 0), 1.5)),
                ("jpeg25", _jpeg(im)),
            ):
                name = f"{src.stem}_{tag}.png"
                cv2.imwrite(str(a.out / name), p)
                perturbed.append({**it, "source": name})
        else:
            frames, fps = _frames(src)
            for s in (0.6, 0.8):
                name = f"{src.stem}_x{s}.avi"
                _write_video(
                    a.out / name, [cv2.resize(f, None, fx=s, fy=s, interpolation=cv2.INTER_AREA) for f in frames], fps
                )
                scaled.append({**it, "source": name, "persons": _scaled_persons(persons, s)})
            for tag, fs, rate, ps in (
                ("blur1.5", [cv2.GaussianBlur(f, (0, 0), 1.5) for f in frames], fps, persons),
                ("jpeg25", [_jpeg(f) for f in frames], fps, persons),
                ("half_rate", frames[::2], fps / 2, _half_rate_persons(persons)),
            ):
                name = f"{src.stem}_{tag}.avi"
                _write_video(a.out / name, fs, rate)
                perturbed.append({**it, "source": name, "persons": ps})
    (a.out / "scaled.json").write_text(json.dumps({"items": scaled}, indent=1))
    (a.out / "perturbed.json").write_text(json.dumps({"items": perturbed}, indent=1))
    print(f"{len(scaled)} scaled and {len(perturbed)} perturbed items in {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
