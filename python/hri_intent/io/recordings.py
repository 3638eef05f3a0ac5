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
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np

from ..body25 import sanitize_joints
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


# A time (s) farther than this from 0 is not a recording's time (1e9 s is 31 years).
MAX_TIME_S = 1e9


@dataclass(frozen=True)
class _Row:
    joints: np.ndarray  # (25, 3) as written (not sanitized)
    time_s: float | None  # None: the file has no time column
    target: int | None  # None: the file has no target column


def _thesis_rows(path: str | Path) -> Iterator[_Row | RecordingError]:
    """Each data row of a thesis CSV in file order, or the error that keeps it from being read (wrong
    column count, a value that is not a number, a time not within MAX_TIME_S, a target that is not an
    integer). A file that is not such a CSV raises RecordingError naming it (at the first ``next``)."""
    p = Path(path)
    try:
        f = open_text(p)
    except FileNotFoundError:
        raise RecordingError(f"recording not found: {p}") from None
    except OSError as e:
        raise RecordingError(f"{p}: cannot read: {e.strerror or e}") from None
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
        while True:
            try:
                row = next(reader)
            except StopIteration:
                return
            except csv.Error as e:
                yield RecordingError(f"{p}:{reader.line_num}: malformed CSV: {e}")
                continue
            except UnicodeDecodeError as e:
                raise RecordingError(f"{p}: not a text file: {e}") from None
            line_no = reader.line_num
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) <= need:
                yield RecordingError(f"{p}:{line_no}: {len(row)} columns, header has {len(header)}")
                continue
            try:
                joints = np.array([float(row[c]) for c in cols]).reshape(25, 3)
                t = float(row[t_col]) if t_col is not None else None
                y = float(row[y_col]) if y_col is not None else None
            except ValueError as e:
                yield RecordingError(f"{p}:{line_no}: not a number: {e}")
                continue
            if t is not None and not abs(t) <= MAX_TIME_S:  # NaN too
                yield RecordingError(f"{p}:{line_no}: time {t!r} is not a time in seconds (|t| <= {MAX_TIME_S:g})")
                continue
            if y is not None and not (y.is_integer() and abs(y) < 2**31):
                yield RecordingError(f"{p}:{line_no}: target {y!r} is not an integer label")
                continue
            yield _Row(joints, t, None if y is None else int(y))


def read_thesis_recording(path: str | Path) -> Recording:
    """A thesis CSV recording whole; RecordingError naming the file (and line) for anything malformed,
    a row that cannot be read included (:func:`hri_intent.io.sources.thesis_csv_frames` skips those).
    Untrustworthy joints are missing (:func:`~hri_intent.body25.sanitize_joints`)."""
    p = Path(path)
    rows = list(_thesis_rows(p))
    bad = next((r for r in rows if isinstance(r, RecordingError)), None)
    if bad is not None:
        raise bad
    if not rows:
        raise RecordingError(f"{p}: recording has no frames")
    has_time = rows[0].time_s is not None
    joints = sanitize_joints(np.stack([r.joints for r in rows]))
    time_s = np.array([r.time_s for r in rows]) if has_time else np.arange(len(rows)) / THESIS_FPS
    target = np.array([r.target for r in rows], dtype=np.int64) if rows[0].target is not None else None
    return Recording(str(p), joints, time_s, target, has_time)
