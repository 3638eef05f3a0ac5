"""OpenPose's BODY_25 skeleton: the joints by name, and when a joint counts as measured.

A skeleton is a (25, 3) array of (x_px, y_px, confidence) rows in OpenPose's
BODY_25 order (:class:`Joint`); a sequence of them is (n, 25, 3). OpenPose's
own output (``pose_keypoints_2d``, the thesis CSVs' 75 columns) is the same
rows flattened to 75 numbers, x, y and confidence of joint 0 first. A joint
not found is (0, 0, 0). "Right" is the person's own right (on the image's
left for a person facing the camera), as in OpenPose and the C++ core
(``hri_intent::body25`` in cpp/include/hri_intent/common.hpp).
"""

from __future__ import annotations

import enum
import math

import numpy as np

__all__ = ["Joint", "HEAD_JOINTS", "LEFT_RIGHT", "present", "sanitize_joints", "shoulder_width"]


class Joint(enum.IntEnum):
    """A BODY_25 joint's row in a skeleton, OpenPose's order and names (the core's ``kRShoulder`` is ``R_SHOULDER``)."""

    NOSE = 0
    NECK = 1
    R_SHOULDER = 2
    R_ELBOW = 3
    R_WRIST = 4
    L_SHOULDER = 5
    L_ELBOW = 6
    L_WRIST = 7
    MID_HIP = 8
    R_HIP = 9
    R_KNEE = 10
    R_ANKLE = 11
    L_HIP = 12
    L_KNEE = 13
    L_ANKLE = 14
    R_EYE = 15
    L_EYE = 16
    R_EAR = 17
    L_EAR = 18
    L_BIG_TOE = 19
    L_SMALL_TOE = 20
    L_HEEL = 21
    R_BIG_TOE = 22
    R_SMALL_TOE = 23
    R_HEEL = 24


# The face's joints, nose first (code that takes the first one found wants the nose).
HEAD_JOINTS = (Joint.NOSE, Joint.R_EYE, Joint.L_EYE, Joint.R_EAR, Joint.L_EAR)
# Each right joint and its left partner (a mirror image swaps them); the nose, neck and mid-hip have none.
LEFT_RIGHT = {
    Joint.R_SHOULDER: Joint.L_SHOULDER,
    Joint.R_ELBOW: Joint.L_ELBOW,
    Joint.R_WRIST: Joint.L_WRIST,
    Joint.R_HIP: Joint.L_HIP,
    Joint.R_KNEE: Joint.L_KNEE,
    Joint.R_ANKLE: Joint.L_ANKLE,
    Joint.R_EYE: Joint.L_EYE,
    Joint.R_EAR: Joint.L_EAR,
    Joint.R_BIG_TOE: Joint.L_BIG_TOE,
    Joint.R_SMALL_TOE: Joint.L_SMALL_TOE,
    Joint.R_HEEL: Joint.L_HEEL,
}


def present(joints: np.ndarray, joint: int | None = None, min_confidence: float | None = None) -> bool | np.ndarray:
    """Is a joint measured? By default its position decides: measured unless
    its (x, y) is (0, 0), the mark of a joint not found (a NaN position
    counts as measured). With ``min_confidence`` its confidence decides
    instead: measured when above ``min_confidence`` (0: any positive
    confidence). On well-formed skeletons (missing = (0, 0, 0), found = a
    positive confidence) both agree. (The core's ``joint_present`` also
    wants finite numbers and tests the confidence with ``>=``.)

    ``joints``: one skeleton (25, 3) or a sequence (n, 25, 3); ``joint``: one
    joint (a bool for one skeleton, an (n,) mask for a sequence) or None for
    every joint (a (25,) or (n, 25) mask).
    """
    j = np.asarray(joints)
    if joint is not None and j.ndim == 2:  # numpy scalars: 0-d array operations cost ten times as much
        row = j[joint]
        return bool(row[0] != 0 or row[1] != 0) if min_confidence is None else bool(row[2] > min_confidence)
    if joint is not None:
        j = j[..., joint, :]
    return (j[..., 0] != 0) | (j[..., 1] != 0) if min_confidence is None else j[..., 2] > min_confidence


# A reader's bounds on a measured joint: a coordinate farther than this from the origin is beyond any
# image (px); a nonzero one nearer than MIN_COORDINATE_PX (4e-320: a subnormal number) is bit garbage, not a
# position (the smallest real offset is a fraction of a pixel).
MAX_COORDINATE_PX = 1e6
MIN_COORDINATE_PX = 1e-30


def sanitize_joints(joints: np.ndarray) -> np.ndarray:
    """A float64 copy of ``joints`` (25, 3) or (n, 25, 3) in which every joint a reader cannot trust is
    missing, (0, 0, 0): x or y not finite, beyond ``MAX_COORDINATE_PX`` or nonzero but within
    ``MIN_COORDINATE_PX`` of 0; or a confidence not finite or outside [0, 1]. OpenPose writes its
    confidences in [0, 1], so nothing is clipped: a confidence outside is not one, however near."""
    j = np.array(joints, dtype=np.float64)
    xy = np.abs(j[..., :2])
    c = j[..., 2]
    with np.errstate(invalid="ignore"):
        bad = (~np.isfinite(xy) | (xy > MAX_COORDINATE_PX) | ((xy > 0) & (xy < MIN_COORDINATE_PX))).any(axis=-1)
        bad |= ~((c >= 0) & (c <= 1))
    j[bad] = 0.0
    return j


def shoulder_width(
    joints: np.ndarray, min_confidence: float | None = None, missing: float = math.nan
) -> float | np.ndarray:
    """The distance between the shoulders (px): a float for one skeleton
    (25, 3), an (n,) array for a sequence (n, 25, 3); ``missing`` where a
    shoulder is not :func:`present` (with ``min_confidence``)."""
    j = np.asarray(joints)
    rs, ls = Joint.R_SHOULDER, Joint.L_SHOULDER
    if j.ndim == 2:
        if not (present(j, rs, min_confidence) and present(j, ls, min_confidence)):
            return missing
        return float(np.hypot(*(j[rs, :2] - j[ls, :2])))
    both = present(j, rs, min_confidence) & present(j, ls, min_confidence)
    width = np.full(both.shape, missing)
    width[both] = np.hypot(*(j[both, rs, :2] - j[both, ls, :2]).T)
    return width
