"""Training: the thesis model selection, reproduced on the thesis data.

Per modality, 5-fold cross-validation (scikit-learn's stratified folds in
file order, as the thesis scripts ran it) over SVC C, gamma in
{0.01, 0.1, 1, 10, 100} and KNN k in 1..10; the best mean accuracy wins,
ties to the earlier candidate (SVC grid first, as the thesis scripts). The
gaze and fused-score thresholds come from Bayes-risk minimisation over
histograms. Needs the ``train`` extra (scikit-learn).
"""

from __future__ import annotations

import datetime as _dt
import warnings
from typing import Any, Callable

import numpy as np

from . import __version__, _core
from .bundle import BUNDLE_FORMAT, BUNDLE_VERSION, classifier_to_json
from .config import IntentConfig
from .thesis_data import THESIS_GAZE_SESSION, THESIS_HEAD_SESSION, THESIS_INTENT_SESSION, THESIS_POSTURE_SESSIONS

__all__ = ["SVC_GRID", "KNN_KS", "bayes_threshold", "select_model", "train_intent_models"]

SVC_GRID = (0.01, 0.1, 1.0, 10.0, 100.0)
KNN_KS = tuple(range(1, 11))


def bayes_threshold(
    positive: np.ndarray,
    negative: np.ndarray,
    bins: int,
    positive_below: bool,
    value_range: tuple[float, float] = (0.0, 1.0),
    rule: str = "thesis",
) -> tuple[float, np.ndarray]:
    """Bayes-risk threshold t over bin edges (thesis eq. 3.25).

    Error(t = edge i) = P(negative on the positive side) + P(positive on the
    negative side), each class's histogram normalised over ``value_range``.
    ``rule="thesis"`` (the published scripts): the bin that starts at t is
    counted on neither side; ``rule="strict"``: every bin is counted.
    Returns (t, error per candidate edge 1..bins-1); ties go to the lowest t.
    """
    pos = np.asarray(positive, dtype=float)
    neg = np.asarray(negative, dtype=float)
    if pos.size == 0 or neg.size == 0:
        raise ValueError("bayes_threshold: both classes need samples")
    if rule not in ("thesis", "strict"):
        raise ValueError("rule must be 'thesis' or 'strict'")
    hp, edges = np.histogram(pos, bins=bins, range=value_range)
    hn, _ = np.histogram(neg, bins=bins, range=value_range)
    if hp.sum() == 0 or hn.sum() == 0:
        raise ValueError("bayes_threshold: a class has no samples inside the histogram range")
    pp, pn = hp / hp.sum(), hn / hn.sum()
    below_pos, below_neg = (pn, pp) if positive_below else (pp, pn)  # mass that errs below / above t
    errors = np.empty(bins - 1)
    for i in range(1, bins):
        above_start = i + 1 if rule == "thesis" else i
        wrong_low = below_pos[:i].sum()  # positive_below: negatives below t look positive
        wrong_high = below_neg[above_start:].sum()
        errors[i - 1] = wrong_low + wrong_high
    i_best = int(np.argmin(errors))
    return float(edges[i_best + 1]), errors


def _quiet(fn: Callable[[], Any]) -> Any:
    # sklearn >= 1.9 deprecates SVC(probability=True) with a FutureWarning; the
    # bundle stores libsvm's Platt parameters, which is what we need.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)
        return fn()


def select_model(X: np.ndarray, y: np.ndarray, n_jobs: int | None = None) -> dict[str, Any]:
    """Cross-validate the thesis grid and fit the winner (with probabilities).

    Returns ``{"table": [...], "chosen": {...}, "cv_accuracy": float, "classifier": fitted}``.
    """
    from sklearn.model_selection import cross_val_score
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    table: list[dict[str, Any]] = []
    for C in SVC_GRID:
        for gamma in SVC_GRID:
            scores = cross_val_score(SVC(C=C, gamma=gamma), X, y, cv=5, n_jobs=n_jobs)
            table.append({"model": "svc", "C": C, "gamma": gamma, "cv_accuracy": float(np.mean(scores))})
    for k in KNN_KS:
        scores = cross_val_score(KNeighborsClassifier(n_neighbors=k), X, y, cv=5, n_jobs=n_jobs)
        table.append({"model": "knn", "k": k, "cv_accuracy": float(np.mean(scores))})
    best = max(range(len(table)), key=lambda i: (table[i]["cv_accuracy"], -i))
    chosen = {k: v for k, v in table[best].items() if k != "cv_accuracy"}
    if chosen["model"] == "svc":
        clf = _quiet(lambda: SVC(C=chosen["C"], gamma=chosen["gamma"], probability=True, random_state=0).fit(X, y))
    else:
        clf = KNeighborsClassifier(n_neighbors=chosen["k"]).fit(X, y)
    return {"table": table, "chosen": chosen, "cv_accuracy": table[best]["cv_accuracy"], "classifier": clf}


