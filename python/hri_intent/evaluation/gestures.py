"""The gesture evaluation (``hri-intent evaluate``): labelled recordings, leave-one-recording-out, under perturbations.

What is measured: the streaming gesture detector (``GestureDetector``) fed
frame by frame; each event is matched to a repetition of the recording's
gesture by time overlap (one event per repetition, the largest overlap
first). Per gesture: recall (repetitions whose matched event has the right
label), precision (events with that label that are right), a confusion
matrix (rows: the true gesture or "none" for events matching no
repetition; columns: the reported gesture or "missed"), and latencies (s)
from the repetition's end and from its recognisable point to the frame at
which the event came out (negative: reported before the end).

The ground truth is in :mod:`.labels` and :mod:`.repetitions`, the folds in
:mod:`.folds`, the matching in :mod:`.matching`, the summary and tables in
:mod:`.tables`.

Perturbations (:mod:`.perturb`) apply to the tested recording
only; repetitions are located on the unperturbed recording and keep their
times (a mirrored recording's labels swap sides).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from . import perturb
from .folds import FoldTrainer
from .labels import LabelledRecording, swap_side
from .matching import run_detector, score_matches
from .synth import Repetition
from .tables import summarise_gestures

__all__ = ["evaluate_recordings"]


def evaluate_recordings(
    recs: list[LabelledRecording],
    perturbations: list[perturb.Perturbation],
    *,
    bundle_path: str | Path | None = None,
    tables: dict | None = None,
    settings=None,
    loro: bool = True,
    seed: int = 0,
    repeats: int = 1,
) -> dict:
    """Every recording (fold) under every perturbation; the report dict.
    Random perturbations (jitter, missing) run ``repeats`` times with
    different noise, pooled."""
    from ..bundle import BundleError, load_bundle
    from ..gestures import GestureConfig, GestureDetector
    from ..io.feature_tables import bundled_feature_tables_path, load_feature_tables

    raw = load_bundle(bundle_path)["raw"]  # checked: a bad file is a one-line BundleError
    g = raw["models"].get("gestures", {})
    if "segment_classifier_geometric" not in g or "chosen" not in g["segment_classifier_geometric"]:
        raise BundleError(
            "the bundle has no default-mode gesture models (segment_classifier_geometric); "
            "retrain with `hri-intent train`"
        )
    trainer = FoldTrainer(raw, tables if tables is not None else load_feature_tables(bundled_feature_tables_path()))
    settings = settings or GestureConfig()
    # only the default mode's classifier (geometric angles) is trained on the recordings
    loro = loro and settings.angles == "geometric"
    folds = [f for rec in recs for f in trainer.folds(rec, loro)]
    detectors = {id(f): trainer.bundle(f.gestures) for f in folds}
    report: dict[str, Any] = {
        "mode": "thesis" if settings.thesis_compatible else "default",
        "settings": {
            k: (v if not isinstance(v, float) or np.isfinite(v) else str(v))  # JSON has no inf
            for k, v in dataclasses.asdict(settings).items()
        },
        "leave_one_recording_out": bool(loro),
        "recordings": [
            {
                "path": str(r.path),
                "label": r.label,
                "repetitions_located": r.located,
                "repetitions": [[round(p.start_s, 2), round(p.end_s, 2)] for p in r.repetitions],
            }
            for r in recs
        ],
        "perturbations": {},
    }
    for p in perturbations:
        results = []
        runs = repeats if (p.jitter_px or p.missing) else 1
        for n, f in ((n, f) for _ in range(runs) for n, f in enumerate(folds)):
            a, b = f.frames
            t, j = f.rec.time_s[a:b], f.rec.joints[a:b]
            t, j = perturb.apply(p, t, j, np.random.default_rng([seed, n, len(results) // len(folds)]))
            reps = [r for r in f.rec.repetitions if t[0] <= r.start_s and r.end_s <= t[-1] + 1e-9]
            if p.mirror:
                reps = [Repetition(swap_side(r.label), r.start_s, r.end_s, r.recognisable_s) for r in reps]
            events = run_detector(GestureDetector(detectors[id(f)], settings), t, j)
            results.append(
                {
                    "recording": str(f.rec.path),
                    "tested": f.name,
                    "held_out": f.held_out,
                    "span_s": [round(float(t[0]), 2), round(float(t[-1]), 2)],
                    "repetitions": [r.__dict__ for r in reps],
                    "events": [e.to_json() for e in events],
                    "matches": score_matches(reps, events),
                }
            )
        report["perturbations"][p.name] = {**summarise_gestures(results), "runs": runs, "folds": results}
    return report
