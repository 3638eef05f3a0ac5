"""The default head-pose model: chosen by grouped cross-validation on
calibration (log loss), not accuracy alone.

Features: the wrap-safe face direction (yaw, pitch, roll; rad, 0 = frontal)
of the thesis session ``fit_headpose15`` (the only session whose angles
convert to a frontal face near 0). Its samples are a recording, so neighbours
in time are near copies: folds are contiguous blocks of the recording
(GroupKFold), never shuffled samples.

Symmetry (an assumption, documented): facing the camera depends on the angle
between the face's forward axis and the line to the camera, not on its
direction (left, right, up or down). The recording's negatives are lopsided
(they sit where the distractors were) and its positives vary far less in
pitch than in yaw, so a model fitted as recorded scores a face 15 degrees
down as looking away. So every training fold is augmented with its (yaw,
pitch) turned by 90, 180 and 270 degrees about the frontal direction (roll
kept), after keeping every second sample (neighbours at the recording's rate
are near copies); the held-out block is scored as recorded.

Candidates: SVC (RBF, with our Platt sigmoids, :mod:`.platt`) over ``C_GRID`` x
``GAMMA_GRID`` and KNN over ``KNN_KS``; the lowest out-of-fold log loss wins.
The report carries, per candidate, log loss, Brier score and accuracy, and
for the winner the reliability table (predicted probability per bin against
the observed frequency of "facing").
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .platt import pairwise_decision_values, platt_probabilities, platt_sigmoids

__all__ = ["C_GRID", "GAMMA_GRID", "KNN_KS", "rotation_augment", "select_head_model", "reliability_table"]

C_GRID = (0.1, 1.0, 10.0)
GAMMA_GRID = (1.0, 10.0, 100.0)
KNN_KS = (10, 20, 40)
N_BLOCKS = 5


def rotation_augment(X: np.ndarray, y: np.ndarray, turns: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """X (n, 3) = (yaw, pitch, roll) rad with its (yaw, pitch) turned by k * 360 / turns degrees, k = 0..turns-1."""
    X = np.asarray(X, float)
    out = []
    for k in range(turns):
        a = 2 * np.pi * k / turns
        c, s = np.cos(a), np.sin(a)
        Z = X.copy()
        Z[:, 0] = c * X[:, 0] - s * X[:, 1]
        Z[:, 1] = s * X[:, 0] + c * X[:, 1]
        out.append(Z)
    return np.concatenate(out), np.tile(np.asarray(y), turns)


def _fit(cand: dict[str, Any], X: np.ndarray, y: np.ndarray) -> tuple[Any, tuple[np.ndarray, np.ndarray] | None]:
    """The candidate fitted on the augmented data, and its Platt sigmoids (SVC; None for KNN)."""
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    Xa, ya = rotation_augment(X[::2], y[::2])
    if cand["model"] == "svc":
        return SVC(C=cand["C"], gamma=cand["gamma"]).fit(Xa, ya), platt_sigmoids(Xa, ya, cand["C"], cand["gamma"])
    return KNeighborsClassifier(n_neighbors=cand["k"]).fit(Xa, ya), None


def _proba_facing(fitted: tuple[Any, Any], X: np.ndarray) -> np.ndarray:
    """P(class 1) as the core computes it (Platt sigmoids for an SVC, vote fractions for KNN)."""
    model, platt = fitted
    if platt is None:
        return model.predict_proba(X)[:, list(model.classes_).index(1)]
    p = platt_probabilities(pairwise_decision_values(model, X), *platt, len(model.classes_))
    return p[:, list(model.classes_).index(1)]


def reliability_table(p: np.ndarray, y: np.ndarray, bins: int = 10) -> list[dict[str, float]]:
    """Per probability bin: mean predicted probability, observed frequency of class 1, count."""
    edges = np.linspace(0, 1, bins + 1)
    k = np.clip(np.digitize(p, edges[1:-1]), 0, bins - 1)
    out = []
    for b in range(bins):
        m = k == b
        if m.any():
            out.append(
                {
                    "bin": [float(edges[b]), float(edges[b + 1])],
                    "mean_predicted": float(p[m].mean()),
                    "observed": float(y[m].mean()),
                    "n": int(m.sum()),
                }
            )
    return out


def select_head_model(X: np.ndarray, y: np.ndarray) -> dict[str, Any]:
    """Grouped CV over the candidates; returns table, chosen, out-of-fold metrics, reliability and the fitted model."""
    from sklearn.metrics import accuracy_score, brier_score_loss, log_loss
    from sklearn.model_selection import GroupKFold

    X, y = np.asarray(X, float), np.asarray(y)
    n = len(y)
    groups = np.arange(n) * N_BLOCKS // n  # contiguous blocks of the recording
    cands = [{"model": "svc", "C": C, "gamma": g} for C in C_GRID for g in GAMMA_GRID] + [
        {"model": "knn", "k": k} for k in KNN_KS
    ]
    table, oof = [], []
    for cand in cands:
        p = np.zeros(n)
        fold_accuracy = []
        for tr, te in GroupKFold(N_BLOCKS).split(X, y, groups):
            p[te] = _proba_facing(_fit(cand, X[tr], y[tr]), X[te])
            fold_accuracy.append(float(accuracy_score(y[te], p[te] >= 0.5)))
        table.append(
            {
                **cand,
                "log_loss": float(log_loss(y, np.clip(p, 1e-6, 1 - 1e-6))),
                "brier": float(brier_score_loss(y, p)),
                "cv_accuracy": float(accuracy_score(y, p >= 0.5)),
                "fold_accuracy": fold_accuracy,
                "cv_accuracy_std": float(np.std(fold_accuracy)),
            }
        )
        oof.append(p)
    best = min(range(len(table)), key=lambda i: (table[i]["log_loss"], i))
    chosen = {k: v for k, v in table[best].items() if k in ("model", "C", "gamma", "k")}
    return {
        "table": table,
        "chosen": chosen,
        "cv_accuracy": table[best]["cv_accuracy"],
        "cv_accuracy_std": table[best]["cv_accuracy_std"],
        "log_loss": table[best]["log_loss"],
        "brier": table[best]["brier"],
        "folds": f"{N_BLOCKS} contiguous blocks",
        "reliability": reliability_table(oof[best], y),
        "out_of_fold": oof[best],
        **dict(zip(("classifier", "platt"), _fit(chosen, X, y))),
    }
