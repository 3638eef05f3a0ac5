"""Leave-one-recording-out: the bundle's segment classifier refit without each tested recording.

The default mode's segment classifier is trained on segments of the thesis
recordings themselves (``segment_annotation``). For each tested recording it
is refit (same model and hyper-parameters as the bundle's) on the training
table without that recording's segments and those of its mirror image. A
recording that is the only source of some segment label (``bow.csv``: every
trunk segment) is instead split into :data:`BLOCKS` blocks cut at rests, each
tested with a classifier fitted on everything else, including the recording's
other blocks. The HMMs are trained on the thesis's ``*_sequences.csv`` files,
which carry no recording ids, and are not refit. The thesis mode's segment
classifier (``gestures_detection/data.csv``) is not refit either.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from . import perturb
from .labels import LabelledRecording

__all__ = ["BLOCKS", "FoldTrainer"]

BLOCKS = 3  # a recording that alone holds a segment label is held out in this many blocks


def _fit_segment_classifier(chosen: dict, X: np.ndarray, y: np.ndarray) -> dict:
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    from ..training.export import classifier_to_json

    if chosen["model"] == "svc":
        est = SVC(C=chosen["C"], gamma=chosen["gamma"])
    else:
        est = KNeighborsClassifier(min(int(chosen["k"]), len(y)))
    return classifier_to_json(est.fit(X, y))


def _block_segments(t: np.ndarray, joints: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Annotated segments (angles, labels) of one stretch of recording and of its mirror image."""
    from ..training.segment_annotation import annotate, recording_segments, segmentation_only

    seg_clf = segmentation_only()
    X, y = [], []
    for j in (joints, perturb.mirror(joints)):
        for s in recording_segments(seg_clf, t, j):
            X.append(s["angles_deg"])
            y.append(annotate(s["parts"], s["angles_deg"]))
    return np.asarray(X, float).reshape(-1, 5), np.asarray(y, np.int64)


def _cut_blocks(rec: LabelledRecording, n: int) -> list[tuple[int, int]]:
    """``n`` frame ranges [a, b) cut in the middle of rests, about equal in repetitions."""
    reps = rec.repetitions
    if len(reps) < 2 * n:
        return [(0, len(rec.time_s))]
    cuts = []
    for k in range(1, n):
        i = round(k * len(reps) / n)
        mid = 0.5 * (reps[i - 1].end_s + reps[i].start_s)
        cuts.append(int(np.searchsorted(rec.time_s, mid)))
    bounds = [0, *cuts, len(rec.time_s)]
    return list(zip(bounds[:-1], bounds[1:]))


@dataclass
class _Fold:
    rec: LabelledRecording
    frames: tuple[int, int]
    gestures: dict  # the bundle's gesture section for this fold (raw JSON)
    name: str  # what is tested: the recording, or one block of it
    held_out: str  # what the fold's segment classifier was fitted without


class FoldTrainer:
    """The bundle with its geometric segment classifier refit without each held-out recording."""

    def __init__(self, bundle_raw: dict, tables: dict[str, np.ndarray]):
        self.raw = bundle_raw
        self.g = bundle_raw["models"]["gestures"]
        self.chosen = self.g["segment_classifier_geometric"]["chosen"]
        self.X = tables["segment_geometric_angles_deg"]
        self.y = tables["segment_geometric_label"]
        self.src = np.array([str(s).replace(" (mirrored)", "") for s in tables["segment_geometric_source"]])

    def folds(self, rec: LabelledRecording, loro: bool) -> list[_Fold]:
        whole = (0, len(rec.time_s))
        if not loro:
            return [_Fold(rec, whole, self.g, rec.key, "nothing (no hold-out)")]
        keep = self.src != rec.key
        if keep.all():  # not a training recording: the shipped classifier never saw it
            return [_Fold(rec, whole, self.g, rec.key, "nothing (not in the training set)")]
        if set(np.unique(self.y)) <= set(np.unique(self.y[keep])):
            return [
                _Fold(rec, whole, self._refit(self.X[keep], self.y[keep]), rec.key, f"{rec.key} and its mirror image")
            ]
        blocks = _cut_blocks(rec, BLOCKS)
        parts = [_block_segments(rec.time_s[a:b], rec.joints[a:b]) for a, b in blocks]
        out = []
        for i, (a, b) in enumerate(blocks):
            X = np.concatenate([self.X[keep], *[p[0] for k, p in enumerate(parts) if k != i]])
            y = np.concatenate([self.y[keep], *[p[1] for k, p in enumerate(parts) if k != i]])
            name = f"{rec.key} block {i + 1}/{len(blocks)}"
            out.append(_Fold(rec, (a, b), self._refit(X, y), name, f"{name} and its mirror image"))
        return out

    def _refit(self, X, y) -> dict:
        g = copy.copy(self.g)
        g["segment_classifier_geometric"] = {
            **g["segment_classifier_geometric"],
            "classifier": _fit_segment_classifier(self.chosen, X, y),
        }
        return g

    def bundle(self, gestures: dict) -> dict:
        from ..bundle import validate_bundle

        return validate_bundle({**self.raw, "models": {**self.raw["models"], "gestures": gestures}})
