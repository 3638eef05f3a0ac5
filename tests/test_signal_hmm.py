"""Gesture kernels: smoothing against numpy, extrema against scipy, HMMs against hmmlearn."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import argrelextrema

from hri_intent import _core

WINDOWS = ["flat", "hanning", "hamming", "bartlett", "blackman"]


def cookbook_numpy(x, window_len, window):
    """The SciPy-cookbook smooth() recipe in numpy."""
    if window_len < 3:
        return x
    s = np.r_[x[window_len - 1 : 0 : -1], x, x[-2 : -window_len - 1 : -1]]
    w = np.ones(window_len) if window == "flat" else getattr(np, window)(window_len)
    return np.convolve(w / w.sum(), s, mode="valid")


@pytest.mark.parametrize("window", WINDOWS)
def test_window_weights_are_numpys(window):
    for n in (1, 3, 4, 10, 11):
        ref = np.ones(n) if window == "flat" else getattr(np, window)(n)
        np.testing.assert_allclose(_core.window_weights(window, n), ref, atol=1e-15)


@pytest.mark.parametrize("window", WINDOWS)
@pytest.mark.parametrize("n", [3, 5, 10, 11])
def test_smooth_cookbook_matches_numpy(window, n):
    x = np.abs(np.random.default_rng(n).normal(size=40)).cumsum() % 7
    np.testing.assert_allclose(_core.smooth_cookbook(x, n, window), cookbook_numpy(x, n, window), atol=1e-12)


def test_smooth_centered_is_the_aligned_part():
    x = np.sin(np.linspace(0, 6, 50)) + 0.1 * np.random.default_rng(0).normal(size=50)
    full = cookbook_numpy(x, 9, "bartlett")
    np.testing.assert_allclose(_core.smooth_centered(x, 9, "bartlett"), full[4 : 4 + 50], atol=1e-12)
    assert len(_core.smooth_centered(x[:5], 9, "hanning")) == 5  # window capped at the signal length
    assert _core.smooth_centered(x[:2], 9, "hanning") == list(x[:2])


def test_smooth_errors():
    with pytest.raises(ValueError, match="at least as long"):
        _core.smooth_cookbook(np.zeros(4), 5, "flat")
    with pytest.raises(ValueError, match="window must be"):
        _core.smooth_cookbook(np.zeros(10), 5, "gauss")


def test_extrema_match_scipy():
    rng = np.random.default_rng(3)
    for _ in range(50):
        x = rng.integers(0, 5, rng.integers(1, 40)).astype(float)  # plateaus included
        assert _core.local_maxima(x) == list(argrelextrema(x, np.greater)[0])
        assert _core.local_minima(x) == list(argrelextrema(x, np.less)[0])


def test_segments_on_hand_built_signals():
    # two bumps: one segment each, split at the valley
    x = np.array([0, 1, 3, 1, 0.5, 2, 4, 2, 0], float)
    assert _core.segments_from_extrema(x) == [(0, 4), (4, 8)]
    # one bump, no minimum: one segment over the whole signal
    assert _core.segments_from_extrema(np.array([0, 2, 5, 2, 0.0])) == [(0, 4)]
    # monotone: no maximum, no segment
    assert _core.segments_from_extrema(np.arange(6.0)) == []
    # four bumps: one segment per maximum, cut at each valley, however shallow
    x = np.array([0, 3, 1, 3, 2.5, 3.5, 0.2, 4, 0], float)
    assert _core.segments_from_extrema(x) == [(0, 2), (2, 4), (4, 6), (6, 8)]
    # a plateau between two maxima has no strict minimum: one movement
    assert _core.segments_from_extrema(np.array([0, 2, 1, 1, 2, 0.0])) == [(0, 5)]
    # ... unless it is a rest (exact zeros of the gated motion) and split_at_rest:
    # cut in the middle of the rest (a slow raise, a pause, the lowering)
    rest = np.array([0, 2, 3, 2, 0, 0, 0, 0, 1, 3, 1, 0.0])
    assert _core.segments_from_extrema(rest) == [(0, 11)]
    assert _core.segments_from_extrema(rest, split_at_rest=True) == [(0, 5), (5, 11)]
    assert _core.segments_from_extrema(np.array([0, 2, 1, 1, 2, 0.0]), split_at_rest=True) == [(0, 5)]


# ------------------------------------------------------------------ HMMs


def wikipedia_example():
    """Wikipedia "Viterbi algorithm" example: states Healthy/Fever, symbols normal/cold/dizzy."""
    start = np.array([0.6, 0.4])
    trans = np.array([[0.7, 0.3], [0.4, 0.6]])
    emit = np.array([[0.5, 0.4, 0.1], [0.1, 0.3, 0.6]])
    return start, trans, emit


def test_viterbi_on_the_published_worked_example():
    h = _core.DiscreteHmm(*wikipedia_example())
    logp, path = h.decode(np.array([0, 1, 2]))
    # Best path Healthy, Healthy, Fever with probability 0.01512.
    assert list(path) == [0, 0, 1]
    assert np.exp(logp) == pytest.approx(0.01512, rel=1e-12)
    # Forward: P(normal, cold, dizzy) = 0.03628 (sum over all paths).
    assert np.exp(h.score(np.array([0, 1, 2]))) == pytest.approx(0.03628, rel=1e-12)


def hmmlearn_model(start, trans, emit):
    from hmmlearn.hmm import CategoricalHMM

    m = CategoricalHMM(n_components=len(start), init_params="", params="")
    m.n_features = emit.shape[1]
    m.startprob_, m.transmat_, m.emissionprob_ = start, trans, emit
    return m


def random_hmm(rng, S, M, zero_row=False):
    start = rng.dirichlet(np.ones(S))
    trans = rng.dirichlet(np.ones(S), size=S)
    emit = rng.dirichlet(np.ones(M) * 0.5, size=S)
    emit[emit < 0.05] = 0  # exact zeros: log 0 = -inf
    emit /= emit.sum(axis=1, keepdims=True)
    if zero_row:
        trans[S - 1] = 0  # a state that cannot be left (as hmmlearn leaves unvisited states)
        start[S - 1] = 0
        start /= start.sum()
    return start, trans, emit


def test_forward_and_viterbi_match_hmmlearn():
    rng = np.random.default_rng(4)
    for trial in range(30):
        S, M = int(rng.integers(2, 12)), 11
        params = random_hmm(rng, S, M)
        ours = _core.DiscreteHmm(*params)
        ref = hmmlearn_model(*params)
        for T in (1, 2, 7, 40):
            obs = rng.integers(0, M, T)
            with np.errstate(divide="ignore"):
                ref_score = ref.score(obs[:, None])
                ref_lp, ref_path = ref.decode(obs[:, None], algorithm="viterbi")
            lp, path = ours.decode(obs)
            if np.isfinite(ref_score):
                assert ours.score(obs) == pytest.approx(ref_score, abs=1e-9), (trial, T)
                assert lp == pytest.approx(ref_lp, abs=1e-9)
                # paths can differ only between equally probable paths
                if not np.array_equal(path, ref_path):
                    assert path_logp(params, obs, path) == pytest.approx(path_logp(params, obs, ref_path), abs=1e-9)
            else:
                assert ours.score(obs) == -np.inf and lp == -np.inf


def test_zero_transition_row_against_brute_force():
    # hmmlearn refuses to score such a model (its fit can still produce one, as for
    # the thesis's left-handshake HMM): check against enumeration of all paths.
    import itertools

    from scipy.special import logsumexp

    rng = np.random.default_rng(5)
    for _ in range(20):
        params = random_hmm(rng, 3, 4, zero_row=True)
        h = _core.DiscreteHmm(*params)
        for T in (1, 2, 4):
            obs = rng.integers(0, 4, T)
            lps = np.array([path_logp(params, obs, np.array(p)) for p in itertools.product(range(3), repeat=T)])
            best = lps.max()
            assert h.score(obs) == (pytest.approx(logsumexp(lps), abs=1e-9) if np.isfinite(best) else -np.inf)
            lp, path = h.decode(obs)
            assert lp == (pytest.approx(best, abs=1e-9) if np.isfinite(best) else -np.inf)
            if np.isfinite(best):
                assert path_logp(params, obs, path) == pytest.approx(best, abs=1e-9)


def path_logp(params, obs, path):
    start, trans, emit = params
    with np.errstate(divide="ignore"):
        lp = np.log(start[path[0]]) + np.log(emit[path[0], obs[0]])
        for t in range(1, len(obs)):
            lp += np.log(trans[path[t - 1], path[t]]) + np.log(emit[path[t], obs[t]])
    return lp


def test_long_sequences_do_not_underflow():
    h = _core.DiscreteHmm(*wikipedia_example())
    obs = np.tile([0, 1, 2], 2000)
    s = h.score(obs)
    assert np.isfinite(s) and s < -1000


def test_hmm_bad_input():
    start, trans, emit = wikipedia_example()
    with pytest.raises(ValueError, match="sums to"):
        _core.DiscreteHmm(start, trans * 2, emit)
    with pytest.raises(ValueError, match="n_states"):
        _core.DiscreteHmm(start, np.eye(3), emit)
    h = _core.DiscreteHmm(start, trans, emit)
    with pytest.raises(ValueError, match="outside"):
        h.score(np.array([0, 3]))
    with pytest.raises(ValueError, match="empty"):
        h.score(np.array([], dtype=int))
