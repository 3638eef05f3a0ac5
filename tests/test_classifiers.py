"""Core KNN / SVC inference against scikit-learn on the thesis datasets."""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.neighbors import KNeighborsClassifier
from sklearn.svm import SVC

from hri_intent import _core
from hri_intent.bundle import classifier_from_json
from hri_intent.training.export import classifier_to_json
from hri_intent.training.platt import (
    pairwise_decision_values,
    platt_probabilities,
    platt_sigmoids,
)


def fit_svc(X, y, **kw):
    """A scikit-learn SVC, its core twin, the Python-side probabilities
    (X -> (n, n_classes)) and our Platt sigmoids (prob_a, prob_b)."""
    ref = SVC(**kw).fit(X, y)
    platt = platt_sigmoids(X, y, kw["C"], kw["gamma"])
    proba = lambda Q: platt_probabilities(pairwise_decision_values(ref, Q), *platt, len(ref.classes_))  # noqa: E731
    return ref, classifier_from_json(classifier_to_json(ref, platt)), proba, platt


def head15(tables):
    sel = tables["head_session"] == "fit_headpose15"
    return tables["head_angles"][sel], tables["head_label"][sel]


def segments(thesis_dir):
    a = np.genfromtxt(thesis_dir / "gestures_detection" / "data.csv.gz", delimiter=",", skip_header=1)
    return a[:, :5], a[:, 5].astype(int)


def queries(X, seed, n=400):
    rng = np.random.default_rng(seed)
    lo, hi = X.min(0), X.max(0)
    return np.vstack([X, rng.uniform(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo), (n, X.shape[1]))])


@pytest.mark.parametrize(("C", "gamma"), [(1.0, 10.0), (100.0, 0.1), (0.1, 1.0)])
def test_svc_binary_identical_to_sklearn_on_head_pose(tables, C, gamma):
    X, y = head15(tables)
    ref, core, proba, platt = fit_svc(X, y, C=C, gamma=gamma)
    Q = queries(X, 1)
    # The Platt stage exactly; end to end as close as the decision values (C = 100:
    # dual coefficients up to 100, summed in another order than libsvm's).
    exact = platt_probabilities(-core.decision_function(Q)[:, None], *platt, 2)
    np.testing.assert_allclose(core.predict_proba(Q), exact, rtol=0, atol=1e-12)
    np.testing.assert_allclose(core.predict_proba(Q), proba(Q), rtol=0, atol=1e-9)
    np.testing.assert_allclose(core.decision_function(Q), ref.decision_function(Q), rtol=0, atol=1e-9)
    np.testing.assert_array_equal(core.predict(Q), ref.predict(Q))


@pytest.mark.parametrize(
    ("C", "gamma", "path"), [(0.1, 10.0, "series"), (1.0, 1.0, "series"), (0.1, 1000.0, "kernels")]
)
def test_svc_one_feature_identical_to_sklearn_on_posture(tables, C, gamma, path):
    """The posture model's 1-D series (and the kernel path where the kernel is too narrow for it)."""
    sel = (tables["posture_session"] == tables["posture_session"][0]) & np.isfinite(tables["posture_ratio"])
    X, y = tables["posture_ratio"][sel][:, None], tables["posture_label"][sel]
    ref, core, proba, _ = fit_svc(X, y, C=C, gamma=gamma)
    assert (core.evaluation == "series") == (path == "series")
    Q = np.concatenate([queries(X, 3)[:, 0], [-50.0, -3.0, 2.5, 7.0, 1e3, 1e10, -1e300, 1e300]])[:, None]
    np.testing.assert_allclose(core.decision_function(Q), ref.decision_function(Q), rtol=0, atol=1e-9)
    np.testing.assert_allclose(core.predict_proba(Q), proba(Q), rtol=0, atol=1e-9)
    np.testing.assert_array_equal(core.predict(Q), ref.predict(Q))


def test_svc_multiclass_identical_to_sklearn_on_segments(thesis_dir):
    X, y = segments(thesis_dir)
    ref, core, proba, _ = fit_svc(X, y, C=10, gamma=0.01, decision_function_shape="ovo")
    Q = queries(X, 2)
    np.testing.assert_allclose(core.predict_proba(Q), proba(Q), rtol=0, atol=1e-12)
    np.testing.assert_allclose(core.decision_function(Q), ref.decision_function(Q), rtol=0, atol=1e-9)
    np.testing.assert_array_equal(core.predict(Q), ref.predict(Q))


def kth_distance_tied(X, q, k):
    d = np.sort(np.sum((X - q) ** 2, axis=1))
    return k < len(d) and d[k - 1] == d[k]


