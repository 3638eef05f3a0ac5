"""Far faces: a coarse face direction for faces too small for the face mesh's head pose.

Below ``vision.face_min_size_px`` the face mesh regresses toward a frontal face
whatever the head's direction, so its points give no head pose. MediaPipe's
face detector still places six keypoints on such a face (the eyes, the nose
tip, the mouth's centre, the ear tragions): run on the face's region enlarged
to the detector's own input size, they give the face's direction coarsely
(yaw from where the nose lies between the eyes and ears, pitch from the nose
between the eyes and the mouth), by ``solvePnP`` against the same generic face
as the mesh's head pose (:data:`KEYPOINT_MODEL_MM`). As the thesis does at
distance, the face direction then stands for the eyes; a coarse face is marked
(``FaceObservation.coarse``) and its measured turn away from the camera line
counts ``vision.far_face_angle_gain`` times (its wider uncertainty held against
it, as a stricter threshold). Faces whose mesh spans less than
``vision.far_face_min_size_px`` give nothing: no face, as before.
"""

from __future__ import annotations

import numpy as np

from .geometry import head_pose_from_points

__all__ = ["KEYPOINT_MODEL_MM", "keypoint_head_pose", "widened_turn", "FarFaceKeypoints"]

# The face detector's six keypoints in the head frame of geometry.FACE_MODEL_MM (mm; x toward the image
# right of a frontal face, y down, z away from the camera; origin between the inner eye corners), in the
# detector's order: the subject's right eye (image left), left eye, nose tip, mouth centre, right and left
# ear tragion. Eyes: the midpoints of FACE_MODEL_MM's corners; mouth: between its corners, 4 mm in front
# of them (the lips); tragions: rounded anthropometric averages (bitragion breadth ~145 mm, ~95 mm behind
# the eye corners, at the level of the lower orbit rim).
KEYPOINT_MODEL_MM = np.array(
    [
        [-30.0, 1.0, 5.0],
        [30.0, 1.0, 5.0],
        [0.0, 38.0, -32.0],
        [0.0, 62.0, -14.0],
        [-72.0, 18.0, 95.0],
        [72.0, 18.0, 95.0],
    ]
)


def keypoint_head_pose(keypoints_px: np.ndarray, K: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, t_m) of a face from the detector's six keypoints (px, its order: :data:`KEYPOINT_MODEL_MM`)."""
    return head_pose_from_points(np.asarray(keypoints_px, float).reshape(6, 2), K, KEYPOINT_MODEL_MM)


def widened_turn(R: np.ndarray, t_m: np.ndarray, gain: float) -> np.ndarray:
    """The head rotation whose turn away from the camera line (the rotation from the face looking
    straight at the camera, :func:`hri_intent._core.look_at_alignment`) is ``gain`` times that of ``R``:
    about the same axis, by ``gain`` times the angle. gain 1 gives ``R`` back."""
    import cv2

    from .. import _core

    A = np.asarray(_core.look_at_alignment(np.asarray(t_m, float)), float)
    rvec, _ = cv2.Rodrigues(np.ascontiguousarray(A.T @ np.asarray(R, float)))
    turned, _ = cv2.Rodrigues(float(gain) * rvec)
    return A @ turned


class FarFaceKeypoints:
    """The face detector's keypoints of one small face: ``graph`` (a MediaPipe face detector,
    ``process(rgb)`` -> detections with relative keypoints; the front end gives it the short-range
    model, made for faces that fill its input) runs on a square of ``context`` times the face's size
    around it, scaled to ``input_px``; the detection nearest the square's centre is the face's."""

    def __init__(self, graph, context: float = 3.0, input_px: int = 192):
        self.graph, self.context, self.input_px = graph, float(context), int(input_px)

    def keypoints(self, rgb: np.ndarray, centre_px: np.ndarray, size_px: float) -> tuple[np.ndarray, float] | None:
        """(the (6, 2) keypoints in frame px, the face box's larger side px) of the face at ``centre_px``
        about ``size_px`` large, or None when the detector finds no face there."""
        import cv2

        h, w = rgb.shape[:2]
        half = self.context * float(size_px) / 2
        cx, cy = float(centre_px[0]), float(centre_px[1])
        x0, y0 = int(max(0, cx - half)), int(max(0, cy - half))
        x1, y1 = int(min(w, cx + half)), int(min(h, cy + half))
        if x1 - x0 < 8 or y1 - y0 < 8:
            return None
        scale = self.input_px / max(x1 - x0, y1 - y0)
        crop = cv2.resize(
            np.ascontiguousarray(rgb[y0:y1, x0:x1]),
            (max(1, round((x1 - x0) * scale)), max(1, round((y1 - y0) * scale))),
            interpolation=cv2.INTER_LINEAR if scale > 1 else cv2.INTER_AREA,
        )
        best, best_d = None, np.inf
        for d in self.graph.process(np.ascontiguousarray(crop)).detections or []:
            kp = d.location_data.relative_keypoints
            if len(kp) < 6:
                continue
            pts = np.array([(x0 + p.x * (x1 - x0), y0 + p.y * (y1 - y0)) for p in kp[:6]])
            dist = float(np.hypot(*(pts[:4].mean(axis=0) - (cx, cy))))
            if dist < best_d and dist < float(size_px):
                b = d.location_data.relative_bounding_box
                best, best_d = (pts, max(b.width * (x1 - x0), b.height * (y1 - y0))), dist
        return best
