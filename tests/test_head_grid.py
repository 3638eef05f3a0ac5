"""The head-pose classifier read from its table (SvcGrid): against the exact kernel sum of the same
model (itself tested against scikit-learn in test_classifiers), on the thesis recordings and on
head angles anywhere."""

from __future__ import annotations

import json
import threading

import numpy as np
import pytest

from hri_intent import ConfigError, IntentConfig, PotentialIntentDetector, _core, load_bundle
from hri_intent.config import HeadPoseConfig
from hri_intent.io.feature_tables import bundled_feature_tables_path, load_feature_tables


def detector(step: float) -> PotentialIntentDetector:
    return PotentialIntentDetector(config=IntentConfig(head_pose=HeadPoseConfig(grid_step_rad=step)))


def head_scores(det: PotentialIntentDetector, angles: np.ndarray) -> np.ndarray:
    nan = np.full(len(angles), np.nan)
    return det.score_features(angles, nan, nan)["head"]


@pytest.fixture(scope="module")
def exact():
    return detector(0.0)


@pytest.fixture(scope="module")
def support_vectors():
    with open(load_bundle()["path"]) as f:
        raw = json.load(f)
    return np.asarray(raw["models"]["head_pose"]["face_direction"]["classifier"]["support_vectors"])


def test_default_reads_the_table_and_the_thesis_mode_sums_exactly():
    assert PotentialIntentDetector().model.head_grid_step_rad == _core.HEAD_GRID_STEP_RAD
    assert PotentialIntentDetector(config=IntentConfig.thesis()).model.head_grid_step_rad == 0.0


def test_table_within_its_bound_everywhere(exact, support_vectors):
    rng = np.random.default_rng(7)
    lo, hi = support_vectors.min(0), support_vectors.max(0)
    angles = np.concatenate(
        [
            rng.uniform(lo - 1.0, hi + 1.0, (30000, 3)),  # the support vectors' box and its surroundings
            support_vectors + rng.normal(0, 0.03, support_vectors.shape),  # where the decision function bends most
            rng.uniform(-np.pi, np.pi, (3000, 3)),  # any head angles: outside the table the intercept
        ]
    )
    grid = detector(_core.HEAD_GRID_STEP_RAD)
    err = np.abs(head_scores(grid, angles) - head_scores(exact, angles))
    assert err.max() <= _core.HEAD_GRID_MAX_ERROR, err.max()
    assert err.max() > 1e-9  # it is an interpolation, not the exact sum by accident
    computed, total = grid.model.head_grid_nodes
    assert 0 < computed < total


def test_a_coarser_table_is_worse(exact, support_vectors):
    rng = np.random.default_rng(8)
    angles = support_vectors[::7] + rng.normal(0, 0.03, support_vectors[::7].shape)
    fine = np.abs(head_scores(detector(0.05), angles) - head_scores(exact, angles)).max()
    coarse = np.abs(head_scores(detector(0.2), angles) - head_scores(exact, angles)).max()
    assert coarse > 10 * fine  # the error falls as the fourth power of the step


def test_no_decision_on_the_thesis_recordings_changes(exact):
    tables = load_feature_tables(bundled_feature_tables_path())
    angles = np.asarray(_core.face_direction_angles_from_thesis(tables["head_angles"]))
    grid = detector(_core.HEAD_GRID_STEP_RAD)
    a, b = head_scores(exact, angles), head_scores(grid, angles)
    assert np.abs(a - b).max() <= _core.HEAD_GRID_MAX_ERROR
    assert ((a >= 0.5) == (b >= 0.5)).all()
    # fused with the thesis's gaze and posture samples: the same potential intent for every pairing
    rng = np.random.default_rng(0)
    n = len(angles)
    gaze = rng.choice(tables["gaze_distance_m"], n)
    posture = rng.choice(tables["posture_ratio"], n)
    fa, fb = exact.score_features(angles, gaze, posture), grid.score_features(angles, gaze, posture)
    assert np.array_equal(fa["potential_intent"], fb["potential_intent"])
    assert np.nanmax(np.abs(fa["fused"] - fb["fused"])) <= _core.HEAD_GRID_MAX_ERROR  # the head weighs <= 1


def test_scores_from_many_threads_equal_one_thread(support_vectors):
    rng = np.random.default_rng(3)
    angles = support_vectors[::3] + rng.normal(0, 0.05, support_vectors[::3].shape)
    want = head_scores(detector(_core.HEAD_GRID_STEP_RAD), angles)
    shared = detector(_core.HEAD_GRID_STEP_RAD)  # an empty table filled by four threads at once
    got = [None] * 4

    def work(i):
        got[i] = head_scores(shared, angles)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for g in got:
        assert np.array_equal(g, want)


def test_missing_angles_stay_unmeasured():
    s = head_scores(detector(_core.HEAD_GRID_STEP_RAD), np.array([[np.nan, 0.0, 0.0], [0.0, np.inf, 0.0]]))
    assert np.isnan(s).all()


@pytest.mark.parametrize("step", [-0.05, 0.001, 1.0, float("nan"), "0.05", True])
def test_bad_step_is_one_config_error(step):
    with pytest.raises(ConfigError, match="intent.head_pose.grid_step_rad"):
        IntentConfig(head_pose=HeadPoseConfig(grid_step_rad=step)).validate()
