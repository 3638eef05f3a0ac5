"""The built-in camera / video / image front end (MediaPipe; ``pip install "hri_intent[vision]"``).

``config``: its settings (``VisionConfig``, the ``[vision]`` section);
``front_end``: the MediaPipe graphs and the per-frame measurements;
``geometry``: head pose, eye gaze and BODY_25 mapping from landmarks (pure numpy / OpenCV);
``calibration``: camera intrinsics; ``sources``: camera, video and image folders as frames;
``people_detector``: people found by their bodies (OpenCV's HOG) and by their faces on tiles of the frame,
followed between detections.
Importing this package does not import MediaPipe or OpenCV; opening a front end does, and first keeps
MediaPipe's and TensorFlow Lite's native log lines (``W0000 ...``, ``INFO: Created TensorFlow Lite ...``)
off stderr (:mod:`._native_logs`); ``HRI_INTENT_NATIVE_LOGS=1`` (or ``hri-intent -v``) lets them through.
"""

from __future__ import annotations

from .calibration import camera_matrix, load_camera_calib
from .config import VisionConfig
from .front_end import MediaPipeFrontEnd, StageTimes, VisionUnavailable
from .geometry import (
    FACE_MESH_IDS,
    FACE_MODEL_MM,
    eye_gaze,
    head_pose_from_points,
    to_body25,
)
from .sources import camera_frames, image_folder_frames, video_frames

__all__ = [
    "VisionUnavailable",
    "to_body25",
    "camera_matrix",
    "load_camera_calib",
    "head_pose_from_points",
    "eye_gaze",
    "FACE_MODEL_MM",
    "FACE_MESH_IDS",
    "MediaPipeFrontEnd",
    "StageTimes",
    "VisionConfig",
    "video_frames",
    "camera_frames",
    "image_folder_frames",
]
