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


# A calibration file holds a few matrices (a few kB); a focal length outside this range (px) is not a camera's.
MAX_CALIB_BYTES = 1024 * 1024
FOCAL_RANGE_PX = (1.0, 1e6)


def load_camera_calib(path: str | Path) -> np.ndarray:
    """``camera_matrix`` (3x3) from an OpenCV YAML/XML calibration or a JSON file
    (``{"camera_matrix": [[...], ...]}`` or ``{"camera_matrix": {"data": [9 numbers]}}``).

    Anything else is one RecordingError line naming the file: missing, a folder, over 1 MB, not
    JSON / not OpenCV YAML or XML, no camera_matrix, or a matrix that is not a pinhole camera's (finite,
    focal lengths 1..1e6 px, principal point within 1e6 px, last row 0 0 1)."""
    p = Path(path)
    if p.is_dir():
        raise RecordingError(f"camera calibration is a folder, not a file: {p}")
    if not p.is_file():
        raise RecordingError(f"camera calibration not found: {p}")
    size = p.stat().st_size
    if size > MAX_CALIB_BYTES:
        raise RecordingError(f"{p}: {size} bytes, more than a camera calibration's limit of {MAX_CALIB_BYTES}")
    K = None
    if p.suffix.lower() == ".json":
        try:
            d = json.loads(p.read_text(encoding="utf-8"))
            m = d["camera_matrix"]
            K = np.asarray(m["data"] if isinstance(m, dict) else m, float).reshape(3, 3)
        except RecursionError:
            raise RecordingError(f"{p}: not valid JSON: nested too deeply") from None
        except (ValueError, KeyError, TypeError, OverflowError) as e:
            raise RecordingError(f"{p}: expected a JSON object with camera_matrix (3x3): {e}") from None
    else:
        import cv2

        # OpenCV's own errors reach Python as cv2.error or as a SystemError wrapping one
        try:
            fs = cv2.FileStorage(str(p), cv2.FILE_STORAGE_READ)
        except (cv2.error, SystemError) as e:
            reason = getattr(e.__cause__ or e, "err", None) or "unreadable"
            raise RecordingError(f"{p}: not an OpenCV YAML/XML calibration file ({reason})") from None
        try:
            node = fs.getNode("camera_matrix") if fs.isOpened() else None
            K = node.mat() if node is not None and not node.empty() else None
        except (cv2.error, SystemError):
            raise RecordingError(
                f"{p}: camera_matrix is not an OpenCV matrix (!!opencv-matrix with rows, cols, dt and data)"
            ) from None
        finally:
            fs.release()
        if K is None:
            raise RecordingError(f"{p}: no camera_matrix in this OpenCV calibration file")
    K = np.asarray(K, float)
    lo, hi = FOCAL_RANGE_PX
    if (
        K.shape != (3, 3)
        or not np.all(np.isfinite(K))
        or not (lo <= K[0, 0] <= hi and lo <= K[1, 1] <= hi)
        or not (abs(K[0, 2]) <= hi and abs(K[1, 2]) <= hi)
        or not np.array_equal(K[2], [0, 0, 1])
    ):
        raise RecordingError(
            f"{p}: camera_matrix must be a pinhole camera's: finite 3x3, positive focal lengths ({lo:g}..{hi:g} px), "
            f"principal point within {hi:g} px, last row 0 0 1"
        )
    return K
