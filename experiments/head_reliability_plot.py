"""Reliability plot of the default head model and its score against the face's turn.

    python experiments/head_reliability_plot.py OUT.png

Left: out-of-fold predicted head score per bin against the observed frequency
of "facing" (the training report's reliability table, grouped CV on
fit_headpose15). Right: the shipped bundle's head score for a face turned in
yaw or in pitch (deg) from facing the camera. Needs matplotlib.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np


def main(out: str) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hri_intent import _core
    from hri_intent.detector import PotentialIntentDetector
    from hri_intent.observations import FaceObservation, PersonObservation

    data = Path(_core.__file__).resolve().parent / "data"
    rep = json.loads((data / "default_training_report.json").read_text())["head_pose"]["face_direction"]
    rel = rep["reliability"]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.2))
    ax[0].plot([0, 1], [0, 1], "k--", lw=1, label="perfect calibration")
    ax[0].plot(
        [b["mean_predicted"] for b in rel], [b["observed"] for b in rel], "o-", label=f"out of fold ({rep['folds']})"
    )
    for b in rel:
        ax[0].annotate(
            str(b["n"]), (b["mean_predicted"], b["observed"]), fontsize=7, xytext=(3, -8), textcoords="offset points"
        )
    ax[0].set_xlabel("predicted head score")
    ax[0].set_ylabel("observed frequency of 'facing'")
    ax[0].legend(fontsize=8)
    ax[0].set_title(
        f"{rep['chosen']}: log loss {rep['log_loss']:.2f}, Brier {rep['brier']:.2f}, accuracy {rep['cv_accuracy']:.2f}",
        fontsize=8,
    )
    det = PotentialIntentDetector()
    p = np.array([0.05, -0.02, 1.2])  # m, camera frame
    angles = np.linspace(-90, 90, 181)
    for name, axis in (("yaw", _core.rot_y), ("pitch", _core.rot_x)):
        scores = [
            det.score(
                [
                    PersonObservation(
                        face=FaceObservation(
                            p, np.asarray(_core.look_at_alignment(p)) @ np.asarray(axis(np.radians(a)))
                        )
                    )
                ]
            )[0].head
            for a in angles
        ]
        ax[1].plot(angles, scores, label=name)
    ax[1].axhline(0.8, color="gray", lw=0.5)
    for x in (-15, 15):
        ax[1].axvline(x, color="gray", lw=0.5)
    ax[1].set_xlabel("face turned from the camera (deg)")
    ax[1].set_ylabel("head score (shipped bundle)")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=80)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
