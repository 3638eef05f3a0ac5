"""Training reproduces the thesis model selection on the thesis data."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hri_intent import PotentialIntentDetector, load_bundle
from hri_intent.bundle import default_bundle_path


def test_report_has_the_contract_keys_and_thesis_choices(trained):
    _, r = trained
    assert r["head_pose"]["chosen"] == {"model": "svc", "C": 1.0, "gamma": 10.0}
    assert r["head_pose"]["cv_accuracy"] == pytest.approx(0.876, abs=0.002)
    assert 0.6 < r["head_pose"]["cv_accuracy_pooled"] < r["head_pose"]["cv_accuracy"]
    assert r["posture"]["chosen"] == {"model": "knn", "k": 9}
    assert r["posture"]["cv_accuracy"] > 0.95
    assert r["gaze"]["threshold_m"] == pytest.approx(0.37)
    assert r["intent"]["threshold"] == pytest.approx(0.45)
    # every grid point is in the table: 25 SVC + 10 KNN
    for part in (r["head_pose"]["thesis_euler"], r["posture"]["shoulder_width_px"]):
        assert len(part["table"]) == 35
        best = max(row["cv_accuracy"] for row in part["table"])
        assert part["cv_accuracy"] == best
    # the distance-independent posture feature is at least as good as pixels
    assert r["posture"]["shoulder_width_ratio"]["cv_accuracy"] >= r["posture"]["cv_accuracy"]
    # the default head model: chosen by grouped CV on log loss (calibration), accuracy reported beside it
    fd = r["head_pose"]["face_direction"]
    assert fd["log_loss"] == min(row["log_loss"] for row in fd["table"]) and fd["cv_accuracy"] > 0.7
    assert sum(b["n"] for b in fd["reliability"]) == r["head_pose"]["n_samples"]


def _assert_same(a, b, where="models"):
    """Equal structure and values; floats to 1e-9 relative (EM in hmmlearn
    differs in the last digits between numpy 1.x and 2.x)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and sorted(a) == sorted(b), where
        for k in a:
            _assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            _assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-9, abs=1e-12), where
    else:
        assert a == b, where


def test_trained_bundle_loads_and_matches_the_shipped_one(trained):
    path, _ = trained
    fresh, shipped = load_bundle(path), load_bundle(default_bundle_path())
    _assert_same(fresh["raw"]["models"], shipped["raw"]["models"])


def test_chosen_models_reproduce_sklearn_on_thesis_data(trained, tables):
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    from hri_intent.training.platt import pairwise_decision_values, platt_probabilities

    path, report = trained
    det = PotentialIntentDetector(path, _thesis())
    sel = tables["head_session"] == "fit_headpose15"
    X, y = tables["head_angles"][sel], tables["head_label"][sel]
    assert report["head_pose"]["chosen"] == {"model": "svc", "C": 1.0, "gamma": 10.0}
    platt = report["head_pose"]["thesis_euler"]["platt"]
    svc = SVC(C=1, gamma=10).fit(X, y)
    # What training reports (its sigmoids on scikit-learn's decision values) is what the core computes.
    p_training = platt_probabilities(pairwise_decision_values(svc, X), platt["prob_a"], platt["prob_b"], 2)[:, 1]
    r = det.score_features(X, np.full(len(X), np.nan), np.full(len(X), np.nan))
    np.testing.assert_allclose(r["head"], p_training, rtol=0, atol=1e-12)
    ps = np.concatenate(
        [
            np.flatnonzero(tables["posture_session"] == s)
            for s in ("posture1", "posture2", "pose3", "posture4", "posture5")
        ]
    )
    w, yp = tables["posture_width_px"][ps], tables["posture_label"][ps]
    knn = KNeighborsClassifier(9).fit(w[:, None], yp)
    r = det.score_features(np.full((len(w), 3), np.nan), np.full(len(w), np.nan), w)
    agree = np.mean(r["posture"] == knn.predict_proba(w[:, None])[:, 1])
    assert agree > 0.995  # the rest: sklearn's arbitrary order among equidistant neighbours


def _thesis():
    from hri_intent import IntentConfig

    return IntentConfig.thesis()


def test_report_is_json_serialisable(trained):
    json.dumps(trained[1])


def test_gesture_models_reproduce_the_thesis_selection(trained):
    path, r = trained
    assert r["segments"]["chosen"] == {"model": "knn", "k": 2}
    assert r["segments"]["cv_accuracy"] == pytest.approx(0.873, abs=0.002)
    assert r["hmm"]["cv_accuracy"] > 0.95
    geo = r["segments"]["geometric"]
    assert geo["cv_accuracy"] > 0.95 and 0.8 < geo["cv_accuracy_leave_one_recording_out"] <= geo["cv_accuracy"]
    assert r["hmm"]["n_states"] == 11
    assert r["hmm"]["sources"]["pray"] == "pray_gesture/pray_sequences.csv"
    g = load_bundle(path)["gestures"]
    assert set(g["hmm"]) == {"handshake_right", "handshake_left", "wave_right", "wave_left", "bow", "pray", "none"}
    assert g["segment_classifier"]["published"].n_features == 5 and g["segment_classifier"]["geometric"].n_features == 5


def test_end_symbol_fixes_the_prefix_problem(trained):
    # A lone "raise right arm" is a handshake, not the start of a wave.
    from hri_intent.training.gestures import with_end

    g = load_bundle(trained[0])["gestures"]
    scores = {n: h.score(np.asarray(with_end([1]))) for n, h in g["hmm"].items()}
    assert max(scores, key=scores.get) == "handshake_right"
    scores = {n: h.score(np.asarray(with_end([1, 4, 5, 4, 0]))) for n, h in g["hmm"].items()}
    assert max(scores, key=scores.get) == "wave_right"
    scores = {n: h.score(np.asarray(with_end([9, 10]))) for n, h in g["hmm"].items()}
    assert max(scores, key=scores.get) == "bow"
