"""Camera intrinsics: from a calibration file or an assumed field of view.

K is the 3x3 pinhole matrix in pixels (fx, fy, cx, cy), image x right, y down.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..observations import RecordingError

__all__ = ["camera_matrix", "load_camera_calib"]


def camera_matrix(image_size: tuple[int, int], fov_deg: float = 60.0) -> np.ndarray:
    """Pinhole intrinsics from a horizontal field of view (square pixels, centred)."""
    w, h = image_size
    if not (0 < fov_deg < 180):
        raise ValueError(f"field of view must be in (0, 180) degrees, got {fov_deg}")
    f = (w / 2) / np.tan(np.radians(fov_deg) / 2)
    return np.array([[f, 0, w / 2], [0, f, h / 2], [0, 0, 1.0]])


def load_camera_calib(path: str | Path) -> np.ndarray:
    """``camera_matrix`` (3x3) from an OpenCV YAML/XML calibration or a JSON file
    (``{"camera_matrix": [[...], ...]}`` or ``{"camera_matrix": {"data": [9 numbers]}}``)."""
    p = Path(path)
    if not p.is_file():
        raise RecordingError(f"camera calibration not found: {p}")
    K = None
    if p.suffix.lower() == ".json":
        try:
            d = json.loads(p.read_text(encoding="utf-8"))
            m = d["camera_matrix"]
            K = np.asarray(m["data"] if isinstance(m, dict) else m, float).reshape(3, 3)
        except (ValueError, KeyError, TypeError) as e:
            raise RecordingError(f"{p}: expected a JSON object with camera_matrix (3x3): {e}") from None
    else:
        import cv2

        fs = cv2.FileStorage(str(p), cv2.FILE_STORAGE_READ)
        node = fs.getNode("camera_matrix") if fs.isOpened() else None
        K = node.mat() if node is not None and not node.empty() else None
        fs.release()
        if K is None:
            raise RecordingError(f"{p}: no camera_matrix in this OpenCV calibration file")
    K = np.asarray(K, float)
    if K.shape != (3, 3) or not np.all(np.isfinite(K)) or not (K[0, 0] > 0 and K[1, 1] > 0):
        raise RecordingError(f"{p}: camera_matrix must be a finite 3x3 matrix with positive focal lengths")
    return K
