"""Geometry of the face mesh: the head pose by solvePnP against a generic face,
the eye gaze from the iris on an eyeball placed by the eye's corners, and the
MediaPipe pose landmarks as BODY_25; whether two BODY_25 skeletons are one body.

Frames: the camera frame (x right, y down, z forward); rotations in OpenFace's
convention (a frontal head has R = I); image points in pixels.
"""

from __future__ import annotations

import math

import numpy as np

from ..body25 import Joint

__all__ = ["to_body25", "head_pose_from_points", "eye_gaze", "FACE_MODEL_MM", "FACE_MESH_IDS", "EYE_IDS", "same_body"]


# BODY_25 joint <- MediaPipe pose landmark index (the small toes have none; Neck and MidHip: _MP_MIDPOINTS).
_MP_OF_BODY25 = {
    Joint.NOSE: 0,
    Joint.R_SHOULDER: 12,
    Joint.R_ELBOW: 14,
    Joint.R_WRIST: 16,
    Joint.L_SHOULDER: 11,
    Joint.L_ELBOW: 13,
    Joint.L_WRIST: 15,
    Joint.R_HIP: 24,
    Joint.R_KNEE: 26,
    Joint.R_ANKLE: 28,
    Joint.L_HIP: 23,
    Joint.L_KNEE: 25,
    Joint.L_ANKLE: 27,
    Joint.R_EYE: 5,
    Joint.L_EYE: 2,
    Joint.R_EAR: 8,
    Joint.L_EAR: 7,
    Joint.L_BIG_TOE: 31,
    Joint.L_HEEL: 29,
    Joint.R_BIG_TOE: 32,
    Joint.R_HEEL: 30,
}
# Neck and MidHip are the midpoints of these two landmarks (the shoulders, the hips).
_MP_MIDPOINTS = {Joint.NECK: (11, 12), Joint.MID_HIP: (23, 24)}


def to_body25(
    landmarks_px: np.ndarray, visibility: np.ndarray, image_size: tuple[int, int], min_visibility: float = 0.5
) -> np.ndarray:
    """MediaPipe's 33 pose landmarks as an OpenPose BODY_25 skeleton, the joints every layer reads.

    Use it to feed your own MediaPipe pose results to
    :class:`~hri_intent.observations.PersonObservation` (``joints=``).

    Parameters
    ----------
    landmarks_px : array_like, shape (33, 2)
        MediaPipe pose landmarks in pixels (x right, y down), i.e. its normalised
        coordinates times the image width and height.
    visibility : array_like, shape (33,)
        Each landmark's visibility in [0, 1].
    image_size : tuple of int
        (width, height) of the image, px.
    min_visibility : float, optional
        A landmark less visible than this is missing (default 0.5).

    Returns
    -------
    numpy.ndarray, shape (25, 3)
        BODY_25 (x_px, y_px, confidence), confidence = the landmark's
        visibility; a missing joint is (0, 0, 0): one below ``min_visibility``,
        not finite or outside the image, and the small toes (MediaPipe has
        none). Neck is the shoulders' midpoint and MidHip the hips' (confidence:
        the lower of the two), each present only when both ends are.

    Examples
    --------
    >>> joints = to_body25(lm_px, vis, (640, 480))
    >>> PersonObservation(joints=joints)
    """
    lm = np.asarray(landmarks_px, float).reshape(33, 2)
    vis = np.asarray(visibility, float).reshape(33)
    w, h = image_size
    ok = (
        (vis >= min_visibility)
        & np.isfinite(lm).all(axis=1)
        & (lm[:, 0] >= 0)
        & (lm[:, 0] < w)
        & (lm[:, 1] >= 0)
        & (lm[:, 1] < h)
    )
    out = np.zeros((25, 3))
    for b, m in _MP_OF_BODY25.items():
        if ok[m]:
            out[b] = (lm[m, 0], lm[m, 1], vis[m])
    for b, (i, j) in _MP_MIDPOINTS.items():
        if ok[i] and ok[j]:
            out[b] = ((lm[i, 0] + lm[j, 0]) / 2, (lm[i, 1] + lm[j, 1]) / 2, min(vis[i], vis[j]))
    return out


