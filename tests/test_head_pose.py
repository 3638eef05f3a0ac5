"""Head-pose features on synthetic geometry (camera frame, metres, radians)."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import _core


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def facing_camera(p):
    """OpenFace-convention head rotation whose face points at the camera centre."""
    return _core.look_at_alignment(np.asarray(p, float))


FRONTAL_THESIS = np.array([np.pi, 0.0, np.pi])
POSITIONS = [(0, 0, 1.0), (0.4, 0, 1.2), (-0.3, 0.25, 0.9), (0.2, -0.4, 2.5), (-1.0, 0.5, 1.5)]


def test_frontal_on_axis_both_alignments():
    for al in (_core.Alignment.published, _core.Alignment.look_at):
        a = _core.thesis_head_angles(np.array([0, 0, 1.0]), np.eye(3), al)
        np.testing.assert_allclose(wrap(a - FRONTAL_THESIS), 0, atol=1e-12)
    np.testing.assert_allclose(_core.face_direction_angles(np.array([0, 0, 1.0]), np.eye(3)), 0, atol=1e-12)


@pytest.mark.parametrize("p", POSITIONS)
def test_facing_the_camera_from_anywhere_is_frontal(p):
    p = np.array(p, float)
    R = facing_camera(p)
    np.testing.assert_allclose(
        wrap(_core.thesis_head_angles(p, R, _core.Alignment.look_at) - FRONTAL_THESIS), 0, atol=1e-9
    )
    np.testing.assert_allclose(_core.face_direction_angles(p, R), 0, atol=1e-9)


def test_published_alignment_doubles_the_bearing_off_axis():
    # The published code forms Rp*Rt*Rh, which adds the bearing instead of
    # cancelling it: a head at pan angle b facing the camera reads y = -2b.
    b = 0.3
    p = np.array([np.tan(b), 0.0, 1.0])
    a = _core.thesis_head_angles(p, facing_camera(p), _core.Alignment.published)
    assert wrap(a[0] - np.pi) == pytest.approx(0, abs=1e-9)
    assert a[1] == pytest.approx(-2 * b, abs=1e-9)


@pytest.mark.parametrize("p", POSITIONS)
@pytest.mark.parametrize("psi", [-0.8, -0.2, 0.1, 0.5, 1.2])
def test_yaw_turn_changes_features_by_that_yaw(p, psi):
    p = np.array(p, float)
    Ra = facing_camera(p)
    R = Ra @ _core.rot_y(psi)  # turn the head about its own vertical axis by psi
    np.testing.assert_allclose(_core.face_direction_angles(p, R), [psi, 0, 0], atol=1e-9)
    t = _core.thesis_head_angles(p, R, _core.Alignment.look_at)
    np.testing.assert_allclose(wrap(t - [np.pi, -psi, np.pi]), 0, atol=1e-9)


@pytest.mark.parametrize("theta", [-0.6, -0.1, 0.3, 0.9])
def test_pitch_turn(theta):
    p = np.array([0.1, -0.2, 1.3])
    R = facing_camera(p) @ _core.rot_x(theta)
    np.testing.assert_allclose(_core.face_direction_angles(p, R), [0, theta, 0], atol=1e-9)
    # and a roll on top
    np.testing.assert_allclose(_core.face_direction_angles(p, R @ _core.rot_z(0.4)), [0, theta, 0.4], atol=1e-9)


def test_openface_row_matches_rotation_form():
    rng = np.random.default_rng(7)
    T = np.c_[rng.uniform(-300, 300, 40), rng.uniform(-200, 200, 40), rng.uniform(500, 2500, 40)]
    Rr = rng.uniform(-0.5, 0.5, (40, 3))
    for al in (_core.Alignment.published, _core.Alignment.look_at):
        batch = _core.thesis_head_angles_openface(T, Rr, al)
        for i in range(40):
            single = _core.thesis_head_angles(T[i] / 1000, _core.openface_rotation(*Rr[i]), al)
            np.testing.assert_allclose(wrap(batch[i] - single), 0, atol=1e-9)


def test_published_chain_on_an_openface_row_by_hand():
    from scipy.spatial.transform import Rotation

    T, Rr = np.array([120.0, -80.0, 950.0]), np.array([0.2, -0.3, 0.1])
    p = T / 1000
    pan = np.arctan(p[0] / p[2])
    tilt = np.arctan(p[1] / (p[2] / np.cos(pan)))
    Rh = Rotation.from_euler("y", np.pi).as_matrix() @ Rotation.from_euler("ZYX", [-Rr[2], Rr[1], -Rr[0]]).as_matrix()
    M = Rotation.from_euler("y", pan).as_matrix() @ Rotation.from_euler("x", tilt).as_matrix() @ Rh
    z, y, x = Rotation.from_matrix(M).as_euler("ZYX")
    np.testing.assert_allclose(
        wrap(_core.thesis_head_angles_openface(T, Rr, _core.Alignment.published) - [x, y, z]), 0, atol=1e-12
    )


def test_face_direction_from_thesis_features_inverts_the_wrapper():
    np.testing.assert_allclose(_core.face_direction_angles_from_thesis(FRONTAL_THESIS), 0, atol=1e-12)
    rng = np.random.default_rng(8)
    on_axis = np.array([0, 0, 1.0])
    for r in rng.uniform(-0.8, 0.8, (50, 3)):
        thesis = _core.thesis_head_angles_openface(on_axis * 1000, r, _core.Alignment.published)
        direct = _core.face_direction_angles(on_axis, _core.openface_rotation(*r))
        np.testing.assert_allclose(_core.face_direction_angles_from_thesis(thesis), direct, atol=1e-9)


def test_thesis_session_frontal_class_is_near_zero_in_wrap_safe_form(tables):
    sel = tables["head_session"] == "fit_headpose15"
    fd = np.asarray(_core.face_direction_angles_from_thesis(tables["head_angles"][sel]))
    looking = tables["head_label"][sel] == 1
    assert np.abs(np.median(fd[looking], axis=0)).max() < 0.15
    assert np.median(np.linalg.norm(fd[~looking], axis=1)) > np.median(np.linalg.norm(fd[looking], axis=1))


def test_bad_head_pose_input():
    with pytest.raises(ValueError, match="rotation"):
        _core.thesis_head_angles(np.array([0, 0, 1.0]), np.ones((3, 3)))
    with pytest.raises(ValueError, match="z > 0"):
        _core.face_direction_angles(np.array([0, 0, -1.0]), np.eye(3))
    with pytest.raises(ValueError, match="rotation"):
        _core.face_direction_angles(np.array([0, 0, 1.0]), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="finite"):
        _core.thesis_head_angles_openface(np.array([np.nan, 0, 900.0]), np.zeros(3))
    with pytest.raises(ValueError, match="same shape"):
        _core.thesis_head_angles_openface(np.zeros((2, 3)), np.zeros(3))
    with pytest.raises(TypeError, match="alignment"):  # an enum (Alignment.published / look_at), not a string
        _core.thesis_head_angles(np.array([0, 0, 1.0]), np.eye(3), "sideways")
