"""Segments derived from the real thesis recordings, annotated by the meaning
of the thesis's segment labels (Table 5.1), to train the default-mode segment
classifier.

The published segment table (``gestures_detection/data.csv``) was computed
with the published code's angle quirks and segmentation, which this
detector's default mode does not reproduce; its angles therefore do not
describe our segments. Instead, every movement of the recordings
``hi_rigth_gesture/hi_r1..5.csv``, ``handshake_rigth_gesture/handshake_r1..4.csv``
and ``bow_gesture/bow.csv`` and of their mirror images (left arm) is
segmented by the streaming detector itself (on its filtered frames), and
each segment is annotated from its geometric angles (degrees) by these rules:

* trunk: lambda > 0 -> 9 (trunk down), else 10 (trunk up);
* both arms together: both wrists rise (theta1, theta2 < -20) -> 8 (hands to
  the chest), else 0 (the detector labels two-arm segments by this very
  rule: the recordings hold almost none);
* one arm: a mostly horizontal forearm turn (|phi| >= 15 and |phi| > |theta|)
  -> 4 / 5 (right forearm, phi > 0 / < 0) or 6 / 7 (left); else a rise
  (theta < -30) -> 1 / 2 (raise right / left arm); anything else -> 0.

The classifier is then selected with the same grid as the thesis's (SVC C,
gamma; KNN k) by 5-fold CV.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from .. import _core
from ..body25 import LEFT_RIGHT, present
from ..gestures import GestureConfig
from ..io.recordings import csv_files, read_thesis_recording

__all__ = ["ANNOTATED_RECORDINGS", "annotate", "mirror_joints", "recording_segments", "annotated_segment_table"]

UNKNOWN_SEGMENT = -1  # the core's kUnknownSegment
ANNOTATED_RECORDINGS = (
    "hi_rigth_gesture/hi_r[0-9].csv",
    "handshake_rigth_gesture/handshake_r[0-9].csv",
    "bow_gesture/bow.csv",
)


def annotate(parts: int, angles: list[float]) -> int:
    th1, th2, ph1, ph2, lam = angles
    if parts == _core.PART_TRUNK:
        return 9 if lam > 0 else 10
    if parts == _core.PART_RIGHT_ARM | _core.PART_LEFT_ARM:
        return 8 if th1 < -20 and th2 < -20 else 0
    right = parts == _core.PART_RIGHT_ARM
    th, ph = (th1, ph1) if right else (th2, ph2)
    if abs(ph) >= 15 and abs(ph) > abs(th):
        return (4 if ph > 0 else 5) if right else (6 if ph > 0 else 7)
    if th < -30:
        return 1 if right else 2
    return 0


def mirror_joints(joints: np.ndarray, width: float = 640.0) -> np.ndarray:
    """x -> width - x with left and right joints swapped; missing joints stay (0, 0, 0)."""
    j = np.asarray(joints, float)
    m = j.copy()
    m[..., 0] = np.where(present(j), width - j[..., 0], 0.0)
    out = m.copy()
    for a, b in LEFT_RIGHT.items():
        out[:, a], out[:, b] = m[:, b], m[:, a]
    return out


def recording_segments(classifier, t: np.ndarray, joints: np.ndarray) -> list[dict]:
    """Every segment of every movement the streaming detector finds in a
    recording (its filtered frames), except those of unknown kind (joints
    missing in too many of their frames)."""
    stream = _core.GestureStream(classifier)
    results = stream.feed_many(np.asarray(t, float), np.asarray(joints, float)) + stream.flush()
    return [s for r in results for s in r["segments"] if s["label"] != UNKNOWN_SEGMENT]


def annotated_segment_table(data_dir: str | Path, classifier) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """(angles (n, 5) deg, labels (n,), source per row) from the recordings and their mirrors."""
    root = Path(data_dir)
    X, y, src = [], [], []
    for pattern in ANNOTATED_RECORDINGS:
        files = csv_files(root, pattern)
        if not files:
            raise FileNotFoundError(f"no recordings {pattern} in {root}")
        for f in files:
            rec = read_thesis_recording(f)
            for mirrored in (False, True):
                j = mirror_joints(rec.joints) if mirrored else rec.joints
                for s in recording_segments(classifier, rec.time_s, j):
                    X.append(s["angles_deg"])
                    y.append(annotate(s["parts"], s["angles_deg"]))
                    src.append(f"{f.relative_to(root)}{' (mirrored)' if mirrored else ''}")
    return np.asarray(X, float), np.asarray(y, np.int64), src


def segmentation_only(settings=None):
    """A GestureClassifier whose segmentation is real and whose labels are not
    used (a one-point segment classifier and a one-state HMM that accepts
    every movement): for annotation. Movements that lower a raised arm are
    kept (the default detector ignores them), so lowering segments are annotated too."""
    knn = _core.KnnClassifier(np.zeros((1, 5)), [0], 1)
    hmm = _core.DiscreteHmm([1.0], np.ones((1, 1)), np.full((1, 12), 1 / 12))
    cfg = replace(settings or GestureConfig(), ignore_lowering=False)
    return _core.GestureClassifier(knn, [hmm], -1, 11, cfg.core())
