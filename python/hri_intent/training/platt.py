"""SVC probabilities: Platt sigmoids fitted here, not by ``SVC(probability=True)``
(deprecated in scikit-learn 1.9, removed in 1.11).

The method is libsvm's, so a bundle means what it always meant:

* per class pair (i, j), i < j in class order, the pair's samples are shuffled
  (seeded) and cut into 5 folds; an RBF SVC with the model's C and gamma is
  fitted on 4 folds and gives decision values on the fifth (libsvm's
  ``svm_binary_svc_probability``);
* on those cross-validated values f, the sigmoid P(class i | f) =
  1 / (1 + exp(A f + B)) is fitted by the Newton method with backtracking of
  Lin, Lin and Weng (2007), "A note on Platt's probabilistic outputs for support
  vector machines", on Platt's prior-corrected targets
  (N+ + 1) / (N+ + 2) and 1 / (N- + 2);
* at prediction, the pair probabilities (clipped to [1e-7, 1 - 1e-7]) are
  coupled into class probabilities by Wu, Lin and Weng (2004), method 2, with
  libsvm's iteration and stopping rule (what the C++ core runs).

Decision values are in libsvm's internal sign convention: positive means the
pair's first class i (scikit-learn's public ``decision_function`` is the
negative of it for two classes, equal to it for more).
"""

from __future__ import annotations

import copy

import numpy as np

__all__ = ["PLATT_FOLDS", "fit_sigmoid", "platt_sigmoids", "pairwise_decision_values", "platt_probabilities"]

PLATT_FOLDS = 5
MIN_PAIR_PROBABILITY = 1e-7  # libsvm's clip of each pair probability before coupling


def _sigmoid_objective(f: np.ndarray, t: np.ndarray, A: float, B: float) -> float:
    """Cross-entropy of targets t under P = 1 / (1 + exp(A f + B)), overflow-safe."""
    z = A * f + B
    # -t log P - (1 - t) log(1 - P) = t z + log(1 + exp(-z))  (written per sign of z)
    return float(
        np.sum(np.where(z >= 0, t * z + np.log1p(np.exp(-np.abs(z))), (t - 1) * z + np.log1p(np.exp(-np.abs(z)))))
    )


def fit_sigmoid(decision: np.ndarray, positive: np.ndarray, max_iter: int = 100) -> tuple[float, float]:
    """(A, B) of P(positive | f) = 1 / (1 + exp(A f + B)), by the Newton method
    with backtracking of Lin, Lin and Weng (2007).

    ``decision``: decision values f; ``positive``: True where the sample is of
    the class whose probability is modelled.
    """
    f = np.asarray(decision, dtype=float).ravel()
    pos = np.asarray(positive, dtype=bool).ravel()
    if f.shape != pos.shape or f.size == 0 or not np.all(np.isfinite(f)):
        raise ValueError("fit_sigmoid: need as many finite decision values as labels (at least one)")
    n_pos, n_neg = float(pos.sum()), float((~pos).sum())
    t = np.where(pos, (n_pos + 1.0) / (n_pos + 2.0), 1.0 / (n_neg + 2.0))  # Platt's prior-corrected targets
    min_step, sigma, eps = 1e-10, 1e-12, 1e-5  # the paper's constants (sigma keeps the Hessian positive definite)
    A, B = 0.0, float(np.log((n_neg + 1.0) / (n_pos + 1.0)))
    fval = _sigmoid_objective(f, t, A, B)
    for _ in range(max_iter):
        z = A * f + B
        e = np.exp(-np.abs(z))
        p = np.where(z >= 0, e / (1.0 + e), 1.0 / (1.0 + e))  # P at the current (A, B)
        q = np.where(z >= 0, 1.0 / (1.0 + e), e / (1.0 + e))  # 1 - P without cancellation
        d2 = p * q
        h11, h22, h21 = sigma + np.dot(f * f, d2), sigma + d2.sum(), np.dot(f, d2)
        d1 = t - p
        g1, g2 = np.dot(f, d1), d1.sum()
        if abs(g1) < eps and abs(g2) < eps:
            break
        det = h11 * h22 - h21 * h21
        dA, dB = -(h22 * g1 - h21 * g2) / det, -(-h21 * g1 + h11 * g2) / det  # Newton direction
        gd = g1 * dA + g2 * dB
        step = 1.0
        while step >= min_step:  # backtracking with the sufficient-decrease (Armijo) rule
            newA, newB = A + step * dA, B + step * dB
            newf = _sigmoid_objective(f, t, newA, newB)
            if newf < fval + 1e-4 * step * gd:
                A, B, fval = newA, newB, newf
                break
            step /= 2.0
        else:
            break  # no decrease along the Newton direction: (A, B) is as good as it gets
    return float(A), float(B)


