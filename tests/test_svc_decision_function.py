"""SVC.decision_function in both of scikit-learn's shapes against scikit-learn itself.

scikit-learn's own datasets (iris 3 classes, wine 3, breast cancer 2,
digits 10) and the thesis's gesture segments (5 features, 10 classes): the
core rebuilt from the fitted SVC's libsvm parameters must give the same
values, to 1e-9, on the training points and on points around them.
"""

from __future__ import annotations

import numpy as np
import pytest
from sklearn import datasets
from sklearn.svm import SVC

from hri_intent import _core
from hri_intent.bundle import BundleError, classifier_from_json
from hri_intent.training.export import classifier_to_json
from hri_intent.training.platt import platt_sigmoids


def core_svc(ref: SVC, shape: str | None = None):
    """The core SVC from a fitted sklearn SVC without probabilities (libsvm's internal convention)."""
    return _core.SvcClassifier(
        ref.support_vectors_,
        ref.n_support_.tolist(),
        ref._dual_coef_,
        ref._intercept_.tolist(),
        [],
        [],
        ref.classes_.astype(int).tolist(),
        float(ref._gamma),
        ref.decision_function_shape if shape is None else shape,
    )


def queries(X, seed, n=300):
    rng = np.random.default_rng(seed)
    lo, hi = X.min(0), X.max(0)
    return np.vstack([X, rng.uniform(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo), (n, X.shape[1]))])


def thesis_segments(thesis_dir):
    a = np.genfromtxt(thesis_dir / "gestures_detection" / "data.csv", delimiter=",", skip_header=1)
    return a[:, :5], a[:, 5].astype(int)


DATASETS = {
    "iris": lambda _: datasets.load_iris(return_X_y=True),
    "wine": lambda _: datasets.load_wine(return_X_y=True),
    "breast_cancer": lambda _: datasets.load_breast_cancer(return_X_y=True),
    "digits": lambda _: datasets.load_digits(return_X_y=True),
    "thesis_segments": lambda d: thesis_segments(d),
}


@pytest.mark.parametrize("shape", ["ovr", "ovo"])
@pytest.mark.parametrize("name", list(DATASETS))
def test_decision_function_identical_to_sklearn(request, name, shape):
    thesis_dir = request.getfixturevalue("thesis_dir") if name == "thesis_segments" else None
    X, y = DATASETS[name](thesis_dir)
    X = np.asarray(X, dtype=float)
    ref = SVC(C=10.0, gamma="scale", decision_function_shape=shape).fit(X, y)
    core = core_svc(ref)
    assert core.decision_function_shape == shape
    Q = queries(X, 7)
    want = ref.decision_function(Q)
    got = core.decision_function(Q)
    assert got.shape == want.shape  # (n,) for two classes, (n, n_classes) ovr, (n, n_pairs) ovo
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(core.predict(Q), ref.predict(Q))
    if len(ref.classes_) > 2 and shape == "ovr":  # the classes the ovr values rank first are sklearn's
        np.testing.assert_array_equal(np.argmax(got, axis=1), np.argmax(want, axis=1))


@pytest.mark.parametrize("shape", ["ovr", "ovo"])
def test_shape_survives_the_bundle_and_old_bundles_read_as_ovr(thesis_dir, shape):
    X, y = thesis_segments(thesis_dir)
    ref = SVC(C=10, gamma=0.01, decision_function_shape=shape).fit(X, y)
    obj = classifier_to_json(ref, platt_sigmoids(X, y, 10, 0.01))
    assert obj.get("decision_function_shape", "ovr") == shape
    core = classifier_from_json(obj)
    assert core.decision_function_shape == shape
    Q = queries(X, 3)
    np.testing.assert_allclose(core.decision_function(Q), ref.decision_function(Q), rtol=0, atol=1e-9)
    old = {k: v for k, v in obj.items() if k != "decision_function_shape"}  # a bundle written before the key existed
    assert classifier_from_json(old).decision_function_shape == "ovr"
    with pytest.raises(BundleError, match="decision_function_shape"):
        classifier_from_json({**obj, "decision_function_shape": "ovx"})


def test_unknown_shape_is_a_clear_error():
    X, y = datasets.load_iris(return_X_y=True)
    ref = SVC().fit(X, y)
    with pytest.raises(ValueError, match="decision_function_shape must be 'ovr' or 'ovo', got 'ovx'"):
        core_svc(ref, "ovx")
