"""ROS images into the MediaPipe front end (shared by the ROS 1 topic and the
MCAP bag sources).

A message is duck-typed: ROS 1's genpy objects and the MCAP reader's
decoded ROS 2 messages have the same field names (sensor_msgs/Image:
encoding, height, width, step, data; CompressedImage: format, data;
CameraInfo: K in ROS 1, k in ROS 2, row-major 3 x 3).
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np

from ..observations import FrameSource, RecordingError, SourceStats
from ..vision.config import VisionConfig

__all__ = [
    "BadImage",
    "SUPPORTED_ENCODINGS",
    "camera_info_topic",
    "image_to_bgr",
    "camera_matrix_from_info",
    "make_front_end",
    "set_intrinsics",
    "front_end_frames",
    "close_front_end",
    "FrontEndImageSource",
    "TopicImageSource",
]

# sensor_msgs/image_encodings with 8-bit channels: channels and the order that
# turns them into BGR.
_ENCODINGS = {
    "bgr8": (3, [0, 1, 2]),
    "rgb8": (3, [2, 1, 0]),
    "bgra8": (4, [0, 1, 2]),
    "rgba8": (4, [2, 1, 0]),
    "8UC3": (3, [0, 1, 2]),
    "8UC4": (4, [0, 1, 2]),
    "mono8": (1, [0, 0, 0]),
    "8UC1": (1, [0, 0, 0]),
}
# 16-bit camera images, cut to their 8 high bits (the encoding's full range). 16UC1 is not among
# them: it is what depth cameras publish (mm), no picture of the people.
_ENCODINGS_16 = {
    "bgr16": (3, [0, 1, 2]),
    "rgb16": (3, [2, 1, 0]),
    "bgra16": (4, [0, 1, 2]),
    "rgba16": (4, [2, 1, 0]),
    "mono16": (1, [0, 0, 0]),
}
# YUV 4:2:2, 2 bytes a pixel: ROS's "yuv422" is UYVY order, "yuv422_yuy2" YUYV.
_ENCODINGS_YUV = {"yuv422": "UYVY", "uyvy": "UYVY", "yuv422_yuy2": "YUY2", "yuyv": "YUY2"}
SUPPORTED_ENCODINGS = (*_ENCODINGS, *_ENCODINGS_16, *_ENCODINGS_YUV)


log = logging.getLogger("hri_intent")


class BadImage(RecordingError):
    """An image message no BGR image can be made of; ``kind`` groups such faults
    for :meth:`SourceStats.bad_frame <hri_intent.observations.SourceStats.bad_frame>`."""

    def __init__(self, kind: str, detail: str):
        super().__init__(detail)
        self.kind = kind


def camera_info_topic(image_topic: str) -> str:
    """image_transport's layout: /cam/image_raw (or .../image_raw/compressed) -> /cam/camera_info."""
    parts = image_topic.rstrip("/").split("/")
    if parts[-1] == "compressed":
        parts = parts[:-1]
    return "/".join(parts[:-1] + ["camera_info"])


def image_to_bgr(msg: Any) -> np.ndarray:
    """A sensor_msgs Image (8-bit encodings: bgr8, rgb8, bgra8, rgba8, mono8,
    8UC1/3/4; 16-bit: bgr16, rgb16, bgra16, rgba16, mono16; YUV 4:2:2: yuv422 / uyvy,
    yuv422_yuy2 / yuyv) or CompressedImage (JPEG / PNG) as an (H, W, 3) BGR uint8
    array. :class:`BadImage` for an image it cannot be made of."""
    data = np.frombuffer(bytes(msg.data), np.uint8)
    if hasattr(msg, "format"):  # CompressedImage
        import cv2

        if data.size == 0:
            raise BadImage("empty image", f"a CompressedImage ({msg.format!r}) without data")
        try:
            img = cv2.imdecode(data, cv2.IMREAD_COLOR)
        except cv2.error:
            img = None
        if img is None or img.size == 0:
            raise BadImage("undecodable image", f"a CompressedImage ({msg.format!r}) that OpenCV cannot decode")
        return img
    h, w, step, encoding = int(msg.height), int(msg.width), int(msg.step), msg.encoding
    if h == 0 or w == 0:
        raise BadImage("empty image", f"a {w}x{h} image ({encoding})")
    if encoding in _ENCODINGS:
        (channels, order), dtype = _ENCODINGS[encoding], np.dtype(np.uint8)
    elif encoding in _ENCODINGS_16:
        (channels, order), dtype = _ENCODINGS_16[encoding], np.dtype(">u2" if msg.is_bigendian else "<u2")
    elif encoding in _ENCODINGS_YUV:
        channels, dtype = 2, np.dtype(np.uint8)
    else:
        raise BadImage(
            "image encoding", f"image encoding {encoding!r} not supported ({', '.join(SUPPORTED_ENCODINGS)})"
        )
    row_bytes = w * channels * dtype.itemsize
    if step < row_bytes or data.size < h * step:
        raise BadImage(
            "short image data",
            f"image {w}x{h} {encoding}: {data.size} bytes with step {step} is too short "
            f"({h * max(step, row_bytes)} needed)",
        )
    rows = data[: h * step].reshape(h, step)[:, :row_bytes]
    if encoding in _ENCODINGS_YUV:
        import cv2

        if w % 2:
            raise BadImage("image encoding", f"a {encoding} image {w} pixels wide (4:2:2 needs an even width)")
        code = cv2.COLOR_YUV2BGR_UYVY if _ENCODINGS_YUV[encoding] == "UYVY" else cv2.COLOR_YUV2BGR_YUY2
        return cv2.cvtColor(np.ascontiguousarray(rows).reshape(h, w, 2), code)
    pixels = np.ascontiguousarray(rows).view(dtype).reshape(h, w, channels)
    if dtype.itemsize == 2:
        pixels = (pixels >> 8).astype(np.uint8)
    return np.ascontiguousarray(pixels[:, :, order])


