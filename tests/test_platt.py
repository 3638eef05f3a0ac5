"""Our Platt sigmoids (training.platt) against independent fits and worked examples."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent.training.platt import (
    _couple,
    _fold_decision_values,
    fit_sigmoid,
    platt_probabilities,
    platt_sigmoids,
)


def sigmoid(f, a, b):
    return 1.0 / (1.0 + np.exp(a * f + b))


def test_fit_sigmoid_worked_example():
    # Two samples f = -1 (negative), +1 (positive): targets 1/3 and 2/3, which the
    # sigmoid meets exactly at A = -ln 2, B = 0 (A f + B = -+ln 2).
    a, b = fit_sigmoid(np.array([-1.0, 1.0]), np.array([False, True]))
    assert a == pytest.approx(-np.log(2.0), abs=1e-6) and b == pytest.approx(0.0, abs=1e-6)
    # Three positives at f = 2, one negative at 0: targets 4/5 and 1/3 met exactly too.
    a, b = fit_sigmoid(np.array([2.0, 2.0, 2.0, 0.0]), np.array([True, True, True, False]))
    assert b == pytest.approx(np.log(2.0), abs=1e-6)  # P(0) = 1/3
    assert sigmoid(2.0, a, b) == pytest.approx(0.8, abs=1e-6)


def cv_decision_values(tables):
    sel = tables["head_session"] == "fit_headpose15"
    X, y = tables["head_angles"][sel], tables["head_label"][sel]
    first = y == 0  # libsvm's first class of the pair
    return _fold_decision_values(X, first, 1.0, 10.0, 5, np.random.default_rng(0)), first


def test_fit_sigmoid_equals_sklearn_sigmoid_calibration_on_thesis_head_pose(tables):
    from sklearn.calibration import _sigmoid_calibration

    f, first = cv_decision_values(tables)
    a, b = fit_sigmoid(f, first)
    a_ref, b_ref = _sigmoid_calibration(f, first.astype(int))  # same model, L-BFGS
    assert a < 0  # positive decision values mean the first class
    grid = np.linspace(f.min(), f.max(), 201)
    assert np.max(np.abs(sigmoid(grid, a, b) - sigmoid(grid, a_ref, b_ref))) < 1e-5
    assert a == pytest.approx(a_ref, rel=1e-4) and b == pytest.approx(b_ref, rel=1e-4, abs=1e-5)


def test_fit_sigmoid_is_the_minimum_of_the_cross_entropy(tables):
    from scipy.optimize import minimize

    f, first = cv_decision_values(tables)
    n1, n0 = first.sum(), (~first).sum()
    t = np.where(first, (n1 + 1) / (n1 + 2), 1 / (n0 + 2))

    def loss(ab):
        p = np.clip(sigmoid(f, *ab), 1e-300, 1 - 1e-16)
        return -np.sum(t * np.log(p) + (1 - t) * np.log1p(-p))

    ours = np.array(fit_sigmoid(f, first))
    ref = minimize(loss, [0.0, 0.0], method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 20000}).x
    np.testing.assert_allclose(ours, ref, rtol=1e-4, atol=1e-6)
    assert loss(ours) <= loss(ref) + 1e-9


def test_fit_sigmoid_bad_input():
    with pytest.raises(ValueError, match="finite"):
        fit_sigmoid(np.array([np.nan, 1.0]), np.array([True, False]))
    with pytest.raises(ValueError, match="as many"):
        fit_sigmoid(np.array([1.0]), np.array([True, False]))


def test_coupling_solves_wu_lin_weng_method_2():
    # The minimiser of p'Qp subject to sum p = 1, from the KKT linear system.
    rng = np.random.default_rng(3)
    for k in (2, 3, 5, 11):
        for _ in range(20):
            r = np.zeros((k, k))
            iu = np.triu_indices(k, 1)
            r[iu] = rng.uniform(0.02, 0.98, len(iu[0]))
            r.T[iu] = 1 - r[iu]
            Q = -r.T * r
            np.fill_diagonal(Q, np.sum(r * r, axis=0))
            kkt = np.block([[Q, np.ones((k, 1))], [np.ones((1, k)), np.zeros((1, 1))]])
            exact = np.linalg.solve(kkt, np.r_[np.zeros(k), 1.0])[:k]
            p = _couple(r)
            assert p.sum() == pytest.approx(1.0, abs=1e-12)
            np.testing.assert_allclose(p, exact, atol=0.005)  # libsvm stops at max |Qp - p'Qp| < 0.005 / k
    # Two classes: the pair probability itself, up to where libsvm's iteration stops
    # (libsvm, and so scikit-learn's SVC, couple two classes the same way).
    r = np.array([[0.0, 0.8], [0.2, 0.0]])
    p = _couple(r)
    np.testing.assert_allclose(p, [0.8, 0.2], atol=1e-6)
    assert not np.array_equal(p, [0.8, 0.2])


def test_platt_sigmoids_per_pair_and_seeded(thesis_dir):
    a = np.genfromtxt(thesis_dir / "gestures_detection" / "data.csv", delimiter=",", skip_header=1)
    X, y = a[:, :5], a[:, 5].astype(int)
    keep = np.isin(y, [0, 1, 2])
    A, B = platt_sigmoids(X[keep], y[keep], 10.0, 0.01, seed=0)
    assert A.shape == B.shape == (3,) and np.all(A < 0)  # pairs (0,1), (0,2), (1,2)
    A2, B2 = platt_sigmoids(X[keep], y[keep], 10.0, 0.01, seed=0)
    np.testing.assert_array_equal(A, A2)
    np.testing.assert_array_equal(B, B2)
    A3, _ = platt_sigmoids(X[keep], y[keep], 10.0, 0.01, seed=1)
    assert not np.array_equal(A, A3)  # the folds follow the seed
    # Decision values favouring class 0 in both its pairs, then class 2 in both of its.
    P = platt_probabilities(np.array([[5.0, 5.0, 0.0], [-5.0, -5.0, -5.0]]), A, B, 3)
    assert P[0].argmax() == 0 and P[1].argmax() == 2
    np.testing.assert_allclose(P.sum(axis=1), 1.0)
