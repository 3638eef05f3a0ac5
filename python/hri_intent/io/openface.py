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

from ..observations import FaceObservation, RecordingError, SourceStats, face_from_openface

__all__ = ["OpenFaceRow", "read_openface_csv"]

_OPENFACE_NEED = ("pose_Tx", "pose_Ty", "pose_Tz", "pose_Rx", "pose_Ry", "pose_Rz")
_GAZE = ("gaze_0_x", "gaze_0_y", "gaze_0_z", "gaze_1_x", "gaze_1_y", "gaze_1_z")


@dataclass(frozen=True)
class OpenFaceRow:
    frame: int  # 1-based, as OpenFace writes it
    timestamp_s: float
    face: FaceObservation | None  # None when success = 0 (a failed frame)
    nose_px: tuple[float, float] | None  # landmark 30 (nose tip) when the CSV has 2D landmarks


# A frame number or timestamp (s) beyond this is not one (a day at 10 kHz is 1e9 frames).
MAX_FRAME_NUMBER = 10**9
MAX_TIMESTAMP_S = 1e9


def _row(p: Path, line_no: int, row: list[str], col: dict[str, int], n_columns: int, n_read: int) -> OpenFaceRow:
    """One data row; RecordingError naming the file and line when it cannot be read."""
    if len(row) != n_columns:
        raise RecordingError(f"{p}:{line_no}: {len(row)} columns, header has {n_columns}")

    def num(name: str) -> float:
        try:
            return float(row[col[name]])
        except ValueError:
            raise RecordingError(f"{p}:{line_no}: {name} is not a number: {row[col[name]].strip()[:40]!r}") from None

    if "frame" in col:
        x = num("frame")
        if not (x.is_integer() and 0 <= x <= MAX_FRAME_NUMBER):  # NaN and inf too
            raise RecordingError(f"{p}:{line_no}: frame {x!r} is not a frame number (0..{MAX_FRAME_NUMBER})")
        frame = int(x)
    else:
        frame = n_read + 1
    ts = num("timestamp") if "timestamp" in col else float("nan")  # no column: no timestamp
    if "timestamp" in col and not abs(ts) <= MAX_TIMESTAMP_S:
        raise RecordingError(f"{p}:{line_no}: timestamp {ts!r} is not a time in seconds (|t| <= {MAX_TIMESTAMP_S:g})")
    ok = num("success") > 0 if "success" in col else True
    face = nose = None
    if ok:
        T = [num(c) for c in _OPENFACE_NEED[:3]]
        R = [num(c) for c in _OPENFACE_NEED[3:]]
        if np.all(np.isfinite(T + R)) and T[2] > 0:
            g = [num(c) for c in _GAZE] if all(c in col for c in _GAZE) else None
            face = face_from_openface(T, R, g[:3] if g else None, g[3:] if g else None)
        if "x_30" in col and "y_30" in col:
            x30, y30 = num("x_30"), num("y_30")
            nose = (x30, y30) if np.isfinite(x30) and np.isfinite(y30) else None  # None: placed by head position
    return OpenFaceRow(frame, ts, face, nose)


def read_openface_csv(path: str | Path, stats: SourceStats | None = None) -> dict[int, OpenFaceRow]:
    """An OpenFace 2 FeatureExtraction CSV by frame number (one face per file).

    Columns are found by name (the separator is ", "); rows with ``success``
    = 0 keep their frame with ``face=None``. A file that is not such a CSV
    (missing, not text, no header, columns missing) raises RecordingError
    naming it. A row that cannot be read (wrong column count, a value that is
    not a number, a frame that is not a frame number in 0..1e9, a timestamp
    not within 1e9 s) raises RecordingError naming the file and line, or with
    ``stats`` is a bad frame of it ("unreadable OpenFace row"; skipped and
    counted, ``stats.max_bad_in_row`` in a row stop the file).
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise RecordingError(f"OpenFace CSV not found: {p}") from None
    except UnicodeDecodeError as e:
        raise RecordingError(f"{p}: not a text file: {e}") from None
    except OSError as e:
        raise RecordingError(f"{p}: cannot read: {e.strerror or e}") from None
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
    out: dict[int, OpenFaceRow] = {}
    while True:
        try:
            row = next(reader)
        except StopIteration:
            break
        except csv.Error as e:
            error = RecordingError(f"{p}:{reader.line_num}: malformed CSV: {e}")
        else:
            if not row or all(not c.strip() for c in row):
                continue
            try:
                r = _row(p, reader.line_num, row, col, len(header), len(out))
            except RecordingError as e:
                error = e
            else:
                out[r.frame] = r
                if stats is not None:
                    stats.good_frame()
                continue
        if stats is None:
            raise error
        stats.bad_frame("unreadable OpenFace row", str(error))
    return out
