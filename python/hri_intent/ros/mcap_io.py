"""ROS 2 bags without a ROS 2 install: the :mod:`.topics` messages written to
an MCAP file in ROS 2's CDR encoding (``pip install 'hri_intent[mcap]'``:
``mcap`` and ``mcap-ros2-support``), and the images of a bag as a source.

The file holds each message's ROS 2 definition (schema ``pkg/msg/Type``,
encoding ``ros2msg``), so ``ros2 bag play``, Foxglove and the mcap tools read
it. A message's log time is its stamp (ns since the epoch). A write that fails
(a full disk) is a one-line :class:`RecordingError` naming the file.

A bag cut short (its writer killed, its disk full) has no summary and ends
inside a record: it is read front to back up to the first record it ends
inside (or that does not parse), with one warning saying where and how many
messages were read before it.
"""

from __future__ import annotations

import io
import logging
import struct
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..observations import RecordingError, SourceStats
from . import RosUnavailable
from .images import (
    BadImage,
    FrontEndImageSource,
    camera_info_topic,
    camera_matrix_from_info,
    image_to_bgr,
    set_intrinsics,
)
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
            self._writer = Writer(self._file)
        except OSError as e:
            raise self._error(e) from None
        self._schemas: dict[str, Any] = {}
        self._failed = False  # a write failed: the file is left as it is

    def _error(self, e: OSError) -> RecordingError:
        return RecordingError(f"cannot write {self.path}: {e.strerror or e}")

    def write(self, message: Message, t_ns: int) -> None:
        try:
            schema = self._schemas.get(message.type)
            if schema is None:
                schema = self._schemas[message.type] = self._writer.register_msgdef(
                    ros2_name(message.type), ros2_msgdef(message.type)
                )
            self._writer.write_message(message.topic, schema, message.fields, log_time=t_ns, publish_time=t_ns)
        except OSError as e:
            self._failed = True
            raise self._error(e) from None

    def close(self) -> None:
        if self._file.closed:
            return
        if self._failed:
            try:
                self._file.close()
            except OSError:
                pass  # the write that failed was said
            return
        try:
            self._writer.finish()
            self._file.close()
        except OSError as e:
            self._failed = True
            try:
                self._file.close()
            except OSError:
                pass  # the first error is the one to say
            raise self._error(e) from None
        log.info(f"wrote {self.path}: {self.summary()}")


def _malformed() -> tuple[type[BaseException], ...]:
    """What the mcap reader raises on a malformed file (a bad length, a short record, a bad CRC)."""
    from mcap.exceptions import McapError

    return (McapError, ValueError, EOFError, struct.error)


MAGIC = b"\x89MCAP0\r\n"
_RECORD_HEAD = struct.Struct("<BQ")  # a record's opcode and body length (bytes)
_DATA_END, _FOOTER = 0x0F, 0x02  # the records after the messages


@dataclass
class _Cut:
    """Where a bag read front to back stopped before its end: the byte offset
    of the record it ends inside (``truncated``) or that does not parse."""

    at_byte: int | None = None
    truncated: bool = True
    cause: str = ""

    def where(self) -> str:
        where = f"truncated at byte {self.at_byte}" if self.truncated else f"a broken record at byte {self.at_byte}"
        return where + self.cause

    def warning(self, path: Path, n: int, of: str = "") -> str:
        return f"{path}: {self.where()}; read the {n} messages{of} before it"


