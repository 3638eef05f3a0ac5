"""Training the potential-intent models on the thesis feature tables.

Per modality the thesis model selection (:mod:`.model_selection`) on the
sessions the published scripts used, except the default head model (face
direction), chosen by grouped CV on calibration (:mod:`.head_model`); the gaze and fused-score thresholds by
Bayes-risk minimisation. Needs the ``train`` extra (scikit-learn).
"""

from __future__ import annotations

import datetime as _dt
from collections.abc import Callable
from typing import Any

import numpy as np

from .. import _core
from .._version import __version__
from ..bundle import BUNDLE_FORMAT, BUNDLE_VERSION
from ..config import IntentConfig
from .export import classifier_to_json
from .head_model import select_head_model
from .model_selection import (
    bayes_threshold,
    cv_accuracy_of,
    select_model,
    selection_report,
)
from .thesis_data import (
    THESIS_GAZE_SESSION,
    THESIS_HEAD_SESSION,
    THESIS_INTENT_SESSION,
    THESIS_POSTURE_SESSIONS,
)

__all__ = ["train_intent_models"]


def _histograms(values: np.ndarray, label: np.ndarray, bins: int, positive: str, negative: str) -> dict[str, Any]:
    """Per-class counts over [0, 1] (the histograms the Bayes threshold is chosen on)."""
    hp, edges = np.histogram(values[label == 1], bins=bins, range=(0.0, 1.0))
    hn, _ = np.histogram(values[label == 0], bins=bins, range=(0.0, 1.0))
    return {
        "edges": edges.tolist(),
        "positive": hp.tolist(),
        "negative": hn.tolist(),
        "positive_name": positive,
        "negative_name": negative,
    }


def train_intent_models(
    tables: dict[str, np.ndarray],
    n_jobs: int | None = -1,
    pooled: bool = True,
    progress: Callable[[], None] | None = None,
) -> tuple[dict, dict]:
    """Train every potential-intent model from feature tables.

    Returns (bundle, report). The report has, per modality, the CV table and the
    chosen model (``progress`` is called once per cross-validation); ``head_pose.cv_accuracy`` is on the thesis session
    ``fit_headpose15`` and ``head_pose.cv_accuracy_pooled`` on all sessions.
    """
    report: dict[str, Any] = {"hri_intent_version": __version__}
    models: dict[str, Any] = {"head_pose": {}, "posture": {}}

    # Head pose: the thesis session, both representations.
    sel = tables["head_session"] == THESIS_HEAD_SESSION
    X_euler, y_head = tables["head_angles"][sel], tables["head_label"][sel]
    reps = {"thesis_euler": X_euler, "face_direction": np.asarray(_core.face_direction_angles_from_thesis(X_euler))}
    head_report: dict[str, Any] = {"session": THESIS_HEAD_SESSION, "n_samples": int(sel.sum())}
    for rep, X in reps.items():
        if rep == "face_direction":  # the default: grouped CV on calibration (head_model.py)
            r = select_head_model(X, y_head)
            entry = {
                k: r[k]
                for k in (
                    "table",
                    "chosen",
                    "cv_accuracy",
                    "cv_accuracy_std",
                    "log_loss",
                    "brier",
                    "folds",
                    "reliability",
                )
            }
        else:  # the thesis's selection, reproduced
            r = select_model(X, y_head, n_jobs, progress)
            entry = selection_report(r)
        if pooled:
            Xp = (
                tables["head_angles"]
                if rep == "thesis_euler"
                else np.asarray(_core.face_direction_angles_from_thesis(tables["head_angles"]))
            )
            entry["cv_accuracy_pooled"] = cv_accuracy_of(r["chosen"], Xp, tables["head_label"], n_jobs)
            entry["n_samples_pooled"] = int(len(Xp))
            if progress:
                progress()
        head_report[rep] = entry
        models["head_pose"][rep] = {
            "classifier": classifier_to_json(r["classifier"], r["platt"]),
            "chosen": r["chosen"],
            "cv_accuracy": r["cv_accuracy"],
        }
    # The top-level keys describe the thesis representation (the thesis's selection).
    for key in ("chosen", "cv_accuracy", "cv_accuracy_pooled"):
        if key in head_report["thesis_euler"]:
            head_report[key] = head_report["thesis_euler"][key]
    report["head_pose"] = head_report

    # Posture: the thesis's five recordings, both features, concatenated in the
    # published script's order (unshuffled stratified folds depend on it).
    sel = np.concatenate([np.flatnonzero(tables["posture_session"] == s) for s in THESIS_POSTURE_SESSIONS])
    posture_report: dict[str, Any] = {"sessions": list(THESIS_POSTURE_SESSIONS)}
    for feat, col in (("shoulder_width_px", "posture_width_px"), ("shoulder_width_ratio", "posture_ratio")):
        x = tables[col][sel]
        y = tables["posture_label"][sel]
        ok = np.isfinite(x)
        r = select_model(x[ok, None], y[ok], n_jobs, progress)
        posture_report[feat] = {**selection_report(r), "n_samples": int(ok.sum())}
        models["posture"][feat] = {
            "classifier": classifier_to_json(r["classifier"], r["platt"]),
            "chosen": r["chosen"],
            "cv_accuracy": r["cv_accuracy"],
        }
    posture_report["chosen"] = posture_report["shoulder_width_px"]["chosen"]
    posture_report["cv_accuracy"] = posture_report["shoulder_width_px"]["cv_accuracy"]
    report["posture"] = posture_report

    # Gaze threshold: looking = positive, at small distances.
    sel = tables["gaze_session"] == THESIS_GAZE_SESSION
    d, lab = tables["gaze_distance_m"][sel], tables["gaze_label"][sel]
    t_gaze, err = bayes_threshold(d[lab == 1], d[lab == 0], bins=100, positive_below=True)
    t_strict, _ = bayes_threshold(d[lab == 1], d[lab == 0], bins=100, positive_below=True, rule="strict")
    acc = float(np.mean((d <= t_gaze) == (lab == 1)))
    report["gaze"] = {
        "session": THESIS_GAZE_SESSION,
        "threshold_m": t_gaze,
        "min_error": float(err.min()),
        "accuracy": acc,
        "threshold_m_strict_rule": t_strict,
        "bins": 100,
        "histogram": _histograms(d, lab, 100, "looking", "not looking"),
    }
    models["gaze"] = {"threshold_m": t_gaze}

    # Fused-score threshold: potential intent = positive, at high scores.
    sel = tables["intent_session"] == THESIS_INTENT_SESSION
    s, lab = tables["intent_score"][sel], tables["intent_label"][sel]
    t_int, err = bayes_threshold(s[lab == 1], s[lab == 0], bins=20, positive_below=False)
    t_strict, _ = bayes_threshold(s[lab == 1], s[lab == 0], bins=20, positive_below=False, rule="strict")
    acc = float(np.mean((s >= t_int) == (lab == 1)))
    report["intent"] = {
        "session": THESIS_INTENT_SESSION,
        "threshold": t_int,
        "min_error": float(err.min()),
        "accuracy": acc,
        "threshold_strict_rule": t_strict,
        "bins": 20,
        "histogram": _histograms(s, lab, 20, "potential intent", "no intent"),
    }
    models["intent"] = {"threshold": t_int}

    bundle = {
        "format": BUNDLE_FORMAT,
        "version": BUNDLE_VERSION,
        "created_by": f"hri_intent {__version__}",
        "created_utc": _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat(),
        "config": IntentConfig().to_dict(),
        "models": models,
    }
    return bundle, report
