"""Camera, video and image-folder sources through the MediaPipe front end.

Each yields :class:`~hri_intent.observations.Frame` objects with the image
attached (BGR uint8); time in seconds from the start of the source. Each runs
the ``front_end`` given, or opens (and closes) its own from ``vision`` (a
:class:`~hri_intent.vision.config.VisionConfig`; default ``VisionConfig()``;
``**options``: the front end's deprecated keywords).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from ..observations import IMAGE_SUFFIXES, Frame, RecordingError, SourceStats
from .config import VisionConfig
from .front_end import MediaPipeFrontEnd, _mediapipe

__all__ = ["video_frames", "still_frames", "image_folder_frames", "camera_frames", "video_fps"]


def _run(fe, images: Iterator[tuple[np.ndarray, float, int]]) -> Iterator[Frame]:
    for img, t, i in images:
        yield fe.process(img, t, i)


def _close_own(fe, given) -> None:
    """Close the front end a source opened itself (not one the caller passed in)."""
    if given is None:
        fe.close()


def video_frames(
    path: str | Path, stats: SourceStats | None = None, front_end=None, vision: VisionConfig | None = None, **options
) -> Iterator[Frame]:
    """Every frame of a video file (or one image), time from the file's frame rate."""
    _mediapipe()  # the vision extra, or a one-line VisionUnavailable
    import cv2

    p = Path(path)
    fe = front_end or MediaPipeFrontEnd(vision, **options)  # closed below when made here
    if p.suffix.lower() in IMAGE_SUFFIXES:
        img = cv2.imread(str(p))
        if img is None:
            raise RecordingError(f"{p}: not a readable image")
        try:
            yield from _run(fe, iter([(img, 0.0, 0)]))
        finally:
            _close_own(fe, front_end)
        return
    cap = cv2.VideoCapture(str(p))
    if not cap.isOpened():
        raise RecordingError(f"{p}: OpenCV cannot open this video")
    if (
        stats is not None and cap.get(cv2.CAP_PROP_FRAME_COUNT) > 0
    ):  # the container's count (an estimate for some codecs)
        stats.total_frames = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
    fps = cap.get(cv2.CAP_PROP_FPS) or 30.0
    if not (0 < fps < 1000):
        fps = 30.0
    read = [0]

    def images():
        while True:
            ok, img = cap.read()
            if not ok:
                return  # the end of the file (or a broken tail): stop cleanly
            if stats is not None:
                stats.frames += 1
            yield img, read[0] / fps, read[0]
            read[0] += 1

    try:
        yield from _run(fe, images())
    finally:
        cap.release()
        _close_own(fe, front_end)
    if read[0] == 0:
        raise RecordingError(f"{p}: the video has no readable frame")


def still_frames(
    path: str | Path,
    duration_s: float = 3.0,
    fps: float = 30.0,
    stats: SourceStats | None = None,
    front_end=None,
    vision: VisionConfig | None = None,
    **options,
) -> Iterator[Frame]:
    """One image played as a video: the same image ``duration_s`` seconds long at ``fps``."""
    _mediapipe()  # the vision extra, or a one-line VisionUnavailable
    import cv2

    p = Path(path)
    img = cv2.imread(str(p))
    if img is None:
        raise RecordingError(f"{p}: not a readable image")
    fe = front_end or MediaPipeFrontEnd(vision, **options)  # closed below when made here
    n = max(1, int(round(duration_s * fps)))
    if stats is not None:
        stats.frames += n
    try:
        yield from _run(fe, ((img, i / fps, i) for i in range(n)))
    finally:
        _close_own(fe, front_end)


def video_fps(path: str | Path, default: float = 30.0) -> float:
    """A video file's frame rate (``default`` when the file does not say or says nonsense)."""
    import cv2

    cap = cv2.VideoCapture(str(path))
    fps = cap.get(cv2.CAP_PROP_FPS) if cap.isOpened() else 0.0
    cap.release()
    return fps if 0 < fps < 1000 else default