def _records(f: Any, path: Path, cut: _Cut) -> Iterator[Any]:
    """The records of an open MCAP file, front to back without its summary (a
    chunk's records in its place), to the end of its messages or the first
    record the file ends inside or that does not parse (``cut`` says which)."""
    from mcap.exceptions import EndOfFile
    from mcap.stream_reader import StreamReader

    f.seek(0, io.SEEK_END)
    size = f.tell()
    f.seek(0)
    if f.read(len(MAGIC)) != MAGIC:
        raise RecordingError(f"{path}: not an MCAP file (no MCAP magic at its start)")
    pos = len(MAGIC)
    while True:
        head = f.read(_RECORD_HEAD.size)
        if len(head) < _RECORD_HEAD.size:
            cut.at_byte = pos
            return
        opcode, length = _RECORD_HEAD.unpack(head)
        if opcode in (_DATA_END, _FOOTER):
            return
        if length > size - pos - len(head):
            cut.at_byte = pos
            return
        record = head + f.read(length)
        parsed = []
        try:
            # one record alone; the stream ends after it
            for r in StreamReader(io.BytesIO(record), skip_magic=True, validate_crcs=True).records:
                parsed.append(r)
        except EndOfFile:
            pass
        except Exception as e:  # whatever a malformed record raises (a bad CRC, zstd, a short field): the end
            cut.at_byte, cut.truncated, cut.cause = pos, False, f" ({e})"
            return
        yield from parsed
        pos += len(record)


def _stream_messages(path: Path, topics: Iterable[str] | None, cut: _Cut) -> Iterator[tuple[str, str, int, Any]]:
    """(topic, schema name, log time ns, decoded message) in the order written, read front to back."""
    from mcap.records import Channel, Message, Schema
    from mcap_ros2.decoder import DecoderFactory

    wanted = None if topics is None else set(topics)
    schemas: dict[int, Any] = {}
    channels: dict[int, Any] = {}
    decoders: dict[int, Callable[[bytes], Any]] = {}
    factory = DecoderFactory()
    with path.open("rb") as f:
        for r in _records(f, path, cut):
            if isinstance(r, Schema):
                schemas[r.id] = r
            elif isinstance(r, Channel):
                channels[r.id] = r
            elif isinstance(r, Message) and r.channel_id in channels:
                channel = channels[r.channel_id]
                if wanted is not None and channel.topic not in wanted:
                    continue
                schema = schemas.get(channel.schema_id)
                decode = decoders.get(channel.id)
                if decode is None:
                    decode = decoders[channel.id] = factory.decoder_for(channel.message_encoding, schema)
                if decode is None:
                    raise RecordingError(f"{path}: {channel.topic} is not in ROS 2's CDR encoding")
                yield channel.topic, schema.name if schema else "", r.log_time, decode(r.data)


def read_messages(
    path: str | Path, topics: list[str] | None = None, warn_cut: bool = True
) -> Iterator[tuple[str, str, int, Any]]:
    """(topic, schema name, log time ns, decoded message) of an MCAP file, in
    log-time order; a bag cut short in the order written, up to where it is
    cut (with a warning unless not ``warn_cut``)."""
    _mcap()
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    p = Path(path)
    n = 0
    try:
        with p.open("rb") as f:
            reader = make_reader(f, decoder_factories=[DecoderFactory()])
            if reader.get_summary() is not None:
                for schema, channel, message, decoded in reader.iter_decoded_messages(
                    topics=topics, log_time_order=True
                ):
                    n += 1
                    yield channel.topic, schema.name if schema else "", message.log_time, decoded
                return
    except FileNotFoundError:
        raise RecordingError(f"bag not found: {p}") from None
    except OSError as e:
        raise RecordingError(f"cannot read {p}: {e.strerror}") from None
    except _malformed() as e:
        if n:  # broken behind the summary's back: the messages read are all there is
            raise RecordingError(f"{p}: not a readable MCAP file after {n} messages: {e}") from None
    cut = _Cut()
    try:
        for m in _stream_messages(p, topics, cut):
            n += 1
            yield m
    except OSError as e:
        raise RecordingError(f"cannot read {p}: {e.strerror}") from None
    except _malformed() as e:
        raise RecordingError(f"{p}: not a readable MCAP file: {e}") from None
    if cut.at_byte is not None and warn_cut:
        log.warning(cut.warning(p, n, f" of {', '.join(topics)}" if topics else ""))


@dataclass
class _Contents:
    """What an MCAP file holds: topic -> schema name, messages per topic, and where it is cut (if it is)."""

    topics: dict[str, str] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    cut: _Cut = field(default_factory=_Cut)


