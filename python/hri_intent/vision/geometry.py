"""Geometry of the face mesh: the head pose by solvePnP against a generic face,
the eye gaze from the iris on an eyeball placed by the eye's corners, and the
MediaPipe pose landmarks as BODY_25; whether two BODY_25 skeletons are one body.

Frames: the camera frame (x right, y down, z forward); rotations in OpenFace's
convention (a frontal head has R = I); image points in pixels.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["to_body25", "head_pose_from_points", "eye_gaze", "FACE_MODEL_MM", "FACE_MESH_IDS", "EYE_IDS", "same_body"]


# BODY_25 index <- MediaPipe pose landmark index (-1: none; Neck and MidHip are midpoints).
_MP_OF_BODY25 = [0, -1, 12, 14, 16, 11, 13, 15, -1, 24, 26, 28, 23, 25, 27, 5, 2, 8, 7, 31, -1, 29, 32, -1, 30]


def to_body25(landmarks_px: np.ndarray, visibility: np.ndarray, image_size: tuple[int, int],
              min_visibility: float = 0.5) -> np.ndarray:
    """MediaPipe's 33 pose landmarks (pixels, (33, 2)) and visibilities -> BODY_25 (25, 3).

    A landmark below ``min_visibility`` or outside the image is missing
    (0, 0, 0); Neck is the shoulders' midpoint, MidHip the hips', each
    present only when both ends are. Confidence = visibility.
    """
    lm = np.asarray(landmarks_px, float).reshape(33, 2)
    vis = np.asarray(visibility, float).reshape(33)
    w, h = image_size
    ok = (vis >= min_visibility) & np.isfinite(lm).all(axis=1) & (lm[:, 0] >= 0) & (lm[:, 0] < w) & (lm[:, 1] >= 0) & (lm[:, 1] < h)
    out = np.zeros((25, 3))
    for b, m in enumerate(_MP_OF_BODY25):
        if m >= 0 and ok[m]:
            out[b] = (lm[m, 0], lm[m, 1], vis[m])
    for b, (i, j) in ((1, (11, 12)), (8, (23, 24))):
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
FACE_MODEL_MM = np.array([
    [0.0, 38.0, -32.0],     # nose tip
    [0.0, 105.0, -5.0],     # chin
    [-45.0, 2.0, 10.0],     # right eye, outer corner (subject's right: image left)
    [45.0, 2.0, 10.0],      # left eye, outer corner
    [-15.0, 0.0, 0.0],      # right eye, inner corner
    [15.0, 0.0, 0.0],       # left eye, inner corner
    [-25.0, 62.0, -10.0],   # mouth, right corner
    [25.0, 62.0, -10.0],    # mouth, left corner
])


def head_pose_from_points(points_px: np.ndarray, K: np.ndarray, model_mm: np.ndarray = FACE_MODEL_MM) -> tuple[np.ndarray, np.ndarray]:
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
# right of a frontal face, y down, z backward): the centre lies EYE_CENTRE_MM
# from the midpoint of the eye's two corners (7.5 mm behind it: the rotation
# centre is ~13.5 mm behind the cornea's apex, the corners' midpoint ~6 mm;
# 1 mm above the corner line: a level gaze meets the lateral corner's height,
# which is ~2 mm above the medial one), and the iris centre as the camera sees
# it lies EYE_RADIUS_MM from that centre (the entrance pupil ~3 mm behind the
# apex). EYE_WIDTH_MM, corner to corner, gives the eye's depth from its width
# in pixels. These are a generic adult eye's figures, not fitted to footage.
EYE_WIDTH_MM = 28.0
EYE_CENTRE_MM = np.array([0.0, -1.0, 7.5])
EYE_RADIUS_MM = 10.5
EYE_MIN_OPENING = 0.12  # lid-to-lid / corner-to-corner below which the eye counts as closed
# per eye: (image-left corner, image-right corner, upper lid, lower lid, iris centre) for a frontal face
EYE_IDS = {"right": (33, 133, 159, 145, 468), "left": (362, 263, 386, 374, 473)}


def eye_gaze(corner_a: np.ndarray, corner_b: np.ndarray, lid_up: np.ndarray, lid_down: np.ndarray, iris: np.ndarray,
             R_head: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Unit gaze vector in the camera frame from one eye's 2D landmarks (px).

    The eye's centre is placed from its corners and the head's rotation
    (``EYE_CENTRE_MM``), at the depth where they lie ``EYE_WIDTH_MM`` apart; the camera ray
    through the iris meets the eye's sphere (``EYE_RADIUS_MM``) there, and the
    gaze runs from the centre through that point. The corners are fixed to the
    skull, so an eye turned up under a head bent down is seen as such (the lids
    follow the eye and cannot tell). NaN for a closed eye (lids nearer than
    ``EYE_MIN_OPENING`` eye widths) or degenerate corners.
    """
    a, b, iris = (np.asarray(v, float) for v in (corner_a, corner_b, iris))
    R, K = np.asarray(R_head, float), np.asarray(K, float)
    width_px = float(np.linalg.norm(b - a))
    across = float(np.hypot(R[0, 0], R[1, 0]))  # the corner line's share that faces the camera
    if width_px <= 1e-6 or across < 0.2:
        return np.full(3, np.nan)
    if float(np.linalg.norm(np.asarray(lid_down, float) - np.asarray(lid_up, float))) < EYE_MIN_OPENING * width_px:
        return np.full(3, np.nan)
    K_inv = np.linalg.inv(K)
    # the corners on their camera rays, EYE_WIDTH_MM apart along the head's x axis (least squares)
    ray_a, ray_b = K_inv @ np.array([*a, 1.0]), K_inv @ np.array([*b, 1.0])
    (depth_a, depth_b), *_ = np.linalg.lstsq(np.column_stack([-ray_a, ray_b]), EYE_WIDTH_MM * R[:, 0], rcond=None)
    if not (depth_a > 0 and depth_b > 0):
        return np.full(3, np.nan)
    centre = (depth_a * ray_a + depth_b * ray_b) / 2 + R @ EYE_CENTRE_MM
    ray = K_inv @ np.array([*iris, 1.0])
    ray /= np.linalg.norm(ray)
    along = float(ray @ centre)
    disc = along * along - float(centre @ centre) + EYE_RADIUS_MM ** 2
    # the near side of the sphere; a ray that misses it: its closest point (a gaze across the line of sight)
    surface = (along - math.sqrt(disc) if disc > 0 else along) * ray
    g = surface - centre
    return g / np.linalg.norm(g)


def same_body(a: np.ndarray, b: np.ndarray, within_bw: float = 0.35) -> bool:
    """Two skeletons of one frame on one body: both shoulders of each within
    ``within_bw`` shoulder widths of the other's (a body found twice, e.g.
    from two face crops)."""
    if not (a[2, 2] > 0 and a[5, 2] > 0 and b[2, 2] > 0 and b[5, 2] > 0):
        return False
    width = max(math.hypot(a[2, 0] - a[5, 0], a[2, 1] - a[5, 1]), math.hypot(b[2, 0] - b[5, 0], b[2, 1] - b[5, 1]), 1.0)
    return all(math.hypot(a[j, 0] - b[j, 0], a[j, 1] - b[j, 1]) <= within_bw * width for j in (2, 5))