def frame_width(path: str | Path) -> int:
    """The width (px) of a video's frames or of an image."""
    import cv2

    if Path(path).suffix.lower() in IMAGE_SUFFIXES:
        img = cv2.imread(str(path))
        if img is None:
            raise RecordingError(f"{path}: not a readable image")
        return int(img.shape[1])
    cap = cv2.VideoCapture(str(path))
    w = int(cap.get(cv2.CAP_PROP_FRAME_WIDTH)) if cap.isOpened() else 0
    cap.release()
    if w <= 0:
        raise RecordingError(f"{path}: OpenCV cannot open this video")
    return w


def image_folder_frames(
    folder: str | Path,
    fps: float = 30.0,
    stats: SourceStats | None = None,
    front_end=None,
    vision: VisionConfig | None = None,
    **options,
) -> Iterator[Frame]:
    """The images of a folder in name order, ``1 / fps`` seconds apart; unreadable ones skipped and counted."""
    _mediapipe()  # the vision extra, or a one-line VisionUnavailable
    import cv2

    fe = front_end or MediaPipeFrontEnd(vision, **options)  # closed below when made here
    files = sorted(f for f in Path(folder).iterdir() if f.suffix.lower() in IMAGE_SUFFIXES)
    if stats is not None:
        stats.total_frames = len(files)
    read = [0]

    def images():
        for i, f in enumerate(files):
            img = cv2.imread(str(f))
            if img is None:
                if stats is not None:
                    stats.skipped.append(f"{f}: not a readable image")
                continue
            if stats is not None:
                stats.frames += 1
            read[0] += 1
            yield img, i / fps, i

    try:
        yield from _run(fe, images())
    finally:
        _close_own(fe, front_end)
    if read[0] == 0:
        raise RecordingError(f"{folder}: none of its {len(files)} image files is a readable image")


def camera_frames(
    index: int | str,
    stats: SourceStats | None = None,
    front_end=None,
    max_s: float | None = None,
    vision: VisionConfig | None = None,
    **options,
) -> Iterator[Frame]:
    """A live camera (device index) or stream (an OpenCV URL such as rtsp://...).
    A grabber thread keeps only the newest image: when the processing falls
    behind, older images are dropped (counted in ``stats.dropped``), never
    queued. A camera that stops delivering for 2 s ends the source; time is
    seconds since the source opened."""
    _mediapipe()  # the vision extra, or a one-line VisionUnavailable
    import cv2

    fe = front_end or MediaPipeFrontEnd(vision, **options)  # closed below when made here
    cap = cv2.VideoCapture(index)
    if not cap.isOpened():
        raise RecordingError(f"camera {index}: cannot open it")
    lock = threading.Condition()
    slot: dict = {"img": None, "t": 0.0, "seq": 0, "alive": True}
    t_start = time.monotonic()

    def grab() -> None:
        while slot["alive"]:
            ok, img = cap.read()
            with lock:
                if not ok:
                    slot["alive"] = False
                else:
                    if slot["img"] is not None and stats is not None:
                        stats.dropped += 1
                    slot["img"], slot["t"], slot["seq"] = img, time.monotonic() - t_start, slot["seq"] + 1
                lock.notify()

    th = threading.Thread(target=grab, daemon=True)
    th.start()

    def images():
        i = 0
        while max_s is None or time.monotonic() - t_start < max_s:
            with lock:
                if slot["img"] is None and slot["alive"]:
                    lock.wait(timeout=2.0)
                img, t = slot["img"], slot["t"]
                slot["img"] = None
                if img is None:
                    return  # the camera disappeared or stalled
            if stats is not None:
                stats.frames += 1
            yield img, t, i
            i += 1

    try:
        yield from _run(fe, images())
    finally:
        slot["alive"] = False
        th.join(timeout=1.0)
        cap.release()
        _close_own(fe, front_end)