def _fold_decision_values(
    X: np.ndarray, first: np.ndarray, C: float, gamma: float, folds: int, rng: np.random.Generator
) -> np.ndarray:
    """Cross-validated decision values of a two-class problem (``first``: the +1 class)."""
    from sklearn.svm import SVC

    n = len(first)
    perm = rng.permutation(n)
    dec = np.empty(n)
    for k in range(folds):
        test = perm[k * n // folds : (k + 1) * n // folds]
        train = np.setdiff1d(perm, test, assume_unique=True)
        n_first = int(first[train].sum())
        if n_first == 0 or n_first == len(train):  # one class left to learn from: libsvm's +-1
            dec[test] = 1.0 if n_first else -1.0
            continue
        svc = SVC(C=C, gamma=gamma).fit(X[train], np.where(first[train], 1, -1))
        dec[test] = svc.decision_function(X[test])  # classes_ = [-1, 1]: positive means +1 (the first class)
    return dec


def platt_sigmoids(
    X: np.ndarray, y: np.ndarray, C: float, gamma: float, folds: int = PLATT_FOLDS, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """libsvm's Platt parameters (prob_a, prob_b), one per class pair in libsvm order
    (0,1), (0,2), ..., (1,2), ...; P(pair's first class | f) = 1 / (1 + exp(a f + b))."""
    X = np.asarray(X, dtype=float)
    y = np.asarray(y)
    classes = np.unique(y)
    rng = np.random.default_rng(seed)
    prob_a, prob_b = [], []
    for i in range(len(classes)):
        for j in range(i + 1, len(classes)):
            sel = np.flatnonzero((y == classes[i]) | (y == classes[j]))
            first = y[sel] == classes[i]
            dec = _fold_decision_values(X[sel], first, C, gamma, folds, rng)
            a, b = fit_sigmoid(dec, first)
            prob_a.append(a)
            prob_b.append(b)
    return np.asarray(prob_a), np.asarray(prob_b)


def pairwise_decision_values(svc, X: np.ndarray) -> np.ndarray:
    """A fitted scikit-learn SVC's decision values (n, n_pairs) in libsvm's convention."""
    if len(svc.classes_) == 2:
        return -np.asarray(svc.decision_function(X), float)[:, None]
    ovo = copy.copy(svc)  # one-vs-one values whatever shape the caller's model reports
    ovo.decision_function_shape = "ovo"
    return np.asarray(ovo.decision_function(X), float)


def _couple(r: np.ndarray) -> np.ndarray:
    """Wu, Lin and Weng (2004) method 2 for one sample: min p'Qp, sum p = 1, with
    libsvm's coordinate iteration and stopping rule (max |(Qp)_t - p'Qp| < 0.005 / k)."""
    k = len(r)
    Q = -r.T * r  # Q[t, j] = -r[j, t] r[t, j] off the diagonal
    np.fill_diagonal(Q, np.sum(r * r, axis=0))  # Q[t, t] = sum_j r[j, t]^2 (r[t, t] = 0)
    p = np.full(k, 1.0 / k)
    for _ in range(max(100, k)):
        Qp = Q @ p
        pQp = p @ Qp
        if np.max(np.abs(Qp - pQp)) < 0.005 / k:
            break
        for t in range(k):
            diff = (-Qp[t] + pQp) / Q[t, t]
            p[t] += diff
            pQp = (pQp + diff * (diff * Q[t, t] + 2 * Qp[t])) / (1 + diff) / (1 + diff)
            Qp = (Qp + diff * Q[t]) / (1 + diff)
            p /= 1 + diff
    return p


def platt_probabilities(decision: np.ndarray, prob_a: np.ndarray, prob_b: np.ndarray, n_classes: int) -> np.ndarray:
    """Class probabilities (n, n_classes) from libsvm-convention pair decision values (n, n_pairs)."""
    dec = np.atleast_2d(np.asarray(decision, float))
    a, b = np.asarray(prob_a, float), np.asarray(prob_b, float)
    z = dec * a + b
    pair = np.where(z >= 0, np.exp(-np.abs(z)) / (1 + np.exp(-np.abs(z))), 1 / (1 + np.exp(-np.abs(z))))
    pair = np.clip(pair, MIN_PAIR_PROBABILITY, 1 - MIN_PAIR_PROBABILITY)
    iu, ju = np.triu_indices(n_classes, 1)  # libsvm's pair order
    out = np.empty((len(dec), n_classes))
    for s in range(len(dec)):
        r = np.zeros((n_classes, n_classes))
        r[iu, ju] = pair[s]
        r[ju, iu] = 1 - pair[s]
        out[s] = _couple(r)
    return out
