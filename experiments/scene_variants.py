"""False gestures per minute on the synthetic non-gesture scenes seen with
other people and cameras (the README's "Evaluating gestures": speed 0.8 /
1.3, amplitude 1.3, 5 px jitter, 30 FPS), on the evaluation's scene seeds
(hri_intent.evaluation.synthetic_sets.SCENE_SEEDS, 2 minutes each).

    python experiments/scene_variants.py
"""

from __future__ import annotations

from hri_intent.evaluation import synth
from hri_intent.evaluation.matching import run_detector
from hri_intent.evaluation.synthetic_sets import NEGATIVE_SCENES, SCENE_SEEDS, _synthetic_seed
from hri_intent.gestures import GestureDetector

VARIANTS = {
    "default": {},
    "speed 0.8": {"speed": 0.8},
    "speed 1.3": {"speed": 1.3},
    "amplitude 1.3": {"amplitude": 1.3},
    "jitter 5 px": {"jitter_px": 5.0},
    "30 FPS": {"fps": 30.0},
}


def main() -> None:
    det = GestureDetector()
    print(f"{'scene':14s} " + " ".join(f"{v:>13s}" for v in VARIANTS))
    for name in NEGATIVE_SCENES:
        row = []
        for kw in VARIANTS.values():
            events = minutes = 0.0
            for k in SCENE_SEEDS:
                cap = synth.Capture(
                    jitter_px=kw.get("jitter_px", 3.0), fps=kw.get("fps", 10.0), seed=_synthetic_seed(name, k)
                )
                seq = synth.scene(
                    name, 120.0, capture=cap, speed=kw.get("speed", 1.0), amplitude=kw.get("amplitude", 1.0)
                )
                det._streams.clear()
                events += len(run_detector(det, seq.time_s, seq.joints))
                minutes += 2.0
            row.append(f"{events / minutes:13.2f}")
        print(f"{name:14s} " + " ".join(row))


if __name__ == "__main__":
    main()
