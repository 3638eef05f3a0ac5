"""Posture features on hand-built skeletons and on the thesis recordings."""

from __future__ import annotations

import csv
import gzip

import numpy as np
import pytest

from hri_intent import _core, read_thesis_recording


def skeleton(scale=1.0, turn=0.0, dx=0.0):
    """Upright body: shoulders 100 px apart (times cos(turn)), torso 150 px."""
    j = np.zeros((25, 3))
    half = 50 * np.cos(turn)
    pts = {1: (320, 200), 2: (320 - half, 200), 5: (320 + half, 200), 8: (320, 350), 9: (300, 350), 12: (340, 350)}
    for i, (x, y) in pts.items():
        j[i] = ((x - 320) * scale + 320 + dx, (y - 200) * scale + 200, 0.9)
    return j


def test_shoulder_width_px_hand_built():
    assert _core.shoulder_width_px(skeleton()) == pytest.approx(100.0)
    assert _core.shoulder_width_px(skeleton(turn=np.pi / 3)) == pytest.approx(50.0)


def test_ratio_is_independent_of_distance_and_image_size():
    base = _core.shoulder_width_ratio(skeleton())
    assert base == pytest.approx(100 / 150)
    for s in (0.3, 0.5, 2.0, 3.0):
        assert _core.shoulder_width_ratio(skeleton(scale=s, dx=40)) == pytest.approx(base, rel=1e-12)
        assert _core.shoulder_width_px(skeleton(scale=s)) == pytest.approx(100 * s)
    assert _core.shoulder_width_ratio(skeleton(turn=1.0)) == pytest.approx(base * np.cos(1.0))


def test_missing_joints_give_nan_and_fallbacks():
    j = skeleton()
    j[2] = 0
    assert np.isnan(_core.shoulder_width_px(j)) and np.isnan(_core.shoulder_width_ratio(j))
    j = skeleton()
    j[8] = 0  # MidHip missing -> hips midpoint
    assert _core.shoulder_width_ratio(j) == pytest.approx(100 / 150)
    j[9] = 0
    assert np.isnan(_core.shoulder_width_ratio(j))
    j = skeleton()
    j[2, 0] = np.nan
    assert np.isnan(_core.shoulder_width_px(j))
    j = skeleton()
    j[5, 2] = 0.05
    assert np.isnan(_core.shoulder_width_px(j, min_confidence=0.1))


def test_batch_and_shape_errors():
    batch = np.stack([skeleton(), skeleton(turn=1.2)])
    np.testing.assert_allclose(_core.shoulder_width_px(batch), [100, 100 * np.cos(1.2)])
    with pytest.raises(ValueError, match="25, 3"):
        _core.shoulder_width_px(np.zeros((18, 3)))


def test_thesis_feature_matches_the_published_rule(thesis_dir):
    # Published rule: |x(col 15) - x(col 6)| on frames where neither x is 0.
    path = thesis_dir / "pose" / "posture1.csv.gz"
    with gzip.open(path, "rt", newline="") as f:
        rows = list(csv.reader(f))
    h = rows[0]
    i2, i5 = h.index("people/pose_keypoints_2d/6"), h.index("people/pose_keypoints_2d/15")
    ref = [abs(float(r[i5]) - float(r[i2])) for r in rows[1:] if float(r[i2]) != 0 and float(r[i5]) != 0]
    w = np.asarray(_core.shoulder_width_px(read_thesis_recording(path).joints))
    np.testing.assert_allclose(w[np.isfinite(w)], ref, rtol=0, atol=1e-9)
