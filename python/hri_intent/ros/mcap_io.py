"""ROS 2 bags without a ROS 2 install: the :mod:`.topics` messages written to
an MCAP file in ROS 2's CDR encoding (``pip install 'hri_intent[mcap]'``:
``mcap`` and ``mcap-ros2-support``), and the images of a bag as a source.

The file holds each message's ROS 2 definition (schema ``pkg/msg/Type``,
encoding ``ros2msg``), so ``ros2 bag play``, Foxglove and the mcap tools read
it. A message's log time is its stamp (ns since the epoch).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

from ..observations import RecordingError
from . import RosUnavailable
from .images import FrontEndImageSource, camera_info_topic, camera_matrix_from_info, image_to_bgr, set_intrinsics
from .messages import ros2_msgdef
from .sink import MessageSink
from .topics import Message

log = logging.getLogger("hri_intent")

__all__ = ["McapSink", "read_messages", "BagImageSource", "ros2_name"]

IMAGE_TYPES = ("sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage")


def _mcap():
    try:
        import mcap.reader  # noqa: F401
        import mcap_ros2.decoder  # noqa: F401
        import mcap_ros2.writer  # noqa: F401
    except ImportError as e:
        raise RosUnavailable(
            "MCAP files need the mcap extra: pip install 'hri_intent[mcap]' (mcap, mcap-ros2-support)"
        ) from e


def ros2_name(msg_type: str) -> str:
    """ROS 1's ``pkg/Type`` as ROS 2 names it, ``pkg/msg/Type``."""
    pkg, name = msg_type.split("/")
    return f"{pkg}/msg/{name}"


class McapSink(MessageSink):
    """Writes every message to an MCAP file (ROS 2 CDR)."""

    def __init__(self, path: str | Path, **options):
        super().__init__(**options)
        _mcap()
        from mcap_ros2.writer import Writer

        self.path = Path(path)
        try:
            self._file = self.path.open("wb")
        except OSError as e:
            raise RecordingError(f"cannot write {self.path}: {e.strerror}") from None
        self._writer = Writer(self._file)
        self._schemas: dict[str, Any] = {}

    def write(self, message: Message, t_ns: int) -> None:
        schema = self._schemas.get(message.type)
        if schema is None:
            schema = self._schemas[message.type] = self._writer.register_msgdef(
                ros2_name(message.type), ros2_msgdef(message.type)
            )
        self._writer.write_message(message.topic, schema, message.fields, log_time=t_ns, publish_time=t_ns)

    def close(self) -> None:
        self._writer.finish()
        self._file.close()
        log.info(f"wrote {self.path}: {self.summary()}")


def read_messages(path: str | Path, topics: list[str] | None = None) -> Iterator[tuple[str, str, int, Any]]:
    """(topic, schema name, log time ns, decoded message) of an MCAP file, in log-time order."""
    _mcap()
    from mcap.exceptions import McapError
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    p = Path(path)
    try:
        with p.open("rb") as f:
            reader = make_reader(f, decoder_factories=[DecoderFactory()])
            for schema, channel, message, decoded in reader.iter_decoded_messages(topics=topics, log_time_order=True):
                yield channel.topic, schema.name if schema else "", message.log_time, decoded
    except FileNotFoundError:
        raise RecordingError(f"bag not found: {p}") from None
    except (McapError, ValueError, EOFError) as e:
        raise RecordingError(f"{p}: not a readable MCAP file: {e}") from None


def _topics(path: Path) -> dict[str, str]:
    """Topic -> schema name of an MCAP file (from its summary)."""
    from mcap.exceptions import McapError
    from mcap.reader import make_reader

    try:
        with path.open("rb") as f:
            summary = make_reader(f).get_summary()
    except FileNotFoundError:
        raise RecordingError(f"bag not found: {path}") from None
    except (McapError, ValueError, EOFError) as e:
        raise RecordingError(f"{path}: not a readable MCAP file: {e}") from None
    if summary is None:
        raise RecordingError(f"{path}: an MCAP file without a summary (not closed properly?)")
    return {
        c.topic: summary.schemas[c.schema_id].name if c.schema_id in summary.schemas else ""
        for c in summary.channels.values()
    }


class BagImageSource(FrontEndImageSource):
    """The images of one topic of a ROS 2 bag (MCAP) through a front end (made
    by ``make_front_end``) into frames; the intrinsics from the bag's CameraInfo beside the images
    (``.../camera_info``) when it has one. Time: the messages' log times,
    ``origin_s`` (s since the epoch) the first's. A context manager (as every
    source): the front end is closed at the end of the ``with`` block."""

    def __init__(self, path: str | Path, topic: str, make_front_end: Callable[[], Any], stats: Any = None):
        _mcap()
        self.path, self.topic, self.stats = Path(path), topic, stats
        topics = _topics(self.path)
        if topic not in topics:
            images = [t for t, s in topics.items() if s in IMAGE_TYPES]
            raise RecordingError(f"{self.path}: no topic {topic} (image topics: {', '.join(images) or 'none'})")
        if topics[topic] not in IMAGE_TYPES:
            raise RecordingError(
                f"{self.path}: {topic} carries {topics[topic]}, not sensor_msgs/msg/Image or CompressedImage"
            )
        self.info_topic = camera_info_topic(topic)
        self.K: np.ndarray | None = None
        if self.info_topic in topics:
            for _, _, _, info in read_messages(self.path, [self.info_topic]):
                self.K = camera_matrix_from_info(info.k)
                break
        self.origin_s: float | None = None
        super().__init__(make_front_end())  # once the bag is known to be readable

    def _images(self) -> Iterator[tuple[np.ndarray, float, int]]:
        if self.K is not None:
            set_intrinsics(self.front_end, self.K)
        for i, (_, _, log_ns, msg) in enumerate(read_messages(self.path, [self.topic])):
            if self.origin_s is None:
                self.origin_s = log_ns / 1e9
            if self.stats is not None:
                self.stats.frames += 1
            yield image_to_bgr(msg), log_ns / 1e9 - self.origin_s, i