def camera_matrix_from_info(K: Sequence[float]) -> np.ndarray | None:
    """CameraInfo's K (9 numbers, row-major) as a 3 x 3 matrix; None for an
    uncalibrated camera (K all zero, as the message leaves it)."""
    m = np.asarray(K, float).reshape(3, 3)
    return m if m[0, 0] > 0 and m[1, 1] > 0 else None


def make_front_end(vision: VisionConfig | None = None, **options: Any) -> Any:
    """The MediaPipe front end the other sources use, with the settings ``vision`` (needs the vision extra;
    ``options``: the front end's deprecated keywords)."""
    from ..vision import MediaPipeFrontEnd

    return MediaPipeFrontEnd(vision, **options)


def set_intrinsics(front_end: Any, K: np.ndarray) -> None:
    """Give the front end the camera matrix (it overrides its own, from fov_deg or a calibration file)."""
    front_end.K_file = K


def front_end_frames(front_end: Any, images: Iterator[tuple[np.ndarray, float, int]]) -> Iterator[Any]:
    """(BGR image, t_s, index) through the front end into frames, in order."""
    for img, t, i in images:
        yield front_end.process(img, t, i)


def close_front_end(front_end: Any) -> None:
    """Release the MediaPipe graphs and the front end's worker threads."""
    close = getattr(front_end, "close", None)
    if close is not None:
        close()


class FrontEndImageSource(FrameSource):
    """ROS images through a front end into frames: the lifecycle the bag and the
    topic sources share. A subclass yields (BGR image, t_s, index) from
    ``_images`` and lets go of what it holds (subscribers) in
    ``_release_source``; the front end is closed once, when the frames run out
    or at ``close()`` (also when never iterated), whichever comes first."""

    def __init__(self, front_end: Any):
        self.front_end = front_end
        self._released = False
        super().__init__(self._run())

    def _images(self) -> Iterator[tuple[np.ndarray, float, int]]:
        raise NotImplementedError

    def _release_source(self) -> None:
        """What the subclass holds beside the front end (nothing by default)."""

    def _run(self) -> Iterator[Any]:
        try:
            yield from front_end_frames(self.front_end, self._images())
        finally:
            self._release()

    def _release(self) -> None:
        if not self._released:
            self._released = True
            self._release_source()
            close_front_end(self.front_end)

    def close(self) -> None:
        super().close()
        self._release()


class TopicImageSource(FrontEndImageSource):
    """A live image topic (ROS 1 or ROS 2) through a front end: what the two share. A subclass subscribes
    :meth:`_on_image` to the images (and sets ``K`` from the CameraInfo beside them), and says what an image's
    stamp is (``_stamp_s``, s since the epoch; 0 for an unstamped image) and whether its middleware still
    runs (``_running``).

    Only the newest image is kept (older ones are dropped and counted, as a live camera's are); a bad image
    is a bad frame. Time: the images' stamps (an unstamped image: its arrival), ``origin_s`` the first
    usable image's. The source ends ``idle_s`` after the last image; with ``reconnect`` it waits for the
    topic to speak again instead, saying so after 1, 3, 7, ... s of silence, at most every 30 s."""

    def __init__(self, topic: str, front_end: Any, stats: Any, idle_s: float, reconnect: bool):
        self.topic, self.idle_s, self.reconnect = topic, idle_s, reconnect
        self.stats = stats if stats is not None else SourceStats()
        self.origin_s: float | None = None
        self.K: np.ndarray | None = None
        self._cond = threading.Condition()
        self._slot: Any = None
        super().__init__(front_end)

    def _on_image(self, msg: Any) -> None:
        with self._cond:
            if self._slot is not None:
                self.stats.dropped += 1
            self._slot = msg
            self._cond.notify()

    def _stamp_s(self, msg: Any) -> float:
        raise NotImplementedError

    def _running(self) -> bool:
        return True

    def _waiting_note(self) -> str:
        return f"waiting for images on {self.topic}"

    def _images(self) -> Iterator[tuple[np.ndarray, float, int]]:
        i, last = 0, None
        start = time.monotonic()
        say_at_s, gap_s = 1.0, 2.0  # with reconnect: the silence (s) said next, and the gap after it
        log.info(self._waiting_note())
        while self._running():
            with self._cond:
                if self._slot is None:
                    self._cond.wait(timeout=0.2)
                msg, self._slot = self._slot, None
            if msg is None:
                silent_s = time.monotonic() - (start if last is None else last)
                if self.reconnect:
                    if silent_s >= say_at_s:
                        log.warning(f"no images on {self.topic} for {silent_s:.0f} s")
                        say_at_s, gap_s = say_at_s + gap_s, min(2 * gap_s, 30.0)
                elif last is not None and silent_s > self.idle_s:
                    log.info(f"no images on {self.topic} for {self.idle_s:g} s: the source ends")
                    return
                continue
            last, say_at_s, gap_s = time.monotonic(), 1.0, 2.0
            try:
                img = image_to_bgr(msg)
            except BadImage as e:
                self.stats.bad_frame(e.kind, f"{self.topic}: {e}")
                continue
            self.stats.good_frame()
            t_abs = self._stamp_s(msg) or time.time()  # an unstamped image: its arrival
            if self.origin_s is None:
                self.origin_s = t_abs
            if self.K is not None:
                set_intrinsics(self.front_end, self.K)
            self.stats.frames += 1
            yield img, t_abs - self.origin_s, i
            i += 1
