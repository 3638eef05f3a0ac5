"""Model selection: the thesis grids and the Bayes-risk thresholds.

Per modality, 5-fold cross-validation (scikit-learn's stratified folds in
file order, as the thesis scripts ran it) over SVC C, gamma in
{0.01, 0.1, 1, 10, 100} and KNN k in 1..10; the best mean accuracy wins,
ties to the earlier candidate (SVC grid first, as the thesis scripts). The
gaze and fused-score thresholds come from Bayes-risk minimisation over
histograms. The chosen SVC's probabilities: :mod:`.platt`. Needs the
``train`` extra (scikit-learn).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .platt import PLATT_FOLDS, platt_sigmoids

__all__ = ["SVC_GRID", "KNN_KS", "GRID_CELLS", "bayes_threshold", "select_model", "selection_report", "cv_accuracy_of"]

SVC_GRID = (0.01, 0.1, 1.0, 10.0, 100.0)
KNN_KS = tuple(range(1, 11))
GRID_CELLS = len(SVC_GRID) ** 2 + len(KNN_KS)  # cross-validations per select_model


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


def _fold_scores(est: Any, X: np.ndarray, y: np.ndarray, n_jobs: int | None) -> dict[str, Any]:
    from sklearn.model_selection import cross_val_score

    scores = cross_val_score(est, X, y, cv=5, n_jobs=n_jobs)
    # mean and spread (population std, ddof=0) of the 5 fold accuracies
    return {
        "cv_accuracy": float(np.mean(scores)),
        "cv_accuracy_std": float(np.std(scores)),
        "fold_accuracy": [float(v) for v in scores],
    }


def select_model(
    X: np.ndarray, y: np.ndarray, n_jobs: int | None = None, progress: Callable[[], None] | None = None
) -> dict[str, Any]:
    """Cross-validate the thesis grid and fit the winner (an SVC with its Platt sigmoids).

    Returns ``{"table": [...], "chosen": {...}, "cv_accuracy": float, "cv_accuracy_std": float,
    "classifier": fitted, "platt": (prob_a, prob_b) or None}``; each table row has
    the fold accuracies, their mean and std. ``progress`` is called once per grid cell.
    """
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    table: list[dict[str, Any]] = []
    for C in SVC_GRID:
        for gamma in SVC_GRID:
            table.append({"model": "svc", "C": C, "gamma": gamma, **_fold_scores(SVC(C=C, gamma=gamma), X, y, n_jobs)})
            if progress:
                progress()
    for k in KNN_KS:
        table.append({"model": "knn", "k": k, **_fold_scores(KNeighborsClassifier(n_neighbors=k), X, y, n_jobs)})
        if progress:
            progress()
    best = max(range(len(table)), key=lambda i: (table[i]["cv_accuracy"], -i))
    chosen = {k: v for k, v in table[best].items() if k in ("model", "C", "gamma", "k")}
    platt = None
    if chosen["model"] == "svc":
        clf = SVC(C=chosen["C"], gamma=chosen["gamma"]).fit(X, y)
        platt = platt_sigmoids(X, y, chosen["C"], chosen["gamma"], seed=0)
    else:
        clf = KNeighborsClassifier(n_neighbors=chosen["k"]).fit(X, y)
    return {
        "table": table,
        "chosen": chosen,
        "cv_accuracy": table[best]["cv_accuracy"],
        "cv_accuracy_std": table[best]["cv_accuracy_std"],
        "classifier": clf,
        "platt": platt,
    }


def selection_report(r: dict[str, Any]) -> dict[str, Any]:
    """The JSON-able part of :func:`select_model`'s result (the Platt sigmoids of an SVC included)."""
    out = {key: r[key] for key in ("table", "chosen", "cv_accuracy", "cv_accuracy_std")}
    if r["platt"] is not None:
        out["platt"] = {
            "prob_a": r["platt"][0].tolist(),
            "prob_b": r["platt"][1].tolist(),
            "folds": PLATT_FOLDS,
            "seed": 0,
        }
    return out


def cv_accuracy_of(chosen: dict[str, Any], X: np.ndarray, y: np.ndarray, n_jobs: int | None) -> float:
    from sklearn.model_selection import cross_val_score
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    est = SVC(C=chosen["C"], gamma=chosen["gamma"]) if chosen["model"] == "svc" else KNeighborsClassifier(chosen["k"])
    return float(np.mean(cross_val_score(est, X, y, cv=5, n_jobs=n_jobs)))
