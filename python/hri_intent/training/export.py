"""Fitted scikit-learn / hmmlearn models as the bundle's JSON (read back by
:func:`hri_intent.bundle.classifier_from_json` and ``hmm_from_json``).

SVC: libsvm's internal sign convention (scikit-learn negates the public
``dual_coef_`` / ``intercept_`` for two classes) and the Platt parameters
fitted by :func:`.platt.platt_sigmoids`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..bundle import BundleError

__all__ = ["classifier_to_json", "hmm_to_json"]


def classifier_to_json(clf: Any, platt: tuple[Any, Any] | None = None) -> dict[str, Any]:
    """Serialise a fitted sklearn KNeighborsClassifier or SVC (RBF; ``platt``:
    its (prob_a, prob_b), one per class pair)."""
    name = type(clf).__name__
    if name == "KNeighborsClassifier":
        if clf.weights != "uniform" or clf.effective_metric_ != "euclidean":
            raise BundleError("only uniform-weight Euclidean KNN is supported")
        return {
            "type": "knn",
            "k": int(clf.n_neighbors),
            "X": np.asarray(clf._fit_X, dtype=float).tolist(),
            "labels": np.asarray(clf.classes_)[clf._y].astype(int).tolist(),
        }
    if name == "SVC":
        if clf.kernel != "rbf":
            raise BundleError("only the RBF kernel is supported")
        if platt is None:
            raise BundleError("an SVC needs its Platt sigmoids (training.platt.platt_sigmoids)")
        # libsvm's internal convention (sklearn negates the public attributes for 2 classes).
        return {
            "type": "svc",
            "kernel": "rbf",
            "C": float(clf.C),
            "gamma": float(clf._gamma),
            "classes": np.asarray(clf.classes_).astype(int).tolist(),
            "n_support": np.asarray(clf.n_support_).astype(int).tolist(),
            "support_vectors": np.asarray(clf.support_vectors_, dtype=float).tolist(),
            "dual_coef": np.asarray(clf._dual_coef_, dtype=float).tolist(),
            "intercept": np.asarray(clf._intercept_, dtype=float).tolist(),
            "prob_a": np.asarray(platt[0], dtype=float).tolist(),
            "prob_b": np.asarray(platt[1], dtype=float).tolist(),
            # written only when not scikit-learn's default "ovr" (bundles without it read as "ovr")
            **(
                {}
                if clf.decision_function_shape == "ovr"
                else {"decision_function_shape": str(clf.decision_function_shape)}
            ),
        }
    raise BundleError(f"cannot serialise a {name}")


def hmm_to_json(m: Any) -> dict[str, Any]:
    return {
        "type": "categorical_hmm",
        "startprob": np.asarray(m.startprob_, float).tolist(),
        "transmat": np.asarray(m.transmat_, float).tolist(),
        "emissionprob": np.asarray(m.emissionprob_, float).tolist(),
    }