def _contents(path: Path) -> _Contents:
    """From the file's summary, or (a bag cut short, or one without a summary) read front to back."""
    from mcap.reader import make_reader
    from mcap.records import Channel, Message, Schema

    try:
        with path.open("rb") as f:
            summary = make_reader(f).get_summary()
    except FileNotFoundError:
        raise RecordingError(f"bag not found: {path}") from None
    except OSError as e:
        raise RecordingError(f"cannot read {path}: {e.strerror}") from None
    except _malformed():
        summary = None
    out = _Contents()
    if summary is not None:
        for c in summary.channels.values():
            out.topics[c.topic] = summary.schemas[c.schema_id].name if c.schema_id in summary.schemas else ""
        if summary.statistics is not None:
            for cid, n in summary.statistics.channel_message_counts.items():
                out.counts[summary.channels[cid].topic] = n
        return out
    schemas: dict[int, str] = {}
    channels: dict[int, str] = {}
    try:
        with path.open("rb") as f:
            for r in _records(f, path, out.cut):
                if isinstance(r, Schema):
                    schemas[r.id] = r.name
                elif isinstance(r, Channel):
                    channels[r.id] = r.topic
                    out.topics[r.topic] = schemas.get(r.schema_id, "")
                elif isinstance(r, Message) and r.channel_id in channels:
                    topic = channels[r.channel_id]
                    out.counts[topic] = out.counts.get(topic, 0) + 1
    except OSError as e:
        raise RecordingError(f"cannot read {path}: {e.strerror}") from None
    if out.cut.at_byte is not None and not out.topics:
        raise RecordingError(f"{path}: not a readable MCAP file ({out.cut.where()}, before any topic)")
    return out


class BagImageSource(FrontEndImageSource):
    """The images of one topic of a ROS 2 bag (MCAP) through a front end (made
    by ``make_front_end``) into frames; the intrinsics from the bag's CameraInfo beside the images
    (``.../camera_info``) when it has one. An image no BGR image can be made of
    (an unsupported encoding, 0 x 0, too little data, an undecodable JPEG) is
    skipped as a bad frame (``stats.bad_frame``). Time: the messages' log
    times, ``origin_s`` (s since the epoch) the first usable image's. A bag
    cut short is read up to where it is cut (one warning). A context manager
    (as every source): the front end is closed at the end of the ``with`` block."""

    def __init__(self, path: str | Path, topic: str, make_front_end: Callable[[], Any], stats: Any = None):
        _mcap()
        self.path, self.topic = Path(path), topic
        self.stats = stats if stats is not None else SourceStats()
        contents = _contents(self.path)
        topics = contents.topics
        if topic not in topics:
            images = [t for t, s in topics.items() if s in IMAGE_TYPES]
            raise RecordingError(f"{self.path}: no topic {topic} (image topics: {', '.join(images) or 'none'})")
        if topics[topic] not in IMAGE_TYPES:
            raise RecordingError(
                f"{self.path}: {topic} carries {topics[topic]}, not sensor_msgs/msg/Image or CompressedImage"
            )
        if contents.cut.at_byte is not None:
            log.warning(contents.cut.warning(self.path, contents.counts.get(topic, 0), f" of {topic}"))
        self.info_topic = camera_info_topic(topic)
        self.K: np.ndarray | None = None
        if self.info_topic in topics:
            for _, _, _, info in read_messages(self.path, [self.info_topic], warn_cut=False):
                self.K = camera_matrix_from_info(info.k)
                break
        self.origin_s: float | None = None
        super().__init__(make_front_end())  # once the bag is known to be readable

    def _images(self) -> Iterator[tuple[np.ndarray, float, int]]:
        if self.K is not None:
            set_intrinsics(self.front_end, self.K)
        for i, (_, _, log_ns, msg) in enumerate(read_messages(self.path, [self.topic], warn_cut=False)):
            try:
                img = image_to_bgr(msg)
            except BadImage as e:
                self.stats.bad_frame(e.kind, f"{self.path}:{self.topic} message {i}: {e}")
                continue
            self.stats.good_frame()
            if self.origin_s is None:
                self.origin_s = log_ns / 1e9
            self.stats.frames += 1
            yield img, log_ns / 1e9 - self.origin_s, i
