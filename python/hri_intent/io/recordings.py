"""Readers for the thesis CSV recordings (OpenPose BODY_25 per frame).

A recording CSV has the columns ``[people/]pose_keypoints_2d/0..74`` (25 joints
x (x_px, y_px, confidence)), optionally ``target`` or ``classification`` (per-frame label) and
``time`` (seconds); other columns (face, hands, ``people/person_id/0``) are
ignored. A missing joint is written ``0,0,0``.

Any thesis CSV may be gzip'ed (``x.csv.gz``, as in the repository's
``data/thesis``): :func:`open_text` opens either form, and a file asked for as
``x.csv`` is found as ``x.csv.gz`` when only that exists; :func:`csv_files`
lists a folder's CSVs by these plain names, so file stems and the source names
in reports do not depend on the compression.
"""

from __future__ import annotations

import csv
import gzip
import io
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np

from ..observations import RecordingError

__all__ = ["RecordingError", "Recording", "read_thesis_recording", "THESIS_FPS", "open_text", "csv_files"]

THESIS_FPS = 10.0  # OpenPose rate of the thesis recordings when no time column exists
_POSE = "pose_keypoints_2d/"


def open_text(path: str | Path) -> TextIO:
    """Open a CSV as UTF-8 text (for the csv module: no newline translation).

    ``x.csv.gz`` is decompressed whole here (thesis files are a few MB), so a
    damaged one fails now as a RecordingError naming it; ``x.csv`` that does
    not exist is read from ``x.csv.gz`` if that does.
    """
    p = Path(path)
    if not p.name.endswith(".gz") and not p.exists() and p.with_name(p.name + ".gz").is_file():
        p = p.with_name(p.name + ".gz")
    if not p.name.endswith(".gz"):
        return p.open(encoding="utf-8", newline="")
    raw = p.read_bytes()
    try:
        return io.StringIO(gzip.decompress(raw).decode("utf-8"), newline="")
    except (gzip.BadGzipFile, EOFError, zlib.error) as e:
        raise RecordingError(f"{p}: damaged gzip file: {e}") from None
    except UnicodeDecodeError as e:
        raise RecordingError(f"{p}: not a text file: {e}") from None


def csv_files(folder: str | Path, pattern: str) -> list[Path]:
    """The files of ``folder`` matching ``pattern`` (a glob ending in ``.csv``),
    plain or gzip'ed, sorted, each named without its ``.gz`` (see open_text)."""
    root = Path(folder)
    found = {f.with_name(f.name.removesuffix(".gz")) for f in [*root.glob(pattern), *root.glob(pattern + ".gz")]}
    return sorted(found)


@dataclass(frozen=True)
class Recording:
    path: str
    joints: np.ndarray  # (n_frames, 25, 3): x_px, y_px, confidence; missing = (0, 0, 0)
    time_s: np.ndarray  # (n_frames,) seconds; 1 / THESIS_FPS steps when the file has no time column
    target: np.ndarray | None  # (n_frames,) int labels when the file has a target column
    has_time: bool

    def __len__(self) -> int:
        return int(self.joints.shape[0])


def read_thesis_recording(path: str | Path) -> Recording:
    p = Path(path)
    try:
        f = open_text(p)
    except FileNotFoundError:
        raise RecordingError(f"recording not found: {p}") from None
    with f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise RecordingError(f"{p}: empty file (no header)") from None
        except (csv.Error, UnicodeDecodeError) as e:
            raise RecordingError(f"{p}: not a CSV file: {e}") from None
        index = {name.strip(): i for i, name in enumerate(header)}
        # Some exports drop the "people/" prefix: match on the key name.
        by_key = {name.strip().removeprefix("people/"): i for i, name in enumerate(header)}
        try:
            cols = [by_key[f"{_POSE}{i}"] for i in range(75)]
        except KeyError as e:
            raise RecordingError(
                f"{p}: missing column {e.args[0]!r}; expected [people/]{_POSE}0..74 (OpenPose BODY_25)"
            ) from None
        t_col = index.get("time")
        y_col = index.get("target", index.get("classification"))
        need = max([*cols, t_col or 0, y_col or 0])
        rows, times, targets = [], [], []
        try:
            for line_no, row in enumerate(reader, start=2):
                if not row or all(not c.strip() for c in row):
                    continue
                if len(row) <= need:
                    raise RecordingError(f"{p}:{line_no}: {len(row)} columns, header has {len(header)}")
                try:
                    rows.append([float(row[c]) for c in cols])
                    if t_col is not None:
                        times.append(float(row[t_col]))
                    if y_col is not None:
                        targets.append(int(float(row[y_col])))
                except ValueError as e:
                    raise RecordingError(f"{p}:{line_no}: not a number: {e}") from None
        except csv.Error as e:
            raise RecordingError(f"{p}: malformed CSV: {e}") from None
    if not rows:
        raise RecordingError(f"{p}: recording has no frames")
    joints = np.asarray(rows, dtype=np.float64).reshape(-1, 25, 3)
    time_s = np.asarray(times, dtype=np.float64) if t_col is not None else np.arange(len(rows)) / THESIS_FPS
    target = np.asarray(targets, dtype=np.int64) if y_col is not None else None
    return Recording(str(p), joints, time_s, target, t_col is not None)
