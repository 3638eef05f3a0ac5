"""The BODY_25 layout (hri_intent.body25): joint numbers, when a joint counts as measured, the shoulder width,
and that the package names its joints instead of numbering them."""

from __future__ import annotations

import ast
import math
import re
from pathlib import Path

import numpy as np
import pytest

import hri_intent
from hri_intent.body25 import HEAD_JOINTS, LEFT_RIGHT, Joint, present, shoulder_width

PACKAGE = Path(hri_intent.__file__).resolve().parent
CORE_HEADER = Path(__file__).resolve().parents[1] / "cpp" / "include" / "hri_intent" / "common.hpp"

# OpenPose's BODY_25 output order, as its documentation (doc/02_output.md, "Pose Output Format (BODY_25)") lists it
OPENPOSE_BODY_25 = [
    "Nose",
    "Neck",
    "RShoulder",
    "RElbow",
    "RWrist",
    "LShoulder",
    "LElbow",
    "LWrist",
    "MidHip",
    "RHip",
    "RKnee",
    "RAnkle",
    "LHip",
    "LKnee",
    "LAnkle",
    "REye",
    "LEye",
    "REar",
    "LEar",
    "LBigToe",
    "LSmallToe",
    "LHeel",
    "RBigToe",
    "RSmallToe",
    "RHeel",
]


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
    assert all(right.name == "R_" + left.name[2:] for right, left in LEFT_RIGHT.items() if right.name.startswith("R_"))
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


# ---------------------------------------------------------------- no joint numbers outside body25.py


def _ints(node: ast.AST) -> list[int] | None:
    """The values of a tuple or list literal of two or more int constants, else None."""
    if (
        isinstance(node, (ast.Tuple, ast.List))
        and len(node.elts) >= 2
        and all(isinstance(e, ast.Constant) and type(e.value) is int for e in node.elts)
    ):
        return [e.value for e in node.elts]
    return None


def _joint_numbers(values: list[int] | None) -> bool:
    """All in 0..24, one at least 3 (0, 1, 2 alone are x, y, confidence)."""
    return values is not None and all(0 <= v <= 24 for v in values) and max(values) >= 3


def _names(node: ast.AST) -> set[str]:
    return {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}


def _indexes_with(names: set[str], scope: list[ast.AST]) -> bool:
    return any(isinstance(n, ast.Subscript) and names & _names(n.slice) for s in scope for n in ast.walk(s))


def _int_index(node: ast.AST) -> int | None:
    return node.value if isinstance(node, ast.Constant) and type(node.value) is int else None


def bare_joint_numbers(source: str) -> list[str]:
    """The places in ``source`` that number BODY_25 joints (see test_no_bare_joint_numbers)."""
    tree = ast.parse(source)
    bound = {
        t.id
        for n in ast.walk(tree)
        if isinstance(n, ast.Assign) and _joint_numbers(_ints(n.value))
        for t in n.targets
        if isinstance(t, ast.Name)
    }

    def numbers(it: ast.AST) -> bool:
        return _joint_numbers(_ints(it)) or (isinstance(it, ast.Name) and it.id in bound)

    found: list[ast.AST] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.For) and numbers(node.iter) and _indexes_with(_names(node.target), node.body):
            found.append(node.iter)
        elif isinstance(node, (ast.ListComp, ast.SetComp, ast.GeneratorExp, ast.DictComp)):
            body = [node.key, node.value] if isinstance(node, ast.DictComp) else [node.elt]
            found += [
                g.iter for g in node.generators if numbers(g.iter) and _indexes_with(_names(g.target), body + g.ifs)
            ]
        elif isinstance(node, ast.Subscript):
            index = node.slice.elts if isinstance(node.slice, ast.Tuple) else [node.slice]
            joint = _int_index(index[-2]) if len(index) >= 2 else None
            coordinate = isinstance(index[-1], ast.Slice) or _int_index(index[-1]) in (0, 1, 2)
            if (joint is not None and 3 <= joint <= 24 and coordinate) or any(
                isinstance(e, ast.List) and _joint_numbers(_ints(e)) for e in index
            ):
                found.append(node)
        elif isinstance(node, ast.Dict) and len(node.keys) >= 2 and None not in node.keys:
            keys = [_int_index(k) for k in node.keys]
            pairs = [_ints(k) for k in node.keys]
            if None not in keys and _joint_numbers(keys) and max(keys) >= 15:
                found.append(node)
            elif all(p is not None and len(p) == 2 for p in pairs) and _joint_numbers(sum(pairs, [])):
                found.append(node)
        elif isinstance(node, (ast.List, ast.Tuple)) and len(node.elts) >= 2:
            pairs = [_ints(e) for e in node.elts]
            if all(p is not None and len(p) == 2 for p in pairs) and _joint_numbers(sum(pairs, [])):
                found.append(node)
    return sorted({f"{n.lineno}: {ast.get_source_segment(source, n)}" for n in found})


def test_the_check_finds_joint_numbers():
    for code in [
        "for i in (0, 1, 2, 5, 8):\n    x = j[i, 0]",
        "head = [b[i, :2] for i in (0, 15, 16, 17, 18) if b[i, 0] != 0]",
        "HEAD = (0, 15, 16, 17, 18)\nc = [j[i] for i in HEAD]",
        "w = joints[both, 5, :2]",
        "ok = j[4, 2] > 0",
        "seen[:, [0, 15, 16]] = False",
        "LEFT_RIGHT = {2: 5, 3: 6, 15: 16}",
        "SEGMENTS = {(0, 1): 2.5, (2, 5): 4.0}",
        "BONES = [(0, 1), (1, 2), (2, 3)]",
    ]:
        assert bare_joint_numbers(code), code
    for code in [
        "for c in (0, 1):\n    x = xy[:, c]",
        "m = R[0, 2] * K[1, 1]",
        "LABELS = {0: 'other', 1: 'raise', 9: 'down'}",
        "hist = calcHist([hsv], [0, 1], None, [12, 4], [0, 180, 0, 256])",
        "MESH = (1, 152, 33, 263)",
        "x = j[Joint.R_WRIST, 0]",
        "for i in HEAD_JOINTS:\n    p = j[i]",
        "col = seg[:, 5]",
    ]:
        assert not bare_joint_numbers(code), code


def test_no_bare_joint_numbers():
    """No module of the package but body25.py numbers BODY_25 joints; they use
    ``Joint.X`` and body25's groups and helpers. A number is a joint number
    where it is one of 0..24 and:

    * a ``for`` loop or comprehension runs over a literal tuple / list of such
      numbers (or a name bound to one), one of them at least 3, and indexes
      with its variable (``for i in (0, 1, 2, 5, 8): j[i, 0]``);
    * a subscript's second-to-last index is a number 3..24 and its last a
      coordinate, 0, 1, 2 or a slice (``body[5, :2]``, ``j[both, 5, :2]``), or
      its index holds a list of such numbers (``seen[:, [0, 15, 16]]``);
    * a dict's keys are such numbers with one of 15..24 (an eye, ear or foot:
      beyond the short label tables), or pairs of such numbers
      (``{(0, 1): 2.5}``); or a list / tuple holds only pairs of them (bones).

    Joint 0, 1 or 2 alone in ``j[2, 2]`` passes (it cannot be told from a
    matrix entry); tests may number joints.
    """
    found = {
        str(p.relative_to(PACKAGE)): hits
        for p in sorted(PACKAGE.rglob("*.py"))
        if p.name != "body25.py"
        if (hits := bare_joint_numbers(p.read_text(encoding="utf-8")))
    }
    assert not found, found
