"""The BODY_25 layout (hri_intent.body25): joint numbers, when a joint counts as measured, the shoulder width."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from hri_intent.body25 import HEAD_JOINTS, LEFT_RIGHT, Joint, present, shoulder_width

CORE_HEADER = Path(__file__).resolve().parents[1] / "cpp" / "include" / "hri_intent" / "common.hpp"

# OpenPose's BODY_25 output order, as its documentation (doc/02_output.md, "Pose Output Format (BODY_25)") lists it
OPENPOSE_BODY_25 = ["Nose", "Neck", "RShoulder", "RElbow", "RWrist", "LShoulder", "LElbow", "LWrist", "MidHip", "RHip",
                    "RKnee", "RAnkle", "LHip", "LKnee", "LAnkle", "REye", "LEye", "REar", "LEar", "LBigToe",
                    "LSmallToe", "LHeel", "RBigToe", "RSmallToe", "RHeel"]


def _upper(name: str) -> str:
    """OpenPose's / the core's CamelCase joint name in Python's UPPER_CASE: RShoulder -> R_SHOULDER."""
    return re.sub(r"(?<=[A-Za-z])(?=[A-Z])", "_", name).upper()


def test_joints_are_openposes_body_25_in_order():
    assert [j.name for j in Joint] == [_upper(n) for n in OPENPOSE_BODY_25]
    assert [j.value for j in Joint] == list(range(25))


def test_joint_numbers_and_names_equal_the_cores():
    if not CORE_HEADER.is_file():
        pytest.skip("the C++ sources are not next to the tests")
    text = CORE_HEADER.read_text(encoding="utf-8")
    block = re.search(r"namespace body25 \{(.*?)\}", text, re.S).group(1)
    core = {name: int(v) for name, v in re.findall(r"\bk(\w+) = (\d+)", block)}
    assert core.pop("NumJoints") == len(Joint)
    assert len(core) >= 15
    for name, value in core.items():
        assert Joint[_upper(name)] == value, name


def test_head_joints_and_left_right_pairs():
    assert HEAD_JOINTS == (Joint.NOSE, Joint.R_EYE, Joint.L_EYE, Joint.R_EAR, Joint.L_EAR)
    assert all(r.name == "R_" + l.name[2:] for r, l in LEFT_RIGHT.items() if r.name.startswith("R_"))
    assert all(r.name.startswith("R_") for r in LEFT_RIGHT)
    sided = {j for j in Joint if j.name[:2] in ("R_", "L_")}
    assert set(LEFT_RIGHT) | set(LEFT_RIGHT.values()) == sided and len(LEFT_RIGHT) * 2 == len(sided)


def _skeleton() -> np.ndarray:
    j = np.zeros((25, 3))
    j[Joint.NECK] = (320, 200, 0.9)
    j[Joint.R_SHOULDER] = (300, 200, 0.8)
    j[Joint.L_SHOULDER] = (303, 204, 0.7)  # 3-4-5: 5 px apart
    j[Joint.NOSE] = (np.nan, 150, 0.9)  # a NaN position: measured by position
    j[Joint.R_EYE] = (310, 140, 0.0)  # a position without confidence
    j[Joint.L_EYE] = (0, 0, 0.6)  # a confidence at (0, 0)
    return j


def test_present_by_position_or_by_confidence():
    j = _skeleton()
    assert present(j, Joint.NECK) and present(j, Joint.NECK, min_confidence=0.0)
    assert not present(j, Joint.MID_HIP) and not present(j, Joint.MID_HIP, min_confidence=0.0)  # (0, 0, 0)
    assert present(j, Joint.NOSE)
    assert present(j, Joint.R_EYE) and not present(j, Joint.R_EYE, min_confidence=0.0)
    assert not present(j, Joint.L_EYE) and present(j, Joint.L_EYE, min_confidence=0.0)
    assert present(j, Joint.R_SHOULDER, min_confidence=0.75) and not present(j, Joint.L_SHOULDER, min_confidence=0.75)
    assert isinstance(present(j, Joint.NECK), bool)


def test_present_on_every_joint_and_on_sequences():
    j = _skeleton()
    seq = np.stack([j, np.zeros((25, 3)), j])
    for conf in (None, 0.0):
        each = [present(j, k, conf) for k in Joint]
        np.testing.assert_array_equal(present(j, min_confidence=conf), each)
        np.testing.assert_array_equal(present(seq, min_confidence=conf), [each, [False] * 25, each])
        np.testing.assert_array_equal(present(seq, Joint.L_EYE, conf), [each[Joint.L_EYE], False, each[Joint.L_EYE]])
    assert present(seq).shape == (3, 25) and present(seq, Joint.NECK).shape == (3,)


def test_shoulder_width():
    j = _skeleton()
    assert shoulder_width(j) == 5.0
    assert shoulder_width(j, min_confidence=0.75) != shoulder_width(j, min_confidence=0.75)  # NaN: the left one at 0.7
    assert shoulder_width(j, min_confidence=0.75, missing=0.0) == 0.0
    j[Joint.L_SHOULDER] = 0.0
    assert math.isnan(shoulder_width(j)) and shoulder_width(j, missing=0.0) == 0.0
    j[Joint.L_SHOULDER] = (np.nan, 204, 0.7)  # measured by position: the width is NaN, not missing
    assert math.isnan(shoulder_width(j, missing=0.0))


def test_shoulder_width_is_numpys_hypot_of_the_difference():
    rng = np.random.default_rng(0)
    seq = rng.uniform(0, 640, (500, 25, 3))
    seq[::7, Joint.R_SHOULDER] = 0.0
    seq[::11, Joint.L_SHOULDER, 2] = 0.0
    ref = np.hypot(*(seq[:, 2, :2] - seq[:, 5, :2]).T)
    ok = present(seq, Joint.R_SHOULDER) & present(seq, Joint.L_SHOULDER)
    width = shoulder_width(seq)
    assert np.array_equal(width[ok], ref[ok]) and np.isnan(width[~ok]).all()
    assert [shoulder_width(s) for s in seq[ok]] == ref[ok].tolist()
    by_conf = present(seq, Joint.R_SHOULDER, 0.0) & present(seq, Joint.L_SHOULDER, 0.0)
    np.testing.assert_array_equal(shoulder_width(seq, min_confidence=0.0, missing=-1.0), np.where(by_conf, ref, -1.0))
