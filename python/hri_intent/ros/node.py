"""The ROS 1 node: publishes the :mod:`.topics` messages with rospy, and reads
a ROS image topic as a source.

rospy is Debian's (``apt-get install python3-rospy ...``), importable from
``/usr/bin/python3`` and from a venv made with ``--system-site-packages``.

The run loop never waits for ROS: the sink queues each message for a
publisher thread of its own, which publishes synchronously (``queue_size=None``:
a message is on its way to every connected subscriber when ``publish``
returns) and, at ``close()``, empties the queue (a bounded wait), so a fast
replay loses nothing at the end. Before the first frame the node waits (up to
``connect_timeout_s``) until the subscribers the master knows for its fixed
topics are connected; per-person topics appear when their person does and
end (unregistered) when the id retires.

The master is asked every second whether it still answers: rospy would block
on a registration with a dead master (holding its topic lock), so no
publisher is made while it is gone (the topics already there still reach the
subscribers connected to them), and a restarted master is told again of
every publisher and subscriber of the node (rospy registers each only once,
when it is made).
"""

from __future__ import annotations

import logging
import threading
import time
import warnings
import xmlrpc.client
from collections import deque
from collections.abc import Callable
from typing import Any

from ..observations import RecordingError
from . import RosUnavailable
from .images import TopicImageSource, camera_info_topic, camera_matrix_from_info
from .sink import MessageSink
from .topics import EVENTS_TOPIC, INTENT_TOPIC, TF_TOPIC, TRACKED_TOPICS, Message, latched, person_id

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


_watch: MasterWatch | None = None


def init_node(name: str = "hri_intent") -> MasterWatch:
    """Join the ROS graph (once per process); a one-line error when no master
    answers. The watch of the master (one per process) is returned."""
    global _watch
    rospy, rosgraph = _rospy()
    if not rospy.core.is_initialized():
        if not rosgraph.is_master_online():
            raise RosUnavailable(f"no ROS master at {rosgraph.get_master_uri()} (start roscore, or set ROS_MASTER_URI)")
        rospy.init_node(name, anonymous=False, disable_signals=True)
    if _watch is None:
        _watch = MasterWatch()
    return _watch


class _TimeoutTransport(xmlrpc.client.Transport):
    def __init__(self, timeout_s: float):
        super().__init__()
        self.timeout_s = timeout_s

    def make_connection(self, host):
        conn = super().make_connection(host)
        conn.timeout = self.timeout_s
        return conn


