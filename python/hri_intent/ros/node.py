"""The ROS 1 node: publishes the :mod:`.topics` messages with rospy, and reads
a ROS image topic as a source.

rospy is Debian's (``apt-get install python3-rospy ...``), importable from
``/usr/bin/python3`` and from a venv made with ``--system-site-packages``.

Publishing is synchronous (``queue_size=None``): a message is on its way to
every connected subscriber when ``publish`` returns, so a fast replay loses
nothing at the end. Before the first frame the node waits (up to
``connect_timeout_s``) until the subscribers the master knows for its fixed
topics are connected; per-person topics appear when their person does and
end (unregistered) when the id retires.
"""

from __future__ import annotations

import logging
import threading
import time
import warnings
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from ..observations import RecordingError
from . import RosUnavailable
from .images import FrontEndImageSource, camera_info_topic, camera_matrix_from_info, image_to_bgr, set_intrinsics
from .sink import MessageSink
from .topics import EVENTS_TOPIC, INTENT_TOPIC, TF_TOPIC, TRACKED_TOPICS, Message, person_id

log = logging.getLogger("hri_intent")

__all__ = ["init_node", "to_ros1", "Ros1Sink", "RosImageSource"]


def _rospy():
    try:
        import rosgraph
        import rospy
    except ImportError as e:
        raise RosUnavailable(
            "--ros needs ROS 1's rospy (Debian: apt-get install ros-core python3-rospy python3-genpy "
            "python3-std-msgs python3-sensor-msgs python3-tf2-msgs; a venv made with "
            "/usr/bin/python3 -m venv --system-site-packages)"
        ) from e
    return rospy, rosgraph


def init_node(name: str = "hri_intent") -> None:
    """Join the ROS graph (once per process); a one-line error when no master answers."""
    rospy, rosgraph = _rospy()
    if rospy.core.is_initialized():
        return
    if not rosgraph.is_master_online():
        raise RosUnavailable(f"no ROS master at {rosgraph.get_master_uri()} (start roscore, or set ROS_MASTER_URI)")
    rospy.init_node(name, anonymous=False, disable_signals=True)


def to_ros1(cls: type, value: dict[str, Any]) -> Any:
    """A ROS 1 message of class ``cls`` from a :mod:`.topics` dict (ROS 2 field
    names; a header stamp {"sec", "nanosec"} becomes genpy.Time, seq is rospy's)."""
    import genpy

    msg = cls()
    for name, slot_type in zip(cls.__slots__, cls._slot_types):
        if name not in value:
            continue
        v = value[name]
        if slot_type == "time":
            setattr(msg, name, genpy.Time(v["sec"], v["nanosec"]))
        elif isinstance(v, dict):
            current = getattr(msg, name)
            setattr(msg, name, to_ros1(type(current), v))
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            from .messages import ros1_classes

            item_cls = ros1_classes()[slot_type.split("[")[0]]
            setattr(msg, name, [to_ros1(item_cls, x) for x in v])
        else:
            setattr(msg, name, v)
    return msg