# ---------------------------------------------------------------- head pose

# A generic adult face (mm) in the head frame: x toward the image right of a
# frontal face (the subject's left), y down, z away from the camera; origin
# between the inner eye corners. Rounded anthropometric averages (eye line to
# nose tip ~38 mm, to mouth corners ~62, to chin ~105). Checked on a frontal
# photo (skimage's astronaut): a model with the lower face ~15 % taller
# reads it ~20 degrees face-up, this one within 5 degrees of frontal.
FACE_MESH_IDS = (1, 152, 33, 263, 133, 362, 61, 291)  # nose tip, chin, eye outer R/L, eye inner R/L, mouth R/L
FACE_MODEL_MM = np.array(
    [
        [0.0, 38.0, -32.0],  # nose tip
        [0.0, 105.0, -5.0],  # chin
        [-45.0, 2.0, 10.0],  # right eye, outer corner (subject's right: image left)
        [45.0, 2.0, 10.0],  # left eye, outer corner
        [-15.0, 0.0, 0.0],  # right eye, inner corner
        [15.0, 0.0, 0.0],  # left eye, inner corner
        [-25.0, 62.0, -10.0],  # mouth, right corner
        [25.0, 62.0, -10.0],  # mouth, left corner
    ]
)


def head_pose_from_points(
    points_px: np.ndarray, K: np.ndarray, model_mm: np.ndarray = FACE_MODEL_MM
) -> tuple[np.ndarray, np.ndarray]:
    """(R, t_m): X_cam = R X_head + t, from the 2D points matching ``model_mm`` rows."""
    import cv2

    pts = np.ascontiguousarray(np.asarray(points_px, float).reshape(-1, 1, 2))
    obj = np.ascontiguousarray(np.asarray(model_mm, float).reshape(-1, 1, 3))
    ok, rvec, tvec = cv2.solvePnP(obj, pts, np.asarray(K, float), None, flags=cv2.SOLVEPNP_SQPNP)
    if not ok:
        raise ValueError("solvePnP failed")
    ok, rvec, tvec = cv2.solvePnP(obj, pts, np.asarray(K, float), None, rvec, tvec, True, cv2.SOLVEPNP_ITERATIVE)
    R, _ = cv2.Rodrigues(rvec)
    return R, tvec.reshape(3) / 1000.0


# ---------------------------------------------------------------- gaze

# The eye as a sphere turning about its centre (mm, head frame: x to the image
# right of a frontal face, y down, z backward). Its corners are where the face
# model puts them (FACE_MODEL_MM: 30 mm apart across, the outer one 10 mm
# further back) with the outer one 2 mm higher (the usual upward tilt of the
# eye, as MediaPipe's corner points show it); EYE_SPAN_MM runs from each eye's
# image-left corner to its image-right one. The centre lies EYE_CENTRE_MM from
# the corners' midpoint: 7.5 mm behind it (the rotation centre is ~13.5 mm
# behind the cornea's apex, the corners' midpoint ~6 mm) and 1 mm above it (a
# level gaze passes at the outer corner's height); the iris centre as the
# camera sees it lies EYE_RADIUS_MM from the centre (the entrance pupil ~3 mm
# behind the apex). A generic adult eye's figures, not fitted to footage.
EYE_SPAN_MM = {"right": np.array([30.0, 2.0, -10.0]), "left": np.array([30.0, -2.0, 10.0])}
EYE_CENTRE_MM = np.array([0.0, -1.0, 7.5])
EYE_RADIUS_MM = 10.5
EYE_MIN_OPENING = 0.12  # lid-to-lid / corner-to-corner below which the eye counts as closed
# per eye: (image-left corner, image-right corner, upper lid, lower lid, iris centre) for a frontal face
EYE_IDS = {"right": (33, 133, 159, 145, 468), "left": (362, 263, 386, 374, 473)}


