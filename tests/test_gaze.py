"""Gaze point geometry on hand-computed cases and the thesis score mapping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_intent import _core


def test_looking_at_the_camera_from_anywhere_hits_the_centre():
    for p in [(0, 0, 1.0), (0.5, -0.2, 1.5), (-1, 1, 3)]:
        p = np.array(p, float)
        x, y, d, hits = _core.gaze_point(p, -p)
        assert hits and d == pytest.approx(0, abs=1e-12)


def test_on_axis_head_hand_computed():
    # Head 1 m in front; looking 0.3 m to the right of the camera along x and 0.4 m down:
    # direction (0.3, 0.4, -1) reaches z = 0 at (0.3, 0.4); d = 0.5 m.
    x, y, d, hits = _core.gaze_point(np.array([0, 0, 1.0]), np.array([0.3, 0.4, -1.0]))
    assert hits
    assert (x, y, d) == pytest.approx((0.3, 0.4, 0.5), abs=1e-12)
    # Same angles from 2 m: twice the offset.
    x, y, d, _ = _core.gaze_point(np.array([0, 0, 2.0]), np.array([0.3, 0.4, -1.0]))
    assert d == pytest.approx(1.0, abs=1e-12)


def test_off_axis_head_uses_the_plane_facing_the_person():
    # Head at bearing 45 deg, 2**0.5 m away; gaze turned 10 deg from the camera line
    # about the vertical: the point is r * tan(10 deg) to the side.
    p = np.array([1.0, 0.0, 1.0])
    r = np.linalg.norm(p)
    to_cam = -p / r
    a = np.deg2rad(10)
    g = _core.rot_y(a) @ to_cam
    x, y, d, hits = _core.gaze_point(p, g)
    assert hits and d == pytest.approx(r * np.tan(a), rel=1e-12) and y == pytest.approx(0, abs=1e-12)


def test_looking_away_never_hits():
    x, y, d, hits = _core.gaze_point(np.array([0, 0, 1.0]), np.array([0, 0, 1.0]))
    assert not hits and d == np.inf
    assert _core.gaze_score(np.array([d]), 0.37)[0] == 0.0


def test_score_mapping_published_formula():
    d = np.array([0.0, 0.1, 0.37, 0.5, 0.9, 1.0, 3.0])
    t = 0.37
    ref = []
    for v in np.clip(d, 0, 1):
        ref.append(0.5 + 0.5 * abs(v - t) / t if v <= t else 0.5 - (0.5 - 0.5 * (1 - v) / 0.63))
    np.testing.assert_allclose(_core.gaze_score(d, t), ref, atol=1e-12)
    assert _core.gaze_score(np.array([np.nan]), t)[0] != _core.gaze_score(np.array([np.nan]), t)[0]  # NaN stays NaN
    with pytest.raises(ValueError):
        _core.gaze_score(d, 1.5)


def test_line_of_sight_uses_eyes_only_near():
    from hri_intent import (
        FaceObservation,
        IntentConfig,
        PersonObservation,
        PotentialIntentDetector,
    )

    det = PotentialIntentDetector(config=IntentConfig())  # use_eye_gaze within 1 m
    assert det.config.gaze.plane_max_distance_m == 1.5
    eyes_at_cam = np.array([0.0, 0.0, -1.0])
    turned = _core.rot_y(0.6)  # face turned away, eyes looking at the camera
    near = FaceObservation(np.array([0, 0, 0.8]), turned, eyes_at_cam, eyes_at_cam)
    far = FaceObservation(np.array([0, 0, 2.0]), turned, eyes_at_cam, eyes_at_cam)
    r_near, r_far = det.score([PersonObservation(face=near), PersonObservation(face=far)])
    assert r_near.gaze_distance_m == pytest.approx(0, abs=1e-12)
    # the face direction from 2 m, measured as from the plane distance limit (1.5 m)
    assert r_far.gaze_distance_m == pytest.approx(1.5 * np.tan(0.6), rel=1e-9)
    thesis = PotentialIntentDetector(config=IntentConfig.thesis())  # face direction only
    (r,) = thesis.score([PersonObservation(face=near)])
    assert r.gaze_distance_m == pytest.approx(0.8 * np.tan(0.6), rel=1e-9)


def test_bad_gaze_input():
    with pytest.raises(ValueError, match="non-zero"):
        _core.gaze_point(np.array([0, 0, 1.0]), np.zeros(3))
    with pytest.raises(ValueError, match="z > 0"):
        _core.gaze_point(np.array([0, 0, 0.0]), np.array([0, 0, -1.0]))
    with pytest.raises(ValueError, match="finite"):
        _core.gaze_point(np.array([0, 0, 1.0]), np.array([np.nan, 0, -1.0]))


@pytest.mark.parametrize("cap_m", [math.inf, 1.5])
def test_a_far_head_is_measured_as_if_at_the_plane_distance_limit(cap_m):
    from hri_intent import FaceObservation, IntentConfig, PersonObservation, PotentialIntentDetector
    from hri_intent.config import GazeConfig

    det = PotentialIntentDetector(config=IntentConfig(gaze=GazeConfig(plane_max_distance_m=cap_m)))
    turn = math.radians(8)  # the face turned 8 degrees off the line to the camera, seen head-on and off-axis
    for p in ([0, 0, 1.0], [0, 0, 3.0], [0.9, -0.3, 5.5]):
        p = np.array(p)
        # the head rotated so that its forward axis (-R[:, 2], OpenFace) makes `turn` with the line to the camera
        rot = _core.look_at_alignment(p) @ _core.rot_y(turn)
        face = FaceObservation(head_position_m=p, head_rotation=rot)
        r = det.score([PersonObservation(face=face)])[0]
        assert r.gaze_distance_m == pytest.approx(min(np.linalg.norm(p), cap_m) * math.tan(turn), rel=1e-9)


def test_the_plane_distance_limit_is_positive():
    from hri_intent import ConfigError, IntentConfig
    from hri_intent.config import GazeConfig

    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(ConfigError, match="intent.gaze.plane_max_distance_m"):
            IntentConfig(gaze=GazeConfig(plane_max_distance_m=bad)).validate()
