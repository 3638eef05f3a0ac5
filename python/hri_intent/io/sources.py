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

from collections.abc import Iterator
from pathlib import Path

import numpy as np

from ..body25 import HEAD_JOINTS, Joint, present, sanitize_joints
from ..observations import (
    IMAGE_SUFFIXES,
    THESIS_IMAGE_SIZE,
    VIDEO_SUFFIXES,
    Frame,
    FrameSource,
    PersonObservation,
    RecordingError,
    SourceStats,
)
from ..vision.config import VisionConfig
from .openface import OpenFaceRow, read_openface_csv
from .openpose import openpose_files, read_openpose_file
from .recordings import THESIS_FPS, _thesis_rows

__all__ = ["thesis_csv_frames", "openpose_frames", "open_source"]


def thesis_csv_frames(path: str | Path, stats: SourceStats | None = None) -> Iterator[Frame]:
    """A thesis recording as frames; an all-zero row is a frame with nobody in it. A row that cannot be
    read (see :func:`~hri_intent.io.recordings.read_thesis_recording`; a time not within 1e9 s among them)
    is a bad frame of ``stats`` ("unreadable CSV row"): skipped, counted, and after ``stats.max_bad_in_row``
    in a row the source stops (TooManyBadFrames). Without a time column the i-th row is at i / THESIS_FPS."""
    rows = list(_thesis_rows(path))
    if not rows:
        raise RecordingError(f"{path}: recording has no frames")
    stats = stats if stats is not None else SourceStats()
    stats.total_frames = len(rows)
    for i, r in enumerate(rows):
        if isinstance(r, RecordingError):
            stats.bad_frame("unreadable CSV row", str(r))
            continue
        stats.good_frame()
        stats.frames += 1
        j = sanitize_joints(r.joints)
        people = (PersonObservation(joints=j),) if present(j).any() else ()
        # the thesis recordings hold skeletons only: no face channel (the body-only fallback)
        yield Frame(
            r.time_s if r.time_s is not None else i / THESIS_FPS, THESIS_IMAGE_SIZE, people, i, face_channel=False
        )


def _attach_face(
    people: list[np.ndarray], row: OpenFaceRow | None, fx: float, size: tuple[int, int]
) -> list[PersonObservation]:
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
        pts = [j[i, :2] for i in (*HEAD_JOINTS, Joint.NECK) if present(j, i)]
        if not pts:
            continue
        d = float(np.hypot(*(pts[0] - at)))
        if d < best_d:
            best, best_d = k, d
    if best >= 0:
        obs[best] = PersonObservation(face=row.face, joints=people[best])
    return obs


def openpose_frames(
    folder: str | Path,
    fps: float = 30.0,
    openface_csv: str | Path | None = None,
    image_size: tuple[int, int] = THESIS_IMAGE_SIZE,
    fx: float = 500.0,
    stats: SourceStats | None = None,
    match: str = "frame",
) -> Iterator[Frame]:
    """An OpenPose folder as frames, one per ``*.json`` file in name order (time: file index / fps).

    A file that cannot be read (:func:`~hri_intent.io.openpose.read_openpose_file`) is a bad frame of
    ``stats`` ("unreadable OpenPose file"), an OpenFace row that cannot be read one of its own
    ("unreadable OpenFace row"): skipped, counted, and after ``stats.max_bad_in_row`` in a row the source
    stops (TooManyBadFrames). ``match``: how OpenFace rows meet OpenPose frames: ``"frame"`` (OpenFace
    frame number = file index + 1) or ``"timestamp"`` (the OpenFace row whose ``timestamp`` is nearest the
    frame's time index / fps, within half a frame).
    """
    if match not in ("frame", "timestamp"):
        raise ValueError(f"match must be 'frame' or 'timestamp', got {match!r}")
    files = openpose_files(folder)
    if not (fps > 0):
        raise RecordingError("fps must be > 0")
    stats = stats if stats is not None else SourceStats()
    stats.total_frames = len(files)
    faces = read_openface_csv(openface_csv, stats=stats) if openface_csv is not None else {}
    stats.good_frame()  # a run of bad OpenFace rows ends with the file: the OpenPose files start their own
    if match == "timestamp" and faces:
        rows = sorted((r for r in faces.values() if np.isfinite(r.timestamp_s)), key=lambda r: r.timestamp_s)
        ts = np.array([r.timestamp_s for r in rows])
        by_index = {}
        for index in range(len(files)):
            t = index / fps
            k = int(np.searchsorted(ts, t))
            near = [i for i in (k - 1, k) if 0 <= i < len(ts)]  # the rows on either side of t
            best = min(near, key=lambda i: abs(ts[i] - t)) if near else None
            if best is not None and abs(ts[best] - t) <= 0.5 / fps:
                by_index[index + 1] = rows[best]
        faces = by_index
    stats.faces_failed += sum(1 for r in faces.values() if r.face is None)
    for index, f in enumerate(files):
        try:
            found = read_openpose_file(f)
        except RecordingError as e:
            stats.bad_frame("unreadable OpenPose file", str(e))
            continue
        stats.good_frame()
        stats.frames += 1
        people = [j for j in found if present(j).any()]
        yield Frame(
            index / fps,
            image_size,
            tuple(_attach_face(people, faces.get(index + 1), fx, image_size)),
            index,
            face_channel=openface_csv is not None,
        )