def eye_gaze(
    corner_a: np.ndarray,
    corner_b: np.ndarray,
    lid_up: np.ndarray,
    lid_down: np.ndarray,
    iris: np.ndarray,
    R_head: np.ndarray,
    K: np.ndarray,
    side: str,
    min_width_px: float = 0.0,
) -> np.ndarray:
    """Unit gaze vector in the camera frame from one eye's 2D landmarks (px);
    ``side`` is the subject's "right" or "left" eye (``EYE_IDS``).

    The corners are put on their camera rays where they lie as ``EYE_SPAN_MM``
    turned by the head's rotation (least squares), the eye's centre
    ``EYE_CENTRE_MM`` from their midpoint; the camera ray through the iris
    meets the eye's sphere (``EYE_RADIUS_MM``) there, and the gaze runs from
    the centre through that point (a ray that misses the sphere: its closest
    point, a gaze across the line of sight). The corners are fixed to the
    skull, so an eye turned up under a head bent down is seen as such (the
    lids follow the eye and cannot tell). NaN for non-finite input, an eye
    narrower than ``min_width_px`` (corner to corner), a closed eye (lids
    nearer than ``EYE_MIN_OPENING`` eye widths), corners seen nearly end-on
    or placed behind the camera.
    """
    a, b, up, down, iris = (np.asarray(v, float) for v in (corner_a, corner_b, lid_up, lid_down, iris))
    R, K = np.asarray(R_head, float), np.asarray(K, float)
    nan = np.full(3, np.nan)
    if not all(np.all(np.isfinite(v)) for v in (a, b, up, down, iris, R, K)):
        return nan
    width_px = float(np.linalg.norm(b - a))
    if not width_px >= max(min_width_px, 1e-6) or float(np.linalg.norm(down - up)) < EYE_MIN_OPENING * width_px:
        return nan
    K_inv = np.linalg.inv(K)
    span = R @ EYE_SPAN_MM[side]
    sight = K_inv @ np.array([*(a + b) / 2, 1.0])
    if float(np.linalg.norm(np.cross(sight, span))) < 0.2 * float(np.linalg.norm(sight) * np.linalg.norm(span)):
        return nan  # the corner line nearly along the line of sight: its length says nothing
    ray_a, ray_b = K_inv @ np.array([*a, 1.0]), K_inv @ np.array([*b, 1.0])
    (depth_a, depth_b), *_ = np.linalg.lstsq(np.column_stack([-ray_a, ray_b]), span, rcond=None)
    if not (depth_a > 0 and depth_b > 0):
        return nan
    centre = (depth_a * ray_a + depth_b * ray_b) / 2 + R @ EYE_CENTRE_MM
    ray = K_inv @ np.array([*iris, 1.0])
    ray /= np.linalg.norm(ray)
    along = float(ray @ centre)
    disc = along * along - float(centre @ centre) + EYE_RADIUS_MM**2
    surface = (along - math.sqrt(disc) if disc > 0 else along) * ray
    g = surface - centre
    return g / np.linalg.norm(g)


def same_body(a: np.ndarray, b: np.ndarray, within_bw: float = 0.35) -> bool:
    """Two skeletons of one frame on one body: both shoulders of each within
    ``within_bw`` shoulder widths of the other's (a body found twice, e.g.
    from two face crops)."""
    rs, ls = Joint.R_SHOULDER, Joint.L_SHOULDER
    # body25.present(s, j, min_confidence=0.0) written out: this runs for every pair of skeletons every frame
    if not (a[rs, 2] > 0 and a[ls, 2] > 0 and b[rs, 2] > 0 and b[ls, 2] > 0):
        return False
    # math.hypot, not shoulder_width (np.hypot): the two round differently now and then
    width = max(
        math.hypot(a[rs, 0] - a[ls, 0], a[rs, 1] - a[ls, 1]), math.hypot(b[rs, 0] - b[ls, 0], b[rs, 1] - b[ls, 1]), 1.0
    )
    return all(math.hypot(a[j, 0] - b[j, 0], a[j, 1] - b[j, 1]) <= within_bw * width for j in (rs, ls))
