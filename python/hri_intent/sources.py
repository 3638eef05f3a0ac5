"""Frame sources: everything the live system reads becomes one :class:`Frame`.

* a thesis CSV recording (one person, no face);
* an OpenPose ``--write_json`` folder, optionally with an OpenFace 2
  FeatureExtraction CSV for the face (matched by frame number: OpenFace's
  ``frame`` is 1-based, the i-th JSON file in name order is frame i + 1);
* a camera index, a video file or a folder of images, through the MediaPipe
  front end (``pip install hri_intent[vision]``; see :mod:`hri_intent.vision`).

Conventions: time in seconds from the start of the source; image size in
pixels; joints BODY_25 (x_px, y_px, confidence), a missing joint (0, 0, 0);
faces in the camera frame (x right, y down, z forward, metres).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

import numpy as np

from .detector import FaceObservation, PersonObservation, face_from_openface
from .recordings import RecordingError, read_thesis_recording

__all__ = ["Frame", "SourceStats", "thesis_csv_frames", "openpose_frames", "read_openface_csv", "open_source",
           "IMAGE_SUFFIXES", "VIDEO_SUFFIXES"]

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp")
VIDEO_SUFFIXES = (".mp4", ".avi", ".mov", ".mkv", ".webm", ".m4v", ".mpg", ".mpeg")
THESIS_IMAGE_SIZE = (640, 480)  # the thesis camera (px)


@dataclass(frozen=True)
class Frame:
    t_s: float  # seconds since the start of the source
    image_size: tuple[int, int]  # (width, height) px
    people: tuple[PersonObservation, ...]  # in no particular order: ids come from the tracker
    index: int = 0
    image: np.ndarray | None = None  # BGR uint8 (camera / video / images only)


@dataclass
class SourceStats:
    """What a source skipped, counted (reported at the end of a run)."""

    frames: int = 0
    skipped: list[str] = field(default_factory=list)  # one message per unreadable frame / file
    dropped: int = 0  # live sources: frames dropped because processing fell behind
    faces_failed: int = 0  # OpenFace rows with success = 0


def _present(j: np.ndarray) -> bool:
    return bool(np.any((j[:, 0] != 0) | (j[:, 1] != 0)))


def thesis_csv_frames(path: str | Path, stats: SourceStats | None = None) -> Iterator[Frame]:
    """A thesis recording as frames; an all-zero row is a frame with nobody in it."""
    rec = read_thesis_recording(path)
    for i, (t, j) in enumerate(zip(rec.time_s, rec.joints)):
        if stats is not None:
            stats.frames += 1
        people = (PersonObservation(joints=j.copy()),) if _present(j) else ()
        yield Frame(float(t), THESIS_IMAGE_SIZE, people, i)


# ------------------------------------------------------------------ OpenFace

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

            def num(name: str) -> float:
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


def _attach_face(people: list[np.ndarray], row: OpenFaceRow | None, fx: float, size: tuple[int, int]) -> list[PersonObservation]:
    """The face goes to the person whose nose is nearest the face (OpenFace
    tracks one face): its landmark 30 when present, else the projection of the
    head position with focal length ``fx`` px and the principal point at the
    image centre."""
    obs = [PersonObservation(joints=j) for j in people]
    if row is None or row.face is None or not people:
        return obs
    if row.nose_px is not None:
        at = np.asarray(row.nose_px, float)
    else:
        X = row.face.head_position_m
        at = np.array([fx * X[0] / X[2] + size[0] / 2, fx * X[1] / X[2] + size[1] / 2])
    best, best_d = -1, np.inf
    for k, j in enumerate(people):
        pts = [j[i, :2] for i in (0, 15, 16, 17, 18, 1) if j[i, 0] != 0 or j[i, 1] != 0]
        if not pts:
            continue
        d = float(np.hypot(*(pts[0] - at)))
        if d < best_d:
            best, best_d = k, d
    if best >= 0:
        obs[best] = PersonObservation(face=row.face, joints=people[best])
    return obs


def openpose_frames(folder: str | Path, fps: float = 30.0, openface_csv: str | Path | None = None,
                    image_size: tuple[int, int] = THESIS_IMAGE_SIZE, fx: float = 500.0,
                    stats: SourceStats | None = None, match: str = "frame") -> Iterator[Frame]:
    """An OpenPose folder as frames (unreadable files are skipped and counted in ``stats``).

    ``match``: how OpenFace rows meet OpenPose frames: ``"frame"`` (OpenFace
    frame number = file index + 1) or ``"timestamp"`` (the OpenFace row whose
    ``timestamp`` is nearest the frame's time index / fps, within half a frame).
    """
    from .openpose import read_openpose_folder

    if match not in ("frame", "timestamp"):
        raise ValueError(f"match must be 'frame' or 'timestamp', got {match!r}")
    frames, errors = read_openpose_folder(folder, fps=fps, on_error="skip")
    faces = read_openface_csv(openface_csv) if openface_csv is not None else {}
    if match == "timestamp" and faces:
        rows = sorted((r for r in faces.values() if np.isfinite(r.timestamp_s)), key=lambda r: r.timestamp_s)
        ts = np.array([r.timestamp_s for r in rows])
        by_index = {}
        for f in frames:
            k = int(np.searchsorted(ts, f.t))
            near = [i for i in (k - 1, k) if 0 <= i < len(ts)]  # the rows on either side of t
            best = min(near, key=lambda i: abs(ts[i] - f.t)) if near else None
            if best is not None and abs(ts[best] - f.t) <= 0.5 / fps:
                by_index[f.index + 1] = rows[best]
        faces = by_index
    if stats is not None:
        stats.skipped.extend(errors)
        stats.faces_failed += sum(1 for r in faces.values() if r.face is None)
    for f in frames:
        if stats is not None:
            stats.frames += 1
        people = [j for j in f.people if _present(j)]
        yield Frame(f.t, image_size, tuple(_attach_face(people, faces.get(f.index + 1), fx, image_size)), f.index)


def open_source(spec: str | Path, *, fps: float = 30.0, openface_csv: str | Path | None = None,
                openface_match: str = "frame", stats: SourceStats | None = None, **vision_options) -> Iterator[Frame]:
    """Frames from whatever ``spec`` names: a camera index ("0"), a video
    file, a folder of images, an OpenPose JSON folder or a thesis CSV."""
    s = str(spec)
    if s.isdigit():
        from .vision import camera_frames

        return camera_frames(int(s), stats=stats, **vision_options)
    p = Path(s)
    if p.is_dir():
        if any(p.glob("*.json")):
            return openpose_frames(p, fps=fps, openface_csv=openface_csv, stats=stats, match=openface_match)
        if any(f.suffix.lower() in IMAGE_SUFFIXES for f in p.iterdir()):
            from .vision import image_folder_frames

            return image_folder_frames(p, fps=fps, stats=stats, **vision_options)
        raise RecordingError(f"{p}: a folder with neither OpenPose *.json files nor images")
    if not p.exists() and not p.with_name(p.name + ".gz").is_file():  # x.csv may be stored as x.csv.gz
        raise RecordingError(f"source not found: {p}")
    if p.name.lower().endswith((".csv", ".csv.gz")):
        return thesis_csv_frames(p, stats=stats)
    if p.suffix.lower() in VIDEO_SUFFIXES or p.suffix.lower() in IMAGE_SUFFIXES:
        from .vision import video_frames

        return video_frames(p, stats=stats, **vision_options)
    raise RecordingError(f"{p}: unknown source type (expected a camera index, video, image folder, "
                         "OpenPose JSON folder or thesis CSV)")
