"""The five segment angles on hand-built joint trajectories."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import _core

R, L, T = _core.PART_RIGHT_ARM, _core.PART_LEFT_ARM, _core.PART_TRUNK


def body(r_wrist=(270, 330), r_elbow=(270, 265), l_wrist=(370, 330), l_elbow=(370, 265), nose=(320, 130)):
    """Upright frontal body in pixels (x right, y down): shoulders at y = 200."""
    j = np.zeros((25, 3))
    pts = {
        0: nose,
        1: (320, 200),
        2: (270, 200),
        3: r_elbow,
        4: r_wrist,
        5: (370, 200),
        6: l_elbow,
        7: l_wrist,
        8: (320, 350),
    }
    for i, p in pts.items():
        j[i] = (*p, 0.9)
    return j


@pytest.mark.parametrize("conv", ["published", "geometric"])
def test_raise_the_right_arm_sideways_to_horizontal(conv):
    # wrist from hanging below the shoulder (elevation +90 deg) to level with it (0 deg)
    begin = body(r_wrist=(269, 330))
    end = body(r_wrist=(140, 200), r_elbow=(205, 200))
    th1, th2, ph1, ph2, lam = _core.segment_angles(begin, end, R, conv)
    assert th1 == pytest.approx(-np.degrees(np.arctan(130 / 1)), abs=0.01)
    assert th2 == 0 and ph2 == 0 and lam == 0
    # the forearm turns from down (90 deg) to pointing left (180 deg)
    if conv == "geometric":
        assert ph1 == pytest.approx(180 - np.degrees(np.arctan2(65, -1)), abs=1e-9)


def test_raise_the_left_arm_is_the_mirror():
    begin = body(l_wrist=(371, 330))
    end = body(l_wrist=(500, 200), l_elbow=(435, 200))
    th1, th2, *_ = _core.segment_angles(begin, end, L, "geometric")
    assert th1 == 0
    assert th2 == pytest.approx(-np.degrees(np.arctan(130 / 1)), abs=0.01)


def test_swing_the_right_forearm():
    # arm raised, elbow at shoulder height; the forearm swings from vertical (up) to 45 deg right
    up = body(r_elbow=(200, 200), r_wrist=(200, 130))
    right = body(r_elbow=(200, 200), r_wrist=(200 + 70 / np.sqrt(2), 200 - 70 / np.sqrt(2)))
    _, _, ph1, _, _ = _core.segment_angles(up, right, R, "geometric")
    assert ph1 == pytest.approx(-45.0, abs=1e-9)  # atan2(|y|, x): 90 deg -> 45 deg
    _, _, back, _, _ = _core.segment_angles(right, up, R, "geometric")
    assert back == pytest.approx(45.0, abs=1e-9)


def test_published_phi_begin_quirk():
    # published: the begin point's x is its normalised y and its y stays unnormalised,
    # so the begin angle is atan2(|y|, y / |q|) whatever x is.
    b, e = np.array([30.0, -40.0]), np.array([1.0, 0.0])
    up = body(r_elbow=(200, 200), r_wrist=(200 + b[0], 200 + b[1]))
    flat = body(r_elbow=(200, 200), r_wrist=(200 + e[0] * 70, 200))
    _, _, ph1, _, _ = _core.segment_angles(up, flat, R, "published")
    expect = np.degrees(np.arctan2(0.0, 1.0) - np.arctan2(40.0, -40.0 / 50.0))
    assert ph1 == pytest.approx(round(expect, 2), abs=1e-9)


# Geometric lambda measures the head over a virtual hip 1.4 shoulder widths
# (here 100 px) below the shoulders (y = 200): at y = 340.
HIP_Y = 200 + 1.4 * 100


def test_bend_the_trunk():
    # nose 220 px above the (virtual) hip when upright; bowing foreshortens it to 110 px: lambda = 60 deg.
    upright = body(nose=(320, HIP_Y - 220))
    bent = body(nose=(320, HIP_Y - 110))
    *_, lam_down = _core.segment_angles(upright, bent, T, "geometric")
    *_, lam_up = _core.segment_angles(bent, upright, T, "geometric")
    assert lam_down == pytest.approx(60.0, abs=1e-9)
    assert lam_up == pytest.approx(-60.0, abs=1e-9)
    # past the hip (eq. 3.40): nose 110 px below the hip -> 180 - 60 deg
    *_, lam_past = _core.segment_angles(upright, body(nose=(320, HIP_Y + 110)), T, "geometric")
    assert lam_past == pytest.approx(120.0, abs=1e-9)


def test_the_trunk_without_the_hips():
    # A person at 1 m: the hips are out of view. Geometric lambda needs only
    # the head and the shoulders (the eyes stand in for a missing nose);
    # published lambda needs the mid-hip.
    upright, bent = body(nose=(320, HIP_Y - 220)), body(nose=(320, HIP_Y - 110))
    ref = _core.segment_angles(upright, bent, T, "geometric")[4]
    for f in (upright, bent):
        f[8] = 0
    assert _core.segment_angles(upright, bent, T, "geometric")[4] == pytest.approx(ref, abs=1e-12)
    assert _core.segment_angles(upright, bent, T, "published")[4] == 0.0
    for f in (upright, bent):  # no nose: the eyes' midpoint, 20 px above it
        f[15], f[16] = (f[0, 0] - 15, f[0, 1] - 20, 0.9), (f[0, 0] + 15, f[0, 1] - 20, 0.9)
        f[0] = 0
    expect = np.degrees(np.arccos(130 / 240))  # eyes 240 px over the hip, then 130 px
    assert _core.segment_angles(upright, bent, T, "geometric")[4] == pytest.approx(expect, abs=1e-9)


def test_missing_joints_give_zero_angles():
    begin, end = body(), body(r_wrist=(140, 200))
    end[4] = 0
    assert _core.segment_angles(begin, end, R | L | T, "geometric")[0] == 0.0
