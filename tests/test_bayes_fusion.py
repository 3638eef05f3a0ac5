"""Bayes-risk thresholds against brute force; fusion against numpy."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import _core
from hri_intent.training.model_selection import bayes_threshold


def brute_force(pos, neg, bins, positive_below, rule):
    """Error of every candidate edge straight from the samples (no histograms)."""
    edges = np.linspace(0, 1, bins + 1)
    pos = pos[(pos >= 0) & (pos <= 1)]
    neg = neg[(neg >= 0) & (neg <= 1)]
    errs = []
    for i in range(1, bins):
        t, t_next = edges[i], edges[i + 1] if rule == "thesis" else edges[i]
        if positive_below:  # negatives below t are false detections, positives beyond are misses
            e = np.mean(neg < t) + np.mean(pos >= t_next)
        else:
            e = np.mean(pos < t) + np.mean(neg >= t_next)
        errs.append(e)
    errs = np.array(errs)
    return edges[1 + int(np.argmin(errs))], errs


@pytest.mark.parametrize("rule", ["thesis", "strict"])
@pytest.mark.parametrize("positive_below", [True, False])
def test_bayes_threshold_equals_brute_force(rule, positive_below):
    rng = np.random.default_rng(11)
    for _ in range(20):
        a = rng.beta(2, 5, rng.integers(50, 500))
        b = rng.beta(5, 2, rng.integers(50, 500))
        pos, neg = (a, b) if positive_below else (b, a)
        for bins in (10, 20, 100):
            t, err = bayes_threshold(pos, neg, bins, positive_below, rule=rule)
            t_ref, err_ref = brute_force(pos, neg, bins, positive_below, rule)
            np.testing.assert_allclose(err, err_ref, atol=1e-12)
            assert t == pytest.approx(t_ref)


def test_thesis_thresholds_on_the_thesis_data(tables):
    gs = tables["gaze_session"] == "12"
    d, lab = tables["gaze_distance_m"][gs], tables["gaze_label"][gs]
    t, _ = bayes_threshold(d[lab == 1], d[lab == 0], 100, positive_below=True)
    assert t == pytest.approx(0.37)
    s_sel = tables["intent_session"] == "3"
    s, lab = tables["intent_score"][s_sel], tables["intent_label"][s_sel]
    t, _ = bayes_threshold(s[lab == 1], s[lab == 0], 20, positive_below=False)
    assert t == pytest.approx(0.45)


def test_bayes_threshold_bad_input():
    with pytest.raises(ValueError):
        bayes_threshold(np.array([]), np.array([0.5]), 10, True)
    with pytest.raises(ValueError):
        bayes_threshold(np.array([2.0]), np.array([0.5]), 10, True)


def test_fusion_matches_numpy_and_thesis_weights():
    rng = np.random.default_rng(12)
    g, h, p = rng.uniform(0, 1, (3, 500))
    r = _core.fuse_scores(g, h, p)
    np.testing.assert_allclose(r["fused"], 0.47 * g + 0.38 * p + 0.15 * h, atol=1e-15)
    np.testing.assert_array_equal(r["potential_intent"], 0.47 * g + 0.38 * p + 0.15 * h >= 0.45)
    assert np.all(r["measured"] == 7)


def test_fusion_missing_modalities_documented_fallback():
    nan = np.nan
    g = np.array([0.9, nan, nan, 0.2])
    h = np.array([nan, 0.8, nan, 0.9])
    p = np.array([0.7, nan, nan, 0.6])
    r = _core.fuse_scores(g, h, p)  # renormalize over what was measured
    np.testing.assert_allclose(r["fused"][0], (0.47 * 0.9 + 0.38 * 0.7) / 0.85)
    np.testing.assert_allclose(r["fused"][1], 0.8)
    assert np.isnan(r["fused"][2]) and not r["potential_intent"][2] and r["measured"][2] == 0
    np.testing.assert_allclose(r["fused"][3], 0.47 * 0.2 + 0.15 * 0.9 + 0.38 * 0.6)
    assert list(r["measured"]) == [_core.MEASURED_GAZE | _core.MEASURED_POSTURE, _core.MEASURED_HEAD, 0, 7]
    z = _core.fuse_scores(g, h, p, _core.FusionConfig(missing=_core.MissingPolicy.zero))  # missing counts as 0
    np.testing.assert_allclose(z["fused"][0], 0.47 * 0.9 + 0.38 * 0.7)
    np.testing.assert_allclose(z["fused"][1], 0.15 * 0.8)


def test_fusion_bad_config():
    one = np.array([0.5])
    with pytest.raises(ValueError, match="weights"):
        _core.fuse_scores(one, one, one, _core.FusionConfig(w_gaze=-1))
    with pytest.raises(ValueError, match="threshold"):
        _core.fuse_scores(one, one, one, _core.FusionConfig(threshold=2))
    with pytest.raises(ValueError, match="weights"):  # checked once when a model is built
        _core.FusionConfig(w_gaze=float("nan")).validate()
    with pytest.raises(TypeError):  # a mode is an enum, not a free string
        _core.FusionConfig(missing="guess")
    with pytest.raises(ValueError, match="shape"):
        _core.fuse_scores(one, np.array([0.5, 0.5]), one)


def test_core_threshold_classifies_both_sides():
    v = np.array([0.1, 0.37, 0.370001, 0.9])
    np.testing.assert_array_equal(_core.BayesThreshold(0.37, True).classify(v), [True, True, False, False])
    np.testing.assert_array_equal(
        _core.BayesThreshold(0.45, False).classify(np.array([0.44, 0.45, 0.8])), [False, True, True]
    )
    with pytest.raises(ValueError):
        _core.BayesThreshold(float("nan"), True)
