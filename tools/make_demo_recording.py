"""Builds the bundled demo recording (python/hri_intent/data/demo_recording.csv)
from real thesis recordings, one after another with nobody in view between
them, each followed by the person standing still for 3 s: a right wave (hi_r1),
a right handshake (handshake_r2), a left wave (hi_r2 mirrored) and the first
bows of bow.csv.

    python tools/make_demo_recording.py data/thesis
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from hri_intent.io.recordings import read_thesis_recording
from hri_intent.training.segment_annotation import mirror_joints

PARTS = [
    ("hi_rigth_gesture/hi_r1.csv", False, None),
    ("handshake_rigth_gesture/handshake_r2.csv", False, None),
    ("hi_rigth_gesture/hi_r2.csv", True, None),
    ("bow_gesture/bow.csv", False, 200),
]
GAP_S, STAND_S, FPS = 2.5, 3.0, 10.0  # nobody in view; the person standing still after the gesture


def main(data: Path, out: Path) -> None:
    rows, times, t0 = [], [], 0.0
    for rel, mirror, limit in PARTS:
        rec = read_thesis_recording(data / rel)
        j = mirror_joints(rec.joints) if mirror else rec.joints
        t = rec.time_s - rec.time_s[0]
        if limit:
            j, t = j[:limit], t[:limit]
        stand = np.arange(1, int(STAND_S * FPS) + 1) / FPS
        rows.append(np.vstack([j.reshape(len(j), 75), np.tile(j[-1].reshape(1, 75), (len(stand), 1))]))
        times.append(t0 + np.concatenate([t, t[-1] + stand]))
        t0 += t[-1] + stand[-1] + 1 / FPS
        gap = np.arange(0, GAP_S, 1 / FPS)  # nobody in view
        rows.append(np.zeros((len(gap), 75)))
        times.append(t0 + gap)
        t0 += GAP_S
    X, T = np.vstack(rows), np.concatenate(times)
    header = ",".join([f"pose_keypoints_2d/{i}" for i in range(75)] + ["time"])
    np.savetxt(out, np.column_stack([X, T]), delimiter=",", header=header, comments="", fmt="%.6g")
    print(f"wrote {out}: {len(T)} frames, {T[-1]:.1f} s")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(__file__).resolve().parents[1] / "python/hri_intent/data/demo_recording.csv")
