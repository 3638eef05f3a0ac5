"""The ROS 2 node on DDS (:mod:`.dds`): the :mod:`.topics` messages published
as a ROS 2 node publishes them, and a ROS 2 image topic as a source.

Publishing: a DDS write never waits for a subscriber (keep-last history), so
the sink writes from the run loop itself. Before the first frame it waits (up
to ``connect_timeout_s``) until every reader already on the network for its
fixed topics is matched, so a subscriber started before the run misses
nothing; a reader that never matches (a QoS it asks and we do not offer, a
type of another name) is named in one warning. A recording (``ack_wait_s``
> 0) is published losslessly to the readers that keep up: its stream writers
keep the last :data:`RECORDING_DEPTH` samples instead of 10 (a sender's
buffer for resending: history is not matched against readers, who keep
their own depth), and before that history could drop a sample not yet
acknowledged the writer waits for the acknowledgements (a reader that does
not give them within ``ack_wait_s`` is not waited for again, one warning).
A live source never waits. A person's own topics appear with the person and end (their writers
deleted) when the id retires; its ``body_id`` and ``face_id`` are
transient-local, so a subscriber that joins later still gets them while the
person is there. ``/humans/persons/known`` (every person id seen so far) is
published when it grows, transient-local too.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from collections.abc import Callable
from typing import Any

from ..observations import RecordingError
from .dds import (
    DEFAULT_QOS,
    LATCHED_QOS,
    SENSOR_QOS,
    acquire_node,
    dds_topic,
    dds_type,
    dds_type_name,
    release_node,
    to_dds,
    wait_for_readers,
)
from .images import TopicImageSource, camera_info_topic, camera_matrix_from_info
from .sink import MessageSink
from .topics import (
    EVENTS_TOPIC,
    INTENT_TOPIC,
    KNOWN_TOPIC,
    TF_TOPIC,
    TRACKED_TOPICS,
    Message,
    known_message,
    latched,
    person_id,
)

log = logging.getLogger("hri_intent")

__all__ = ["Ros2Sink", "Ros2ImageSource", "FIXED_TOPICS", "RECORDING_DEPTH", "qos_of"]

# A recording's stream writers keep this many samples: waiting for acknowledgements costs a heartbeat's
# round trip (~20 ms with Cyclone DDS's defaults), paid once per this many messages of a topic.
RECORDING_DEPTH = 1000

FIXED_TOPICS = (
    *((t, "hri_msgs/IdsList") for t in TRACKED_TOPICS),
    (KNOWN_TOPIC, "hri_msgs/IdsList"),
    (EVENTS_TOPIC, "std_msgs/String"),
    (INTENT_TOPIC, "hri_intent/PotentialIntent"),
    (TF_TOPIC, "tf2_msgs/TFMessage"),
)


def qos_of(topic: str):
    """The QoS a published topic offers (README: ROS 2, the QoS table)."""
    return LATCHED_QOS if latched(topic) else DEFAULT_QOS


class Ros2Sink(MessageSink):
    """Publishes every message on its ROS 2 topic (DDS ``rt/<topic>``)."""

    def __init__(
        self,
        connect_timeout_s: float = 3.0,
        settle_s: float = 0.5,
        ack_wait_s: float = 0.0,
        close_timeout_s: float = 5.0,
        distro: str | None = None,
        **options,
    ):
        super().__init__(**options)
        self.node = acquire_node(distro)
        self.ack_wait_s, self.close_timeout_s = ack_wait_s, close_timeout_s
        self._writers: dict[str, Any] = {}
        self._classes: dict[str, type] = {}
        self._known: list[str] = []
        self._failed_topics: set[str] = set()
        self.failed = 0  # messages a write refused
        self._closed = False
        try:
            for topic, msg_type in FIXED_TOPICS:
                self._writer(topic, msg_type)
            wait_for_readers(self.node, list(self._writers.values()), connect_timeout_s, settle_s)
        except BaseException:
            self._release()
            raise

    def _writer(self, topic: str, msg_type: str) -> Any:
        w = self._writers.get(topic)
        if w is None:
            profile = qos_of(topic)
            if self.ack_wait_s > 0 and not profile.transient_local:
                profile = dataclasses.replace(profile, depth=RECORDING_DEPTH)
            w = self._writers[topic] = self.node.writer(topic, msg_type, profile)
            w._unacked, w._ack_waits = 0, self.ack_wait_s > 0
            if msg_type not in self._classes:
                self._classes[msg_type] = dds_type(msg_type)
        return w

    # ------------------------------------------------ MessageSink
    def write(self, message: Message, t_ns: int) -> None:
        if self._closed:
            return
        topic = message.topic
        try:
            w = self._writer(topic, message.type)
            self._flow(w)
            w.write(to_dds(self._classes[message.type], message.fields))
            w._unacked += 1
        except Exception as e:  # one topic failing must not end the others
            self.failed += 1
            if topic not in self._failed_topics:
                self._failed_topics.add(topic)
                log.warning(f"ROS 2: cannot publish on {topic}: {e}")
            return
        if topic == TRACKED_TOPICS[2]:
            new = [i for i in message.fields["ids"] if i not in self._known]
            if new or not self.counts.get(KNOWN_TOPIC):
                self._known.extend(new)
                self._put(known_message(message.fields["header"], self._known), t_ns)

    def _flow(self, w: Any) -> None:
        """A recording: before the writer's history could drop a sample a reader has not acknowledged."""
        if not w._ack_waits or w._unacked < w._profile.depth:
            return
        from cyclonedds.util import duration

        if not w.wait_for_acks(duration(seconds=self.ack_wait_s)):
            w._ack_waits = False
            log.warning(
                f"ROS 2: a reader of {w._ros_topic} did not acknowledge in {self.ack_wait_s:g} s; "
                "no more waiting for it (it may miss messages)"
            )
        w._unacked = 0

    def person_left(self, pid: int) -> None:
        for prefix in (f"/humans/persons/{person_id(pid)}/", f"/humans/bodies/b{pid}/"):
            for topic in [t for t in self._writers if t.startswith(prefix)]:
                self.node.delete(self._writers.pop(topic))

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        from cyclonedds.util import duration

        deadline = time.monotonic() + self.close_timeout_s
        late = []
        for w in self._writers.values():  # what is written reaches the reliable readers before the writers go
            left = deadline - time.monotonic()
            if left <= 0 or not w.wait_for_acks(duration(seconds=left)):
                late.append(w._ros_topic)
        if late:
            log.warning(f"ROS 2: not every reader acknowledged {', '.join(late)} in {self.close_timeout_s:g} s")
        log.info(
            f"ROS 2 node /{self.node.name} (DDS domain {self.node.domain_id}): published {self.summary()}"
            + (f", {self.failed} refused" if self.failed else "")
        )
        self._release()

    def _release(self) -> None:
        for w in self._writers.values():
            self.node.delete(w)
        self._writers.clear()
        release_node()