class MasterWatch:
    """Whether the ROS master answers, asked every ``period_s`` by a thread and
    by :meth:`check` (each question waits at most ``timeout_s``). Its loss and
    its return are logged once each; on its return every publisher and
    subscriber of this node is registered with it again (a restarted roscore
    knows none of them)."""

    def __init__(self, period_s: float = 1.0, timeout_s: float = 1.0):
        self._rospy, rosgraph = _rospy()
        self.uri = rosgraph.get_master_uri()
        self.period_s, self.timeout_s = period_s, timeout_s
        self.up = threading.Event()
        self.up.set()
        self._lock = threading.Lock()
        threading.Thread(target=self._run, name="ros-master-watch", daemon=True).start()

    def answers(self) -> bool:
        """Ask the master now."""
        proxy = xmlrpc.client.ServerProxy(self.uri, transport=_TimeoutTransport(self.timeout_s))
        try:
            code, _, _ = proxy.getPid(self._rospy.get_name())
        except (OSError, xmlrpc.client.Error):
            return False
        return code == 1

    def check(self) -> bool:
        """Ask the master now, and act on a change (log it; register again on its return)."""
        with self._lock:  # one question at a time: a change is logged once
            up = self.answers()
            if up == self.up.is_set():
                return up
            if not up:
                self.up.clear()
                log.warning(f"ROS master at {self.uri} lost; retrying")
            else:
                n = self._register_again()
                self.up.set()
                log.warning(f"ROS master at {self.uri} is back; {n} topics of this node registered again")
            return up

    def _register_again(self) -> int:
        """Tell the master of the node's publishers and subscribers (as rospy does
        once, when it joins) and its subscribers of the publishers the master knows."""
        import rosgraph
        from rospy.impl.registration import get_topic_manager

        tm = get_topic_manager()
        with tm.lock:  # a snapshot; a registration waiting for the master holds the lock until it answers
            pubs, subs = tm.get_publications(), tm.get_subscriptions()
        master = rosgraph.Master(self._rospy.get_name())
        node_uri = self._rospy.get_node_uri()
        node = xmlrpc.client.ServerProxy(node_uri, transport=_TimeoutTransport(self.timeout_s))
        n = 0
        try:
            for topic, msg_type in pubs:
                master.registerPublisher(topic, msg_type, node_uri)
                n += 1
            for topic, msg_type in subs:
                publishers = master.registerSubscriber(topic, msg_type, node_uri)
                node.publisherUpdate("/master", topic, publishers)  # rospy connects to them
                n += 1
        except (OSError, xmlrpc.client.Error, rosgraph.MasterException) as e:
            log.warning(f"ROS master at {self.uri}: registering this node again failed after {n} topics: {e}")
        return n

    def _run(self) -> None:
        while not self._rospy.is_shutdown():
            time.sleep(self.period_s)
            self.check()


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
    """Publishes every message on its ROS 1 topic, from a thread of its own.

    ``write`` only queues a message (at most ``queue_size``); when the queue is
    full the oldest message is dropped (counted, one warning), after waiting
    up to ``full_wait_s`` for room (a replay as fast as it runs waits for the
    publisher; a live source does not). While the master is gone a message for
    a topic without a publisher yet is not published (counted), except the
    last of a latched topic, published when the master is back. ``close()``
    waits up to ``close_timeout_s`` for the queue to empty."""

    def __init__(
        self,
        connect_timeout_s: float = 3.0,
        queue_size: int = 10_000,
        full_wait_s: float = 0.0,
        close_timeout_s: float = 5.0,
        **options,
    ):
        super().__init__(**options)
        from .messages import ros1_classes

        self._watch = init_node()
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
        self.queue_size, self.full_wait_s, self.close_timeout_s = queue_size, full_wait_s, close_timeout_s
        self.dropped = 0  # messages dropped from a full queue
        self.unpublished = 0  # messages for a new topic while the master was gone
        # Items: ("message", Message) or ("left", person id); a person's topics end after its last messages.
        self._queue: deque[tuple[str, Any]] = deque()
        lock = threading.Lock()
        self._queued, self._room = threading.Condition(lock), threading.Condition(lock)
        self._closing = self._stalled = False
        self._latched_pending: dict[str, Message] = {}  # the last message of a latched topic the master missed
        self._retired: list[Any] = []  # publishers of people who left while the master was gone
        self._failed_topics: set[str] = set()
        self._thread = threading.Thread(target=self._publish_loop, name="ros-publisher", daemon=True)
        self._thread.start()

    def _publisher(self, topic: str, msg_type: str) -> Any:
        pub = self._pubs.get(topic)
        if pub is None:
            with warnings.catch_warnings():  # rospy warns about queue_size=None, the synchronous mode chosen here
                warnings.simplefilter("ignore", SyntaxWarning)
                pub = self._pubs[topic] = self._rospy.Publisher(
                    topic, self._classes[msg_type], queue_size=None, latch=_latched(topic)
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

    # ------------------------------------------------ the run loop's side: queue, never wait on ROS
    def write(self, message: Message, t_ns: int) -> None:
        if self._rospy.is_shutdown():
            return
        with self._room:
            if len(self._queue) >= self.queue_size and self.full_wait_s > 0 and not self._stalled:
                if not self._room.wait_for(lambda: len(self._queue) < self.queue_size, self.full_wait_s):
                    self._stalled = True  # no more waiting until the publisher takes a message again
            if len(self._queue) >= self.queue_size:
                self._drop_oldest()
            self._queue.append(("message", message))
            self._queued.notify()

    def _drop_oldest(self) -> None:
        """The oldest message goes (a person's end stays: its topics must end)."""
        i = next(k for k, (kind, _) in enumerate(self._queue) if kind == "message")
        del self._queue[i]
        self.dropped += 1
        if self.dropped == 1:
            log.warning(
                f"ROS publishing fell behind ({self.queue_size} messages queued): dropping the oldest "
                "(further drops are counted)"
            )

    def person_left(self, pid: int) -> None:
        with self._queued:
            self._queue.append(("left", pid))
            self._queued.notify()

    def close(self) -> None:
        with self._queued:
            self._closing = True
            self._queued.notify()
        self._thread.join(self.close_timeout_s)
        if self._thread.is_alive():
            with self._queued:
                left = sum(kind == "message" for kind, _ in self._queue)
            log.warning(
                f"ROS: {left} messages not published in {self.close_timeout_s:.0f} s "
                f"(the master at {self._watch.uri} is {'up' if self._watch.up.is_set() else 'gone'})"
            )
        # rospy unregisters every topic at the master and closes them; with a dead master a
        # registration may hold rospy's topic lock that this waits for: a bounded wait.
        shutdown = threading.Thread(target=self._rospy.signal_shutdown, args=("hri-intent finished",), daemon=True)
        shutdown.start()
        shutdown.join(2.0)
        lost = [
            f"{n} {why}"
            for n, why in ((self.dropped, "dropped (the queue full)"), (self.unpublished, "for lack of a master"))
            if n
        ]
        log.info(
            f"ROS node {self._rospy.get_name()}: "
            + (f"{self.summary()}, not published: {', '.join(lost)}" if lost else f"published {self.summary()}")
        )

    # ------------------------------------------------ the publisher thread
    def _publish_loop(self) -> None:
        while True:
            with self._queued:
                if not self._queue and not self._closing:
                    self._queued.wait(1.0)
                if not self._queue:
                    if self._closing:
                        return
                    item = None
                else:
                    item = self._queue.popleft()
                    self._stalled = False
                    self._room.notify()
            if (self._latched_pending or self._retired) and self._watch.up.is_set():
                self._catch_up()
            if item is None:
                continue
            kind, x = item
            if kind == "left":
                self._retire(x)
            else:
                self._publish(x)

    def _publish(self, message: Message) -> None:
        topic = message.topic
        try:
            pub = self._pubs.get(topic)
            if pub is None:
                if not (self._watch.up.is_set() and self._watch.check()):
                    if _latched(topic):
                        self._latched_pending[topic] = message
                    else:
                        self.unpublished += 1
                    return
                pub = self._publisher(topic, message.type)
            pub.publish(to_ros1(self._classes[message.type], message.fields))
        except Exception as e:  # a topic that fails must not end the thread, and with it all the others
            if self._rospy.is_shutdown():
                return
            if topic not in self._failed_topics:
                self._failed_topics.add(topic)
                log.warning(f"ROS: cannot publish on {topic}: {e}")

    def _retire(self, pid: int) -> None:
        for prefix in (f"/humans/persons/{person_id(pid)}/", f"/humans/bodies/b{pid}/"):
            for topic in [t for t in self._latched_pending if t.startswith(prefix)]:
                del self._latched_pending[topic]
            for topic in [t for t in self._pubs if t.startswith(prefix)]:
                pub = self._pubs.pop(topic)
                if self._watch.up.is_set():
                    pub.unregister()
                else:
                    self._retired.append(pub)  # the master cannot hear of it now

    def _catch_up(self) -> None:
        """The master is back: what it missed."""
        retired, self._retired = self._retired, []
        for pub in retired:
            pub.unregister()
        pending, self._latched_pending = self._latched_pending, {}
        for message in pending.values():
            self._publish(message)


def _latched(topic: str) -> bool:
    """A person's body_id / face_id are said once: latched for later subscribers (REP-155)."""
    return latched(topic)


class RosImageSource(TopicImageSource):
    """Images of a ROS 1 topic (sensor_msgs/Image or CompressedImage, the
    master tells which) through a front end (made by ``make_front_end``) into frames.

    Only the newest image is kept (older ones are dropped and counted, as a
    live camera is). An image no BGR image can be made of (an unsupported
    encoding, 0 x 0, too little data, an undecodable JPEG) is skipped as a
    bad frame (``stats.bad_frame``). The intrinsics come from the CameraInfo
    topic beside the images once it has spoken; until then the front end's
    own. Time: the images' header stamps, ``origin_s`` (s since the epoch)
    the first usable image's. The source ends when ROS shuts down or
    ``idle_s`` after the last image; with ``reconnect`` it waits for the
    topic to speak again instead (saying so after 1, 3, 7, ... s of silence,
    at most every 30 s). A context manager, as every source.
    """

    def __init__(
        self,
        topic: str,
        make_front_end: Callable[[], Any],
        stats: Any = None,
        idle_s: float = 5.0,
        reconnect: bool = False,
    ):
        self._watch = init_node()
        rospy, _ = _rospy()
        import rostopic
        from sensor_msgs.msg import CameraInfo, CompressedImage, Image

        msg_type, _, _ = rostopic.get_topic_type(topic, blocking=False)
        cls = CompressedImage if msg_type == "sensor_msgs/CompressedImage" else Image
        if msg_type not in (None, "sensor_msgs/Image", "sensor_msgs/CompressedImage"):
            raise RecordingError(f"{topic} carries {msg_type}, not sensor_msgs/Image or CompressedImage")
        self._rospy = rospy
        super().__init__(topic, make_front_end(), stats, idle_s, reconnect)
        self._subs = [
            rospy.Subscriber(topic, cls, self._on_image, queue_size=1),
            rospy.Subscriber(camera_info_topic(topic), CameraInfo, self._on_info, queue_size=1),
        ]

    def _on_info(self, msg: Any) -> None:
        self.K = camera_matrix_from_info(msg.K)

    def _stamp_s(self, msg: Any) -> float:
        return msg.header.stamp.to_sec()

    def _running(self) -> bool:
        return not self._rospy.is_shutdown()

    def _release_source(self) -> None:
        if not self._watch.up.is_set():
            return  # the master cannot hear of it; rospy's shutdown closes them
        for s in self._subs:
            s.unregister()
