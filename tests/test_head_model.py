"""The default head-pose model: its selection (grouped CV on log loss), the
reliability table against scikit-learn's, and the shipped model on faces at
known angles."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import _core
from hri_intent.detector import PotentialIntentDetector
from hri_intent.observations import FaceObservation, PersonObservation

pytest.importorskip("sklearn")

from hri_intent.training.head_model import reliability_table, rotation_augment, select_head_model  # noqa: E402


def test_rotation_augment_turns_yaw_and_pitch_and_keeps_roll():
    X = np.array([[0.2, 0.1, 0.05]])
    Xa, ya = rotation_augment(X, np.array([1]))
    assert Xa.shape == (4, 3) and list(ya) == [1, 1, 1, 1]
    assert np.allclose(Xa[:, :2], [[0.2, 0.1], [-0.1, 0.2], [-0.2, -0.1], [0.1, -0.2]])
    assert np.allclose(Xa[:, 2], 0.05)
    assert np.allclose(np.hypot(Xa[:, 0], Xa[:, 1]), np.hypot(0.2, 0.1))  # the angle off the camera line is kept


def test_reliability_table_matches_sklearn_calibration_curve():
    from sklearn.calibration import calibration_curve

    rng = np.random.default_rng(3)
    p = rng.uniform(size=500)
    y = (rng.uniform(size=500) < p).astype(int)
    ours = reliability_table(p, y, bins=10)
    true, pred = calibration_curve(y, p, n_bins=10, strategy="uniform")
    assert np.allclose([b["observed"] for b in ours], true) and np.allclose([b["mean_predicted"] for b in ours], pred)
    assert sum(b["n"] for b in ours) == 500


def test_selection_picks_the_lowest_out_of_fold_log_loss():
    rng = np.random.default_rng(0)
    X = np.c_[rng.normal(0, 0.5, 300), rng.normal(0, 0.5, 300), rng.normal(0, 0.05, 300)]
    y = (np.hypot(X[:, 0], X[:, 1]) < 0.35).astype(int)
    r = select_head_model(X, y)
    best = min(r["table"], key=lambda row: row["log_loss"])
    assert r["log_loss"] == best["log_loss"] and r["chosen"]["model"] == best["model"]
    assert sum(b["n"] for b in r["reliability"]) == 300 and r["cv_accuracy"] > 0.85


def _face(yaw_deg: float, pitch_deg: float) -> FaceObservation:
    p = np.array([0.05, -0.02, 1.2])
    R = (
        np.asarray(_core.look_at_alignment(p))
        @ np.asarray(_core.rot_y(np.radians(yaw_deg)))
        @ np.asarray(_core.rot_x(np.radians(pitch_deg)))
    )
    return FaceObservation(p, R)


@pytest.mark.parametrize("yaw, pitch", [(0, 0), (15, 0), (-15, 0), (0, 15), (0, -15), (8, 8), (-8, 8)])
def test_shipped_head_model_scores_a_face_within_15_degrees_as_facing(yaw, pitch):
    det = PotentialIntentDetector()
    face = _face(yaw, pitch)
    a = np.degrees(_core.face_direction_angles(face.head_position_m, face.head_rotation))
    assert np.hypot(a[0], a[1]) == pytest.approx(np.hypot(yaw, pitch), abs=0.5)  # the angle we meant
    assert det.score([PersonObservation(face=face)])[0].head >= 0.8


@pytest.mark.parametrize("yaw, pitch", [(60, 0), (-60, 0), (0, 50), (0, -50), (90, 0)])
def test_shipped_head_model_scores_a_turned_face_as_not_facing(yaw, pitch):
    assert PotentialIntentDetector().score([PersonObservation(face=_face(yaw, pitch))])[0].head < 0.2