IMAGE_TYPES = ("sensor_msgs/Image", "sensor_msgs/CompressedImage")


class Ros2ImageSource(TopicImageSource):
    """Images of a ROS 2 topic (sensor_msgs/Image or CompressedImage) through a
    front end (made by ``make_front_end``) into frames.

    The type is the one the topic's publishers announce (waited for up to
    ``discover_s``); with none yet, CompressedImage for a topic ending in
    ``/compressed`` (image_transport's name), else Image. The reader is best
    effort (it matches a camera's sensor-data QoS and a reliable publisher
    alike) and keeps only the newest image (older ones are dropped and
    counted, as a live camera is). An image no BGR image can be made of is
    skipped as a bad frame (``stats.bad_frame``). The intrinsics come from the
    CameraInfo topic beside the images once it has spoken. Time: the images'
    header stamps (an unstamped image: its arrival), ``origin_s`` the first
    usable image's. The source ends ``idle_s`` after the last image; with
    ``reconnect`` it waits for the topic to speak again instead.
    """

    def __init__(
        self,
        topic: str,
        make_front_end: Callable[[], Any],
        stats: Any = None,
        idle_s: float = 5.0,
        reconnect: bool = False,
        discover_s: float = 1.0,
        distro: str | None = None,
    ):
        self.node = acquire_node(distro)
        try:
            self.msg_type = self._discover_type(topic, discover_s)
            front_end = make_front_end()  # no vision extra: a one-line error, the node let go
        except BaseException:
            release_node()
            raise
        self._readers: list[Any] = []
        super().__init__(topic, front_end, stats, idle_s, reconnect)
        self._readers = [
            self.node.reader(topic, self.msg_type, SENSOR_QOS, self._on_image),
            self.node.reader(camera_info_topic(topic), "sensor_msgs/CameraInfo", SENSOR_QOS, self._on_info),
        ]

    def _discover_type(self, topic: str, discover_s: float) -> str:
        from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication

        names = {dds_type_name(t): t for t in IMAGE_TYPES}
        reader = BuiltinDataReader(self.node.participant, BuiltinTopicDcpsPublication)
        try:
            deadline = time.monotonic() + discover_s
            while True:
                seen = {s.type_name for s in reader.read(N=10_000) if s.topic_name == dds_topic(topic)}
                if seen:
                    ours = [names[n] for n in sorted(seen) if n in names]
                    if not ours:
                        raise RecordingError(
                            f"{topic} carries {', '.join(sorted(seen))}, not sensor_msgs/Image or CompressedImage"
                        )
                    return ours[0]
                if time.monotonic() >= deadline:
                    break
                time.sleep(0.05)
        finally:
            reader.__del__()
        return IMAGE_TYPES[1] if topic.rstrip("/").endswith("/compressed") else IMAGE_TYPES[0]

    def _on_info(self, msg: Any) -> None:
        self.K = camera_matrix_from_info(msg.k)

    def _stamp_s(self, msg: Any) -> float:
        return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec

    def _waiting_note(self) -> str:
        return f"waiting for images on {self.topic} ({self.msg_type}, ROS 2 domain {self.node.domain_id})"

    def _release_source(self) -> None:
        for r in self._readers:
            self.node.delete(r)
        self._readers = []
        release_node()