def open_source(
    spec: str | Path,
    *,
    fps: float = 30.0,
    openface_csv: str | Path | None = None,
    openface_match: str = "frame",
    stats: SourceStats | None = None,
    vision: VisionConfig | None = None,
    reconnect: bool = False,
    still_s: float = 3.0,
    **vision_options,
) -> FrameSource:
    """Frames from whatever ``spec`` names: a camera index ("0"), a video
    file, a still image, a folder of images, an OpenPose JSON folder or a
    thesis CSV; use it in a ``with`` block to close what it opens (see
    :class:`FrameSource`). Cameras, videos and images go through the MediaPipe
    front end with the settings ``vision`` (``vision_options``: its deprecated
    keywords). A still image plays ``still_s`` seconds at 30 FPS
    (:func:`~hri_intent.vision.sources.still_frames`), so a person in a photo is
    judged like a person standing there (engagement needs
    ``engagement.engage_after_s`` of evidence)."""
    s = str(spec)
    if s.isdigit():
        from ..vision.sources import camera_frames

        return FrameSource(camera_frames(int(s), stats=stats, vision=vision, reconnect=reconnect, **vision_options))
    p = Path(s)
    if p.is_dir():
        if any(p.glob("*.json")):
            return FrameSource(
                openpose_frames(p, fps=fps, openface_csv=openface_csv, stats=stats, match=openface_match)
            )
        if any(f.suffix.lower() in IMAGE_SUFFIXES for f in p.iterdir()):
            from ..vision.sources import image_folder_frames

            return FrameSource(image_folder_frames(p, fps=fps, stats=stats, vision=vision, **vision_options))
        raise RecordingError(f"{p}: a folder with neither OpenPose *.json files nor images")
    if not p.exists() and not p.with_name(p.name + ".gz").is_file():  # x.csv may be stored as x.csv.gz
        raise RecordingError(f"source not found: {p}")
    if p.name.lower().endswith((".csv", ".csv.gz")):
        return FrameSource(thesis_csv_frames(p, stats=stats))
    if p.suffix.lower() in IMAGE_SUFFIXES:
        from ..vision.sources import STILL_FPS, still_frames

        return FrameSource(
            still_frames(p, duration_s=still_s, fps=STILL_FPS, stats=stats, vision=vision, **vision_options)
        )
    if p.suffix.lower() in VIDEO_SUFFIXES:
        from ..vision.sources import video_frames

        return FrameSource(video_frames(p, stats=stats, vision=vision, **vision_options))
    raise RecordingError(
        f"{p}: unknown source type (expected a camera index, video, image folder, OpenPose JSON folder or thesis CSV)"
    )