def _cv_of(chosen: dict[str, Any], X: np.ndarray, y: np.ndarray, n_jobs: int | None) -> float:
    from sklearn.model_selection import cross_val_score
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    est = SVC(C=chosen["C"], gamma=chosen["gamma"]) if chosen["model"] == "svc" else KNeighborsClassifier(chosen["k"])
    return float(np.mean(cross_val_score(est, X, y, cv=5, n_jobs=n_jobs)))


def train_intent_models(tables: dict[str, np.ndarray], n_jobs: int | None = -1, pooled: bool = True) -> tuple[dict, dict]:
    """Train every potential-intent model from feature tables.

    Returns (bundle, report). The report has, per modality, the CV table and the
    chosen model; ``head_pose.cv_accuracy`` is on the thesis session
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
        r = select_model(X, y_head, n_jobs)
        entry = {"table": r["table"], "chosen": r["chosen"], "cv_accuracy": r["cv_accuracy"]}
        if pooled:
            Xp = tables["head_angles"] if rep == "thesis_euler" else np.asarray(_core.face_direction_angles_from_thesis(tables["head_angles"]))
            entry["cv_accuracy_pooled"] = _cv_of(r["chosen"], Xp, tables["head_label"], n_jobs)
            entry["n_samples_pooled"] = int(len(Xp))
        head_report[rep] = entry
        models["head_pose"][rep] = {"classifier": classifier_to_json(r["classifier"]), "chosen": r["chosen"], "cv_accuracy": r["cv_accuracy"]}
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
        r = select_model(x[ok, None], y[ok], n_jobs)
        posture_report[feat] = {"table": r["table"], "chosen": r["chosen"], "cv_accuracy": r["cv_accuracy"], "n_samples": int(ok.sum())}
        models["posture"][feat] = {"classifier": classifier_to_json(r["classifier"]), "chosen": r["chosen"], "cv_accuracy": r["cv_accuracy"]}
    posture_report["chosen"] = posture_report["shoulder_width_px"]["chosen"]
    posture_report["cv_accuracy"] = posture_report["shoulder_width_px"]["cv_accuracy"]
    report["posture"] = posture_report

    # Gaze threshold: looking = positive, at small distances.
    sel = tables["gaze_session"] == THESIS_GAZE_SESSION
    d, lab = tables["gaze_distance_m"][sel], tables["gaze_label"][sel]
    t_gaze, err = bayes_threshold(d[lab == 1], d[lab == 0], bins=100, positive_below=True)
    t_strict, _ = bayes_threshold(d[lab == 1], d[lab == 0], bins=100, positive_below=True, rule="strict")
    acc = float(np.mean((d <= t_gaze) == (lab == 1)))
    report["gaze"] = {"session": THESIS_GAZE_SESSION, "threshold_m": t_gaze, "min_error": float(err.min()), "accuracy": acc,
                      "threshold_m_strict_rule": t_strict, "bins": 100}
    models["gaze"] = {"threshold_m": t_gaze}

    # Fused-score threshold: potential intent = positive, at high scores.
    sel = tables["intent_session"] == THESIS_INTENT_SESSION
    s, lab = tables["intent_score"][sel], tables["intent_label"][sel]
    t_int, err = bayes_threshold(s[lab == 1], s[lab == 0], bins=20, positive_below=False)
    t_strict, _ = bayes_threshold(s[lab == 1], s[lab == 0], bins=20, positive_below=False, rule="strict")
    acc = float(np.mean((s >= t_int) == (lab == 1)))
    report["intent"] = {"session": THESIS_INTENT_SESSION, "threshold": t_int, "min_error": float(err.min()), "accuracy": acc,
                        "threshold_strict_rule": t_strict, "bins": 20}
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
