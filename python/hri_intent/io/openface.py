"""OpenFace 2 FeatureExtraction CSVs: head pose and eye gaze per frame.

Columns by name (the separator is ", "); ``pose_Tx/Ty/Tz`` in mm, ``pose_Rx/Ry/Rz``
Euler angles in radians (R = Rx Ry Rz), ``gaze_0_*`` / ``gaze_1_*`` unit eye
vectors in the camera frame; ``frame`` is 1-based.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..observations import FaceObservation, RecordingError, face_from_openface

__all__ = ["OpenFaceRow", "read_openface_csv"]

_OPENFACE_NEED = ("pose_Tx", "pose_Ty", "pose_Tz", "pose_Rx", "pose_Ry", "pose_Rz")
_GAZE = ("gaze_0_x", "gaze_0_y", "gaze_0_z", "gaze_1_x", "gaze_1_y", "gaze_1_z")


@dataclass(frozen=True)
class OpenFaceRow:
    frame: int  # 1-based, as OpenFace writes it
    timestamp_s: float
    face: FaceObservation | None  # None when success = 0 (a failed frame)
    nose_px: tuple[float, float] | None  # landmark 30 (nose tip) when the CSV has 2D landmarks


def read_openface_csv(path: str | Path) -> dict[int, OpenFaceRow]:
    """An OpenFace 2 FeatureExtraction CSV by frame number (one face per file).

    Columns are found by name (the separator is ", "); rows with ``success``
    = 0 keep their frame with ``face=None``. Raises RecordingError naming the
    file and line for anything malformed.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise RecordingError(f"OpenFace CSV not found: {p}") from None
    except UnicodeDecodeError as e:
        raise RecordingError(f"{p}: not a text file: {e}") from None
    reader = csv.reader(text.splitlines())
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise RecordingError(f"{p}: empty OpenFace CSV") from None
    except csv.Error as e:
        raise RecordingError(f"{p}: not a CSV file: {e}") from None
    col = {h: i for i, h in enumerate(header)}
    missing = [c for c in _OPENFACE_NEED if c not in col]
    if missing:
        raise RecordingError(f"{p}: not an OpenFace FeatureExtraction CSV (missing {', '.join(missing)})")
    has_gaze = all(c in col for c in _GAZE)
    has_nose = "x_30" in col and "y_30" in col
    out: dict[int, OpenFaceRow] = {}
    try:
        for line_no, row in enumerate(reader, start=2):
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) != len(header):
                raise RecordingError(f"{p}:{line_no}: {len(row)} columns, header has {len(header)}")

            def num(name: str, row: list[str] = row) -> float:
                return float(row[col[name]])

            try:
                frame = int(num("frame")) if "frame" in col else len(out) + 1
                ts = num("timestamp") if "timestamp" in col else float("nan")
                ok = num("success") > 0 if "success" in col else True
                face = nose = None
                if ok:
                    T = [num(c) for c in _OPENFACE_NEED[:3]]
                    R = [num(c) for c in _OPENFACE_NEED[3:]]
                    if np.all(np.isfinite(T + R)) and T[2] > 0:
                        g = [num(c) for c in _GAZE] if has_gaze else None
                        face = face_from_openface(T, R, g[:3] if g else None, g[3:] if g else None)
                    if has_nose:
                        nose = (num("x_30"), num("y_30"))
            except ValueError as e:
                raise RecordingError(f"{p}:{line_no}: not a number: {e}") from None
            out[frame] = OpenFaceRow(frame, ts, face, nose)
    except csv.Error as e:
        raise RecordingError(f"{p}: malformed CSV: {e}") from None
    return out
