"""The robot's side of the behaviour on ROS (``--robot ros``), ROS 1 and ROS 2 alike.

* Every action of the behaviour (:class:`hri_intent.live.robot.Robot`) is one
  std_msgs/String on ``/hri_intent/robot/actions`` holding a JSON object
  ``{"action": NAME, "args": [...]}``: ``raise_arm`` (``"right"``, ``"left"``
  or ``"both"``), ``lower_arms`` (no args), ``shake`` (the side), ``say`` (the
  text), ``show_image`` (the image's name). The robot's own driver turns them
  into motion, speech and the tablet.
* The touch sensor of the raised hand is std_msgs/Bool on
  ``/hri_intent/robot/touch``: ``true`` when the hand is touched. A touch
  counts for the arm raised last: raising an arm forgets earlier touches, the
  last message since then says whether the hand is touched (``false`` takes
  a touch back). No touch within the behaviour's ``touch_timeout_s``: the
  arms go down and the behaviour rests, as with every robot.

On ROS 2 both topics have the default QoS (reliable, volatile, keep last 10):
a touch publisher must be reliable too (``ros2 topic pub`` is). The calls
come from the robot's own thread (:class:`~hri_intent.live.robot.RobotThread`),
the touch from the middleware's; neither waits on the other.
"""

from __future__ import annotations

import json
import logging
import threading
import time
from typing import Any

from .dds import DEFAULT_QOS

log = logging.getLogger("hri_intent")

__all__ = ["ACTIONS_TOPIC", "TOUCH_TOPIC", "action_message", "RosRobot"]

ACTIONS_TOPIC = "/hri_intent/robot/actions"
TOUCH_TOPIC = "/hri_intent/robot/touch"


def action_message(action: str, *args: Any) -> str:
    """The JSON text of one action on /hri_intent/robot/actions."""
    return json.dumps({"action": action, "args": list(args)})


class _Ros2Bus:
    def __init__(self, on_touch, distro: str | None, connect_timeout_s: float):
        from .dds import acquire_node, wait_for_readers

        self.node = acquire_node(distro)
        try:
            self._cls = None
            self.writer = self.node.writer(ACTIONS_TOPIC, "std_msgs/String", DEFAULT_QOS)
            self.reader = self.node.reader(TOUCH_TOPIC, "std_msgs/Bool", DEFAULT_QOS, lambda s: on_touch(bool(s.data)))
            wait_for_readers(self.node, [self.writer], connect_timeout_s, settle_s=0.0)
        except BaseException:
            self.close()
            raise

    def publish(self, text: str) -> None:
        from .dds import dds_type, to_dds

        self.writer.write(to_dds(dds_type("std_msgs/String"), {"data": text}))

    def close(self) -> None:
        from .dds import release_node

        for e in (getattr(self, "reader", None), getattr(self, "writer", None)):
            if e is not None:
                self.node.delete(e)
        self.reader = self.writer = None
        release_node()


class _Ros1Bus:
    def __init__(self, on_touch, connect_timeout_s: float):
        from .node import _rospy, init_node

        self._watch = init_node()
        rospy, rosgraph = _rospy()
        from std_msgs.msg import Bool, String

        self._String = String
        self.pub = rospy.Publisher(ACTIONS_TOPIC, String, queue_size=10)
        self.sub = rospy.Subscriber(TOUCH_TOPIC, Bool, lambda m: on_touch(bool(m.data)), queue_size=10)
        # the subscribers the master knows connect a moment after the publisher registers
        master = rosgraph.Master(rospy.get_name())
        deadline = time.monotonic() + connect_timeout_s
        while time.monotonic() < deadline:
            _, subs, _ = master.getSystemState()
            nodes = next((n for t, n in subs if t == ACTIONS_TOPIC), [])
            if self.pub.get_num_connections() >= len(nodes):
                break
            time.sleep(0.05)

    def publish(self, text: str) -> None:
        self.pub.publish(self._String(data=text))

    def close(self) -> None:
        if self._watch.up.is_set():
            self.pub.unregister()
            self.sub.unregister()


class RosRobot:
    """The :class:`~hri_intent.live.robot.Robot` interface on ROS 2 (``ros2``), ROS 1 (``ros1``) or both:
    actions published, the touch subscribed (module docstring)."""

    def __init__(self, ros1: bool = False, ros2: bool = True, distro: str | None = None, connect_timeout_s=3.0):
        self._lock = threading.Lock()
        self._touch = False
        self.touches = 0  # touch messages received
        self._buses: list[Any] = []
        try:
            if ros2:
                self._buses.append(_Ros2Bus(self._on_touch, distro, connect_timeout_s))
            if ros1:
                self._buses.append(_Ros1Bus(self._on_touch, connect_timeout_s))
        except BaseException:
            self.close()
            raise

    def _on_touch(self, touched: bool) -> None:
        with self._lock:
            self._touch = touched
            self.touches += 1

    def _send(self, action: str, *args: Any) -> None:
        text = action_message(action, *args)
        for bus in self._buses:
            bus.publish(text)

    def raise_arm(self, side: str) -> None:
        with self._lock:
            self._touch = False  # a touch counts for this arm, not an earlier one
        self._send("raise_arm", side)

    def lower_arms(self) -> None:
        self._send("lower_arms")

    def shake(self, side: str) -> None:
        self._send("shake", side)

    def say(self, text: str) -> None:
        self._send("say", text)

    def show_image(self, name: str) -> None:
        self._send("show_image", name)

    def touched(self) -> bool:
        with self._lock:
            return self._touch

    def close(self) -> None:
        buses, self._buses = self._buses, []
        for bus in buses:
            try:
                bus.close()
            except Exception as e:  # the others still close
                log.warning(f"closing the robot's ROS topics: {e}")
