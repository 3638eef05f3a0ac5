"""Rotations and Euler extraction against scipy.spatial.transform."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hri_intent import _core

from .conftest import random_rotations

ANGLES = np.linspace(-3.0, 3.0, 13)


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_elementary_rotations_match_scipy(axis):
    fn = getattr(_core, f"rot_{axis}")
    for a in ANGLES:
        np.testing.assert_allclose(fn(a), Rotation.from_euler(axis, a).as_matrix(), atol=1e-15)


def test_axis_angle_round_trip_against_scipy():
    rng = np.random.default_rng(1)
    vecs = rng.normal(size=(200, 3))
    vecs *= (rng.uniform(0, np.pi, 200) / np.linalg.norm(vecs, axis=1))[:, None]
    vecs = np.vstack([vecs, [[0, 0, 0], [np.pi, 0, 0], [0, 0, -np.pi], [1e-12, 0, 0]]])
    for v in vecs:
        R = _core.axis_angle_to_matrix(v)
        np.testing.assert_allclose(R, Rotation.from_rotvec(v).as_matrix(), atol=1e-12)
        back = _core.matrix_to_axis_angle(R)
        # axis-angle is unique up to the sign at angle pi: compare matrices then.
        np.testing.assert_allclose(_core.axis_angle_to_matrix(back), R, atol=1e-12)
        if np.linalg.norm(v) < np.pi - 1e-6:
            np.testing.assert_allclose(back, Rotation.from_matrix(R).as_rotvec(), atol=1e-9)


def test_quaternion_to_matrix_against_scipy_and_normalises():
    for R in random_rotations(100, seed=2):
        q = Rotation.from_matrix(R).as_quat()  # scipy: (x, y, z, w)
        np.testing.assert_allclose(_core.quaternion_to_matrix(q), R, atol=1e-12)
        np.testing.assert_allclose(_core.quaternion_to_matrix(3.5 * q), R, atol=1e-12)


def test_thesis_euler_extraction_is_scipy_ZYX():
    for R in random_rotations(300, seed=3):
        z, y, x = Rotation.from_matrix(R).as_euler("ZYX")
        np.testing.assert_allclose(_core.euler_from_matrix_thesis(R), [x, y, z], atol=1e-9)


def test_thesis_euler_gimbal_lock_branch():
    R = _core.rot_y(np.pi / 2) @ _core.rot_x(0.3)
    x, y, z = _core.euler_from_matrix_thesis(R)
    assert z == 0.0 and y == pytest.approx(np.pi / 2)
    np.testing.assert_allclose(_core.rot_z(z) @ _core.rot_y(y) @ _core.rot_x(x), R, atol=1e-9)


def test_openface_rotation_is_XYZ_and_inverts():
    rng = np.random.default_rng(4)
    for rx, ry, rz in rng.uniform(-1.4, 1.4, size=(100, 3)):
        R = _core.openface_rotation(rx, ry, rz)
        np.testing.assert_allclose(R, Rotation.from_euler("XYZ", [rx, ry, rz]).as_matrix(), atol=1e-12)
        np.testing.assert_allclose(_core.openface_angles_from_rotation(R), [rx, ry, rz], atol=1e-9)


def test_openface_to_thesis_orientation_matches_ros_wrapper_convention():
    # DESIGN.md: Rh = Ry(pi) * from_euler('ZYX', [-Rz, Ry, -Rx]).
    rng = np.random.default_rng(5)
    for rx, ry, rz in rng.uniform(-1, 1, size=(50, 3)):
        expected = Rotation.from_euler("y", np.pi).as_matrix() @ Rotation.from_euler("ZYX", [-rz, ry, -rx]).as_matrix()
        np.testing.assert_allclose(_core.openface_to_thesis_orientation(rx, ry, rz), expected, atol=1e-12)


def test_thesis_alignment_published_formulas():
    p = np.array([0.3, -0.2, 1.1])
    pan, tilt, Rp, Rt = _core.thesis_alignment(p)
    assert pan == pytest.approx(np.arctan(0.3 / 1.1))
    assert tilt == pytest.approx(np.arctan(-0.2 / (1.1 / np.cos(pan))))
    np.testing.assert_allclose(Rp, Rotation.from_euler("y", pan).as_matrix(), atol=1e-15)
    np.testing.assert_allclose(Rt, Rotation.from_euler("x", tilt).as_matrix(), atol=1e-15)


def test_look_at_alignment_points_z_at_the_head():
    rng = np.random.default_rng(6)
    for _ in range(50):
        p = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0.2, 4)])
        Ra = _core.look_at_alignment(p)
        np.testing.assert_allclose(Ra @ [0, 0, 1], p / np.linalg.norm(p), atol=1e-12)
        np.testing.assert_allclose(Ra.T @ Ra, np.eye(3), atol=1e-12)
        assert (Ra @ [1, 0, 0])[1] == pytest.approx(0.0, abs=1e-12)  # no roll: x axis stays horizontal


@pytest.mark.parametrize("bad", [[0, 0, 0], [np.nan, 0, 1], [np.inf, 0, 0]])
def test_bad_rotation_inputs_raise_value_error(bad):
    with pytest.raises(ValueError):
        _core.quaternion_to_matrix(np.array([*bad, 0.0]) if bad != [0, 0, 0] else np.zeros(4))
    with pytest.raises(ValueError):
        _core.look_at_alignment(np.array(bad, float))


def test_non_rotation_and_wrong_shapes_raise():
    with pytest.raises(ValueError, match="not a rotation"):
        _core.matrix_to_axis_angle(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match="3x3"):
        _core.matrix_to_axis_angle(np.eye(4))
    with pytest.raises(ValueError, match="3-vector"):
        _core.axis_angle_to_matrix(np.zeros(2))
    with pytest.raises(ValueError, match="z > 0"):
        _core.thesis_alignment(np.array([0.0, 0.0, -1.0]))