class Ros1Sink(MessageSink):
    """Publishes every message on its ROS 1 topic."""

    def __init__(self, connect_timeout_s: float = 3.0, **options):
        super().__init__(**options)
        from .messages import ros1_classes

        init_node()
        self._rospy, _ = _rospy()
        self._classes = ros1_classes()
        self._pubs: dict[str, Any] = {}
        fixed = [(t, "hri_msgs/IdsList") for t in TRACKED_TOPICS] + [
            (EVENTS_TOPIC, "std_msgs/String"),
            (INTENT_TOPIC, "hri_intent/PotentialIntent"),
            (TF_TOPIC, "tf2_msgs/TFMessage"),
        ]
        for topic, msg_type in fixed:
            self._publisher(topic, msg_type)
        self._wait_for_subscribers(connect_timeout_s)

    def _publisher(self, topic: str, msg_type: str) -> Any:
        pub = self._pubs.get(topic)
        if pub is None:
            with warnings.catch_warnings():  # rospy warns about queue_size=None, the synchronous mode chosen here
                warnings.simplefilter("ignore", SyntaxWarning)
                # a person's body_id / face_id are said once: latched for later subscribers (REP-155)
                latch = topic.endswith(("/body_id", "/face_id"))
                pub = self._pubs[topic] = self._rospy.Publisher(
                    topic, self._classes[msg_type], queue_size=None, latch=latch
                )
        return pub

    def _wait_for_subscribers(self, timeout_s: float, settle_s: float = 0.5) -> None:
        """Until every subscriber the master knows for our topics is connected (a
        subscriber connects a moment after the publisher registers). The master
        is asked again for ``settle_s``: a subscriber that waited for the topic
        to appear (``rostopic echo`` does, to learn its type) registers late."""
        import rosgraph

        master = rosgraph.Master(self._rospy.get_name())
        t0 = time.monotonic()
        while True:
            _, subs, _ = master.getSystemState()
            missing = [t for t, nodes in subs if t in self._pubs and self._pubs[t].get_num_connections() < len(nodes)]
            elapsed = time.monotonic() - t0
            if (not missing and elapsed >= settle_s) or elapsed >= timeout_s:
                break
            time.sleep(0.05)
        if missing:
            log.warning(f"ROS subscribers of {', '.join(missing)} did not connect in {timeout_s:.0f} s")

    def write(self, message: Message, t_ns: int) -> None:
        if self._rospy.is_shutdown():
            return
        self._publisher(message.topic, message.type).publish(to_ros1(self._classes[message.type], message.fields))

    def person_left(self, pid: int) -> None:
        for prefix in (f"/humans/persons/{person_id(pid)}/", f"/humans/bodies/b{pid}/"):
            for topic in [t for t in self._pubs if t.startswith(prefix)]:
                self._pubs.pop(topic).unregister()

    def close(self) -> None:
        for pub in self._pubs.values():
            pub.unregister()
        self._pubs.clear()
        self._rospy.signal_shutdown("hri-intent finished")
        log.info(f"ROS node {self._rospy.get_name()}: published {self.summary()}")


class RosImageSource(FrontEndImageSource):
    """Images of a ROS 1 topic (sensor_msgs/Image or CompressedImage, the
    master tells which) through a front end (made by ``make_front_end``) into frames.

    Only the newest image is kept (older ones are dropped and counted, as a
    live camera is). The intrinsics come from the CameraInfo topic beside
    the images once it has spoken; until then the front end's own. Time:
    the images' header stamps, ``origin_s`` (s since the epoch) the first's.
    The source ends when ROS shuts down or ``idle_s`` after the last image;
    a context manager, as every source.
    """

    def __init__(self, topic: str, make_front_end: Callable[[], Any], stats: Any = None, idle_s: float = 5.0):
        init_node()
        rospy, _ = _rospy()
        import rostopic
        from sensor_msgs.msg import CameraInfo, CompressedImage, Image

        self.topic, self.stats, self.idle_s = topic, stats, idle_s
        self.origin_s: float | None = None
        self.K: np.ndarray | None = None
        msg_type, _, _ = rostopic.get_topic_type(topic, blocking=False)
        cls = CompressedImage if msg_type == "sensor_msgs/CompressedImage" else Image
        if msg_type not in (None, "sensor_msgs/Image", "sensor_msgs/CompressedImage"):
            raise RecordingError(f"{topic} carries {msg_type}, not sensor_msgs/Image or CompressedImage")
        self._cond = threading.Condition()
        self._slot: Any = None
        self._subs = [
            rospy.Subscriber(topic, cls, self._on_image, queue_size=1),
            rospy.Subscriber(camera_info_topic(topic), CameraInfo, self._on_info, queue_size=1),
        ]
        self._rospy = rospy
        super().__init__(make_front_end())

    def _on_info(self, msg: Any) -> None:
        self.K = camera_matrix_from_info(msg.K)

    def _on_image(self, msg: Any) -> None:
        with self._cond:
            if self._slot is not None and self.stats is not None:
                self.stats.dropped += 1
            self._slot = msg
            self._cond.notify()

    def _images(self) -> Iterator[tuple[np.ndarray, float, int]]:
        i, last = 0, None
        log.info(f"waiting for images on {self.topic}")
        while not self._rospy.is_shutdown():
            with self._cond:
                if self._slot is None:
                    self._cond.wait(timeout=0.2)
                msg, self._slot = self._slot, None
            if msg is None:
                if last is not None and time.monotonic() - last > self.idle_s:
                    return
                continue
            last = time.monotonic()
            t_abs = msg.header.stamp.to_sec() or time.time()  # an unstamped image: its arrival
            if self.origin_s is None:
                self.origin_s = t_abs
            if self.K is not None:
                set_intrinsics(self.front_end, self.K)
            if self.stats is not None:
                self.stats.frames += 1
            yield image_to_bgr(msg), t_abs - self.origin_s, i
            i += 1

    def _release_source(self) -> None:
        for s in self._subs:
            s.unregister()
