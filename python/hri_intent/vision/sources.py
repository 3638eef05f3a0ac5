"""Camera, video and image-folder sources through the MediaPipe front end.

Each yields :class:`~hri_intent.observations.Frame` objects with the image
attached (BGR uint8); time in seconds from the start of the source. Each runs
the ``front_end`` given, or opens (and closes) its own from ``vision`` (a
:class:`~hri_intent.vision.config.VisionConfig`; default ``VisionConfig()``;
``**options``: the front end's deprecated keywords).

A frame a source cannot use (a video frame that does not decode, an image
that is not BGR uint8 (h, w, 3), an unreadable image file) is skipped and
counted with :meth:`~hri_intent.observations.SourceStats.bad_frame`.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from ..observations import IMAGE_SUFFIXES, Frame, RecordingError, SourceStats
from .config import VisionConfig
from .front_end import MediaPipeFrontEnd, _mediapipe, image_fault

__all__ = ["STILL_FPS", "video_frames", "still_frames", "image_folder_frames", "camera_frames", "video_fps"]

_log = logging.getLogger("hri_intent")

_MIN_FPS, _MAX_FPS = 1.0, 240.0  # a container's frame rate outside these is a broken header, not a video's rate
_FPS_PROBE_FRAMES = 5  # frames read ahead to measure a video's rate from their timestamps
STILL_FPS = 30.0  # the rate a still image plays at (open_source, ``run --still-s``)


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
    """Every frame of a video file (or one image), ``index / fps`` seconds, ``fps`` as
    :func:`video_fps` gives it (a container's rate outside 1-240 FPS replaced, with a
    warning). A frame that does not decode or is unusable is a bad frame; a file that
    ends well before its container's frame count is warned about (truncated or corrupt)."""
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
        _close_own(fe, front_end)
        raise RecordingError(f"{p}: OpenCV cannot open this video")
    stats = stats if stats is not None else SourceStats()
    count = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))  # the container's count (an estimate for some codecs); <= 0: unknown
    if count > 0:
        stats.total_frames = count
    fps, container_fps, measured_fps, ahead = _frame_rate(cap)
    if fps != container_fps:
        _log.warning(f"{p}: {_rate_note(container_fps, fps, measured_fps)}")
    last_read = [-1]  # the index of the last frame read

    def reads():  # (ok, image) per read, the frames read ahead first
        yield from ((ok, img) for ok, img, _ in ahead)
        while True:
            yield cap.read()

    def images():
        # A failed read with frames still to come (by the container's count) is an undecodable
        # frame when a frame follows; failed reads up to the count, or max_bad_in_row of them
        # in a row, are the file's end.
        failed = 0
        for i, (ok, img) in enumerate(reads()):
            if not ok:
                failed += 1
                if i + 1 >= count or failed >= stats.max_bad_in_row:
                    return
                continue
            for k in range(i - failed, i):
                stats.bad_frame("undecodable video frame", f"{p}: frame {k} cannot be decoded")
            failed = 0
            last_read[0] = i
            fault = image_fault(img)
            if fault:
                stats.bad_frame("unusable video frame", f"{p}: frame {i} is {fault}")
                continue
            stats.frames += 1
            stats.good_frame()
            yield img, i / fps, i

    frames_before = stats.frames
    try:
        yield from _run(fe, images())
    finally:
        cap.release()
        _close_own(fe, front_end)
    if stats.frames == frames_before:
        raise RecordingError(f"{p}: the video has no readable frame")
    n = last_read[0] + 1
    if count > 0 and n < count - max(2, count // 100):  # a count estimated from the duration is off by a frame or two
        _log.warning(f"{p}: ended after {n} of {count} frames (truncated or corrupt?)")


def _frame_rate(cap, default: float = 30.0) -> tuple[float, float, float | None, list]:
    """(the rate to use, the container's, the one measured or None, the frames read to measure it).

    A container's rate outside 1-240 FPS is replaced by the rate of the first
    frames' timestamps (CAP_PROP_POS_MSEC) when that one is inside, else by ``default``;
    the frames read for it, (ok, image, stamp ms) each, are the video's first."""
    import cv2

    container = cap.get(cv2.CAP_PROP_FPS)
    if _MIN_FPS <= container <= _MAX_FPS:
        return container, container, None, []
    ahead = []
    for _ in range(_FPS_PROBE_FRAMES):
        ok, img = cap.read()
        ahead.append((ok, img, cap.get(cv2.CAP_PROP_POS_MSEC)))
    stamped = [(i, ms) for i, (ok, _, ms) in enumerate(ahead) if ok]
    measured = None
    if len(stamped) >= 2 and stamped[-1][1] > stamped[0][1]:
        measured = (stamped[-1][0] - stamped[0][0]) * 1000.0 / (stamped[-1][1] - stamped[0][1])
    fps = measured if measured is not None and _MIN_FPS <= measured <= _MAX_FPS else default
    return fps, container, measured, ahead


def _rate_note(container: float, fps: float, measured: float | None) -> str:
    said = f"says {container:g} FPS" if container > 0 else "gives no frame rate"
    if measured is not None and fps == measured:
        return (
            f"the container {said} (outside {_MIN_FPS:g}-{_MAX_FPS:g}); using {fps:.4g} FPS from the frames' timestamps"
        )
    stamps = f"; the frames' timestamps say {measured:.4g} FPS" if measured is not None else ""
    return f"the container {said} (outside {_MIN_FPS:g}-{_MAX_FPS:g}){stamps}; using the default {fps:g} FPS"


def still_frames(
    path: str | Path,
    duration_s: float = 3.0,
    fps: float = 30.0,
    stats: SourceStats | None = None,
    front_end=None,
    vision: VisionConfig | None = None,
    **options,
) -> Iterator[Frame]:
    """One image played as a video: the same image ``duration_s`` seconds long at ``fps`` (at least one
    frame), each frame through the front end, so a person in a photo can engage (engagement needs
    ``engagement.engage_after_s`` of evidence) like a person standing still. An image that is not
    BGR uint8 (h, w, 3) raises RecordingError."""
    _mediapipe()  # the vision extra, or a one-line VisionUnavailable
    import cv2

    if not (0 < duration_s < math.inf and 0 < fps <= _MAX_FPS):
        raise ValueError(f"a still plays for a duration > 0 s at 0-{_MAX_FPS:g} FPS, got {duration_s} s, {fps} FPS")
    p = Path(path)
    img = cv2.imread(str(p))
    if img is None:
        raise RecordingError(f"{p}: not a readable image")
    fault = image_fault(img)
    if fault:
        raise RecordingError(f"{p}: the image is {fault}")
    stats = stats if stats is not None else SourceStats()
    n = max(1, int(round(duration_s * fps)))
    stats.total_frames = n
    fe = front_end or MediaPipeFrontEnd(vision, **options)  # closed below when made here

    def images():
        for i in range(n):
            stats.frames += 1
            stats.good_frame()
            yield img, i / fps, i

    try:
        yield from _run(fe, images())
    finally:
        _close_own(fe, front_end)


def video_fps(path: str | Path, default: float = 30.0) -> float:
    """A video file's frame rate: the container's, or when that is outside 1-240 FPS the
    rate of its frames' timestamps, or ``default`` (the rule :func:`video_frames` times frames by)."""
    import cv2

    cap = cv2.VideoCapture(str(path))
    try:
        return _frame_rate(cap, default)[0] if cap.isOpened() else default
    finally:
        cap.release()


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
    stats = stats if stats is not None else SourceStats()
    stats.total_frames = len(files)
    read = [0]

    def images():
        for i, f in enumerate(files):
            img = cv2.imread(str(f))
            if img is None:
                stats.bad_frame("unreadable image", f"{f}: not a readable image")
                continue
            stats.frames += 1
            stats.good_frame()
            read[0] += 1
            yield img, i / fps, i

    try:
        yield from _run(fe, images())
    finally:
        _close_own(fe, front_end)
    if read[0] == 0:
        raise RecordingError(f"{folder}: none of its {len(files)} image files is a readable image")


_LOST_AFTER_FAILS = 5  # failed reads in a row that make a camera lost (one or two are a glitch: bad frames)
_LOST_AFTER_S = 2.0  # or failed reads this long after its last frame (a read that blocks until a timeout)
_RETRY_S = 0.05  # the wait between failed reads before the camera counts as lost
_FIRST_FRAME_S = 10.0  # how long a camera may take to its first frame (exposure, a stream's connection)
_REOPEN_DELAYS_S = (0.5, 1.0, 2.0, 4.0, 8.0, 10.0)  # the waits before reopening a lost camera; the last repeats


def camera_frames(
    index: int | str,
    stats: SourceStats | None = None,
    front_end=None,
    max_s: float | None = None,
    vision: VisionConfig | None = None,
    reconnect: bool = False,
    capture_factory=None,
    **options,
) -> Iterator[Frame]:
    """A live camera (device index) or stream (an OpenCV URL such as rtsp://...).
    A grabber thread keeps only the newest image: when the processing falls
    behind, older images are dropped (counted in ``stats.dropped``), never
    queued. Time is seconds since the source opened.

    A camera whose reads fail 5 times in a row (or for 2 s; no frame for 2 s, or
    10 s before the first) is lost: it raises RecordingError ("camera 0 stopped
    delivering frames") after the frames before, or with ``reconnect`` is
    released and reopened after 0.5, 1, 2, 4, 8, then every 10 s until it
    delivers again (logged once per outage). Fewer failed reads in a row are bad
    frames. ``capture_factory(index)`` opens the capture (cv2.VideoCapture)."""
    _mediapipe()  # the vision extra, or a one-line VisionUnavailable
    import cv2

    open_capture = capture_factory or cv2.VideoCapture
    stats = stats if stats is not None else SourceStats()
    cap = open_capture(index)
    if not cap.isOpened():
        cap.release()
        raise RecordingError(f"camera {index}: cannot open it")
    try:
        fe = front_end or MediaPipeFrontEnd(vision, **options)  # closed below when made here
    except BaseException:
        cap.release()
        raise
    cond = threading.Condition()
    # the newest image, when it was grabbed, the failed reads before it, and whether the camera is lost
    slot: dict = {"img": None, "t": 0.0, "failed": 0, "lost": False, "error": ""}
    stop = threading.Event()
    t_start = time.monotonic()

    def grab() -> None:
        # The thread owns the capture (it releases it): a read may block past the source's close.
        nonlocal cap
        fails, last_ok, outage, reopened = 0, time.monotonic(), False, 0
        try:
            while not stop.is_set():
                ok, img = cap.read()
                now = time.monotonic()
                if ok:
                    if outage:
                        _log.warning(f"camera {index} back after {now - last_ok:.1f} s")
                    with cond:
                        if slot["img"] is not None:
                            stats.dropped += 1
                        slot["img"], slot["t"] = img, now - t_start
                        slot["failed"] += 0 if outage else fails
                        cond.notify()
                    fails, last_ok, outage, reopened = 0, now, False, 0
                    continue
                fails += 1
                if not outage and fails < _LOST_AFTER_FAILS and now - last_ok < _LOST_AFTER_S:
                    stop.wait(_RETRY_S)
                    continue
                if not reconnect:
                    return
                if not outage:
                    _log.warning(f"camera {index} lost; reopening")
                    outage = True
                cap.release()
                if stop.wait(_REOPEN_DELAYS_S[min(reopened, len(_REOPEN_DELAYS_S) - 1)]):
                    return
                reopened += 1
                cap = open_capture(index)  # one that does not open fails its first read: the next wait
        except Exception as e:  # an OpenCV error: the camera is lost, the source says why
            slot["error"] = f" ({' '.join(str(e).split())})"
        finally:
            cap.release()
            with cond:  # no frame comes after this one
                slot["lost"] = True
                cond.notify()

    th = threading.Thread(target=grab, name=f"camera {index}", daemon=True)
    th.start()

    def images():
        i = 0
        while max_s is None or time.monotonic() - t_start < max_s:
            with cond:
                if slot["img"] is None and not slot["lost"]:
                    # with reconnect the grabber decides when the camera is lost; the wait ends
                    # in time for max_s
                    patience = 0.5 if reconnect else (_LOST_AFTER_S if i else _FIRST_FRAME_S)
                    if not cond.wait(timeout=patience) and not reconnect:
                        slot["lost"] = True  # a read that blocks: no frame and no failure
                img, t, failed, lost = slot["img"], slot["t"], slot["failed"], slot["lost"]
                slot["img"], slot["failed"] = None, 0
            for _ in range(failed):
                stats.bad_frame("failed camera read", f"camera {index}: a read failed (its frame is lost)")
            if img is None:
                if lost:
                    raise RecordingError(f"camera {index} stopped delivering frames{slot['error']}")
                continue
            fault = image_fault(img)
            if fault:
                stats.bad_frame("unusable camera frame", f"camera {index}: a frame is {fault}")
                continue
            stats.frames += 1
            stats.good_frame()
            yield img, t, i
            i += 1

    try:
        yield from _run(fe, images())
    finally:
        stop.set()
        th.join(timeout=1.0)
        _close_own(fe, front_end)