def check_knn(X, y, k, Q):
    ref = KNeighborsClassifier(n_neighbors=k).fit(X, y)
    core = classifier_from_json(classifier_to_json(ref))
    P, R = core.predict_proba(Q), ref.predict_proba(Q)
    tied = np.array([kth_distance_tied(X, q, k) for q in Q])
    # Identical wherever the k nearest neighbours are defined (no distance tie at
    # the k-th place): probabilities and labels, vote ties included.
    np.testing.assert_array_equal(P[~tied], R[~tied])
    np.testing.assert_array_equal(core.predict(Q)[~tied], ref.predict(Q)[~tied])
    # Where sklearn's tree breaks a distance tie by its traversal order, ours takes
    # the lower training index: both must be a valid k-neighbour set, i.e. all
    # strictly nearer points plus some of the points at the k-th distance.
    classes = np.unique(y)
    for qi in np.flatnonzero(tied):
        d = np.sum((X - Q[qi]) ** 2, axis=1)
        kth = np.sort(d)[k - 1]
        strict = np.bincount(np.searchsorted(classes, y[d < kth]), minlength=len(classes))
        boundary = np.bincount(np.searchsorted(classes, y[d == kth]), minlength=len(classes))
        free = k - strict.sum()
        lo, hi = strict / k, (strict + np.minimum(boundary, free)) / k
        for probs in (P[qi], R[qi]):
            assert np.all(probs >= lo - 1e-12) and np.all(probs <= hi + 1e-12)
            assert probs.sum() == pytest.approx(1.0)
        # ours: the lowest-index points at the boundary
        chosen = np.flatnonzero(d == kth)[:free]
        expect = (strict + np.bincount(np.searchsorted(classes, y[chosen]), minlength=len(classes))) / k
        np.testing.assert_array_equal(P[qi], expect)
    return int(np.sum(np.any(P != R, axis=1)))


@pytest.mark.parametrize("k", [1, 2, 5, 9, 10])
def test_knn_identical_to_sklearn_on_posture(tables, k):
    sel = np.isin(tables["posture_session"], ["posture1", "posture2", "pose3", "posture4", "posture5"])
    X = tables["posture_width_px"][sel, None]
    y = tables["posture_label"][sel]
    Q = queries(X, 3)
    n_differ = check_knn(X, y, k, Q)
    assert n_differ <= 0.005 * len(Q)  # only where sklearn's own tie order decides


@pytest.mark.parametrize("k", [1, 2, 3])
def test_knn_identical_to_sklearn_on_head_pose_and_segments(tables, thesis_dir, k):
    check_knn(*head15(tables), k, queries(head15(tables)[0], 4, 200))
    X, y = segments(thesis_dir)
    check_knn(X, y, k, queries(X, 5, 200))


def test_knn_vote_tie_goes_to_the_smaller_class():
    X = np.array([[0.0], [1.0], [10.0]])
    knn = _core.KnnClassifier(X, [7, 3, 3], 2)
    np.testing.assert_array_equal(knn.predict_proba(np.array([[0.4]])), [[0.5, 0.5]])
    assert knn.predict(np.array([[0.4]]))[0] == 3
    ref = KNeighborsClassifier(2).fit(X, [7, 3, 3])
    assert ref.predict([[0.4]])[0] == 3


def test_classifier_bad_input():
    with pytest.raises(ValueError, match="k must be"):
        _core.KnnClassifier(np.zeros((3, 1)), [0, 1, 0], 4)
    with pytest.raises(ValueError, match="labels"):
        _core.KnnClassifier(np.zeros((3, 1)), [0, 1], 1)
    with pytest.raises(ValueError, match="finite"):
        _core.KnnClassifier(np.array([[np.nan]]), [0], 1)
    knn = _core.KnnClassifier(np.zeros((3, 2)), [0, 1, 0], 1)
    with pytest.raises(ValueError, match="shape"):
        knn.predict_proba(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="n_support"):
        _core.SvcClassifier(np.zeros((2, 1)), [1, 2], np.zeros((1, 2)), [0.0], [1.0], [0.0], [0, 1], 1.0)
    with pytest.raises(ValueError, match="gamma"):
        _core.SvcClassifier(np.zeros((2, 1)), [1, 1], np.zeros((1, 2)), [0.0], [1.0], [0.0], [0, 1], -1.0)


@pytest.mark.parametrize("k", [1, 2, 3, 9, 20])
def test_knn_1d_fast_path_equals_brute_force_scan(k):
    # Many duplicates and exact ties: the sorted 1-D path must pick the same
    # neighbours as the scan used for d > 1 (a zero second column).
    rng = np.random.default_rng(k)
    x = rng.integers(0, 30, 300).astype(float)
    y = rng.integers(0, 3, 300)
    fast = _core.KnnClassifier(x[:, None], list(y), k)
    scan = _core.KnnClassifier(np.c_[x, np.zeros_like(x)], list(y), k)
    q = np.r_[np.arange(-2, 33, 0.5), rng.uniform(-5, 35, 200)]
    np.testing.assert_array_equal(fast.predict_proba(q[:, None]), scan.predict_proba(np.c_[q, np.zeros_like(q)]))
    np.testing.assert_array_equal(fast.predict(q[:, None]), scan.predict(np.c_[q, np.zeros_like(q)]))
