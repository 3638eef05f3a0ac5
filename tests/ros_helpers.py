"""ROS 1 processes for tests/test_ros.py, run as ``python ros_helpers.py ROLE ...``
with ROS_MASTER_URI pointing at the test's roscore.

* ``listen TOPIC...``: subscribes (rospy.AnyMsg: the raw bytes and the
  publisher's connection header, so the md5sums seen are the publisher's),
  prints ``ready`` once the master lists every subscription, and after its
  stdin closes and 1 s without messages prints one JSON line: per topic the
  count, type, md5sum, receive times, and the decoded payloads of a few.
* ``publish-images TOPIC N``: a latched CameraInfo and N rgb8 images at 10 Hz
  (pixel value = image index), once a subscriber is connected.
* ``consume-images TOPIC``: hri_intent.ros.node.RosImageSource with a front
  end that echoes what it is given; one JSON line per frame.
* ``touch-hand``: the robot's hand. Subscribes to /hri_intent/robot/actions,
  answers the first ``raise_arm`` with a touch (std_msgs/Bool true on
  /hri_intent/robot/touch), prints ``ready`` once the master lists both
  topics of it, and after its stdin closes one JSON line: the actions received.
"""

from __future__ import annotations

import json
import sys
import threading
import time

import rospy


def listen(topics: list[str]) -> None:
    import rosgraph
    from std_msgs.msg import String

    from hri_intent.ros.messages import ros1_classes

    rospy.init_node("listener", anonymous=True, disable_signals=True)
    classes = ros1_classes()
    seen: dict[str, dict] = {t: {"count": 0, "type": None, "md5sum": None, "recv": [], "data": []} for t in topics}
    last = [time.monotonic()]
    lock = threading.Lock()

    def callback(msg, topic):
        with lock:
            s = seen[topic]
            s["count"] += 1
            s["recv"].append(time.time())
            hdr = msg._connection_header
            s["type"], s["md5sum"] = hdr["type"], hdr["md5sum"]
            cls = String if hdr["type"] == "std_msgs/String" else classes.get(hdr["type"])
            if cls is not None:
                m = cls().deserialize(msg._buff)
                if hdr["type"] == "std_msgs/String":
                    s["data"].append(m.data)
                elif hdr["type"] == "hri_msgs/IdsList":
                    s["data"].append([m.header.stamp.to_nsec(), list(m.ids)])
                elif hdr["type"] == "hri_intent/PotentialIntent" and len(s["data"]) < 50:
                    s["data"].append([m.person_id, m.fused, m.potential_intent])
                elif hdr["type"] == "hri_msgs/EngagementLevel":
                    s["data"].append(m.level)
            last[0] = time.monotonic()

    subs = [rospy.Subscriber(t, rospy.AnyMsg, callback, callback_args=t) for t in topics]
    master = rosgraph.Master(rospy.get_name())
    while True:
        _, registered, _ = master.getSystemState()
        mine = {t for t, nodes in registered if rospy.get_name() in nodes}
        if set(topics) <= mine:
            break
        time.sleep(0.05)
    print("ready", flush=True)
    sys.stdin.read()  # until the test closes it
    while time.monotonic() - last[0] < 1.0:
        time.sleep(0.1)
    for s in subs:
        s.unregister()
    with lock:
        print(json.dumps(seen), flush=True)
    rospy.signal_shutdown("done")


def publish_images(topic: str, n: int) -> None:
    import numpy as np
    from sensor_msgs.msg import CameraInfo, Image

    rospy.init_node("camera", anonymous=True, disable_signals=True)
    info = rospy.Publisher(topic.rsplit("/", 1)[0] + "/camera_info", CameraInfo, queue_size=1, latch=True)
    pub = rospy.Publisher(topic, Image, queue_size=None)
    msg = CameraInfo(height=24, width=32, K=[400.0, 0, 16, 0, 410.0, 12, 0, 0, 1])
    info.publish(msg)
    while pub.get_num_connections() == 0:
        time.sleep(0.05)
    time.sleep(0.5)  # the CameraInfo subscription too
    t0 = rospy.Time(1_700_000_000, 0)
    for i in range(n):
        rgb = np.zeros((24, 32, 3), np.uint8)
        rgb[..., 0], rgb[..., 1], rgb[..., 2] = i, 100 + i, 200  # R, G, B
        img = Image(height=24, width=32, encoding="rgb8", step=96, data=rgb.tobytes())
        img.header.stamp = t0 + rospy.Duration.from_sec(0.1 * i)
        img.header.frame_id = "cam"
        pub.publish(img)
        time.sleep(0.1)
    rospy.signal_shutdown("done")


class _Echo:
    def __init__(self):
        self.K_file = None

    def process(self, img, t, i):
        return {
            "t": t,
            "i": i,
            "bgr": img[0, 0].tolist(),
            "shape": list(img.shape),
            "K": None if self.K_file is None else self.K_file.tolist(),
        }


def consume_images(topic: str) -> None:
    from hri_intent.ros.node import RosImageSource

    src = RosImageSource(topic, _Echo, idle_s=1.0)
    for frame in src:
        print(json.dumps({**frame, "origin_s": src.origin_s}), flush=True)
    rospy.signal_shutdown("done")


def touch_hand() -> None:
    import rosgraph
    from std_msgs.msg import Bool, String

    rospy.init_node("hand", anonymous=True, disable_signals=True)
    touch = rospy.Publisher("/hri_intent/robot/touch", Bool, queue_size=10)
    got: list[dict] = []

    def on_action(msg):
        action = json.loads(msg.data)
        got.append(action)
        if action["action"] == "raise_arm" and sum(a["action"] == "raise_arm" for a in got) == 1:
            touch.publish(Bool(data=True))

    sub = rospy.Subscriber("/hri_intent/robot/actions", String, on_action)
    master = rosgraph.Master(rospy.get_name())
    while True:
        pubs, subs, _ = master.getSystemState()
        mine = {t for t, nodes in pubs + subs if rospy.get_name() in nodes}
        if {"/hri_intent/robot/actions", "/hri_intent/robot/touch"} <= mine:
            break
        time.sleep(0.05)
    print("ready", flush=True)
    sys.stdin.read()
    time.sleep(0.5)
    sub.unregister()
    print(json.dumps(got), flush=True)
    rospy.signal_shutdown("done")


if __name__ == "__main__":
    role, *rest = sys.argv[1:]
    if role == "listen":
        listen(rest)
    elif role == "publish-images":
        publish_images(rest[0], int(rest[1]))
    elif role == "touch-hand":
        touch_hand()
    else:
        consume_images(rest[0])
