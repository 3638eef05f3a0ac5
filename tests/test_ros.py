"""The ROS 1 node against a real roscore (started here on a free loopback
port): the demo's events and ROS4HRI topics reach a subscriber started
before it, at the recording's pace or fast; hri_msgs md5sums equal
upstream's; a ROS image topic as a source; a touch on the robot's topic
closes a handshake (``--robot ros``).

Needs Debian's rospy (``apt-get install ros-core python3-rospy ...``) and a
Python that sees it (tools/run_ros_tests.sh). Skipped without it, except
when HRI_INTENT_REQUIRE_ROS=1 (the CI sets it): then a failure.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

if os.environ.get("HRI_INTENT_REQUIRE_ROS") == "1":
    import rospy  # noqa: F401
else:
    pytest.importorskip("rospy", reason="ROS 1 (Debian's python3-rospy) is not importable from this Python")

from hri_intent.ros import messages, topics  # noqa: E402
from hri_intent.ros.node import to_ros1  # noqa: E402

HELPERS = Path(__file__).resolve().parent / "ros_helpers.py"
DEMO = Path(topics.__file__).resolve().parents[1] / "data" / "demo_recording.csv"
DEMO_FRAMES = 678

# md5sums of the ROS 1 (noetic) hri_msgs as upstream's generated code states them
# (the msg packages' generated C++ / Lisp / EusLisp of ros4hri/hri_msgs).
UPSTREAM_MD5 = {
    "hri_msgs/IdsList": "84a63f55b5676f78b625e8a8bb809fe5",
    "hri_msgs/EngagementLevel": "98693df082bea7da40fa598b187373d9",
    "hri_msgs/NormalizedPointOfInterest2D": "eb224da30b2d872f41cf40e039cdb0d6",
    "hri_msgs/Skeleton2D": "efedc2dc59671380a1d9b497f0740be4",
}
HEADER_MD5 = "2176decaecbce78abc3b96ef049fabed"  # std_msgs/Header


def _md5_by_hand(text: str, dep_md5: dict[str, str]) -> str:
    """ROS 1's message md5 (genmsg's rule, written out): constants first as
    'type NAME=value', then fields as 'type name' with a message type replaced
    by its own md5sum (arrays too), one per line, comments and spaces dropped."""
    consts, fields = [], []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        typ, rest = line.split(None, 1)
        if "=" in rest:
            name, value = (x.strip() for x in rest.split("=", 1))
            consts.append(f"{typ} {name}={value}")
            continue
        base = typ.split("[")[0]
        fields.append(f"{dep_md5[base]} {rest}" if base in dep_md5 else f"{typ} {rest}")
    return hashlib.md5("\n".join(consts + fields).encode()).hexdigest()


def test_hri_msgs_md5sums_equal_upstream_and_the_rule():
    classes = messages.ros1_classes()
    for t, md5 in UPSTREAM_MD5.items():
        assert classes[t]._md5sum == md5, t
        assert classes[t]._type == t
    deps = {"Header": HEADER_MD5, "NormalizedPointOfInterest2D": UPSTREAM_MD5["hri_msgs/NormalizedPointOfInterest2D"]}
    for t in (*UPSTREAM_MD5, "hri_intent/PotentialIntent"):
        assert _md5_by_hand(messages.definition(t, 1), deps) == classes[t]._md5sum, t


def test_tf_and_skeleton_messages_survive_ros1_serialisation():
    import io

    import numpy as np
    from tf2_msgs.msg import TFMessage

    from hri_intent import _core
    from hri_intent.live.engagement import EngagementState
    from hri_intent.live.system import PersonState
    from hri_intent.observations import FaceObservation

    j = np.zeros((25, 3))
    j[2] = (300, 200, 0.8)
    face = FaceObservation(np.array([0.1, 0.0, 1.2]), np.asarray(_core.openface_rotation(0.2, 0.1, 0.0)))
    st = PersonState(1, 0.0, 1.0, state=EngagementState.ENGAGING, joints=j, face=face)

    class F:
        t_s, image_size = 1.0, (640, 480)

    by_topic = {m.topic: m for m in topics.frame_messages(5_000_000_123, F, {1: st}, "cam")}
    classes = messages.ros1_classes()
    for topic, expect_cls in (("/tf", TFMessage), ("/humans/bodies/b1/skeleton2d", classes["hri_msgs/Skeleton2D"])):
        m = by_topic[topic]
        buf = io.BytesIO()
        to_ros1(classes[m.type], m.fields).serialize(buf)
        back = expect_cls().deserialize(buf.getvalue())
        if topic == "/tf":
            tf = back.transforms[0]
            assert (tf.header.stamp.secs, tf.header.stamp.nsecs, tf.header.frame_id) == (5, 123, "cam")
            assert tf.child_frame_id == "face_f1" and tf.transform.translation.z == 1.2
            q = m.fields["transforms"][0]["transform"]["rotation"]
            assert [tf.transform.rotation.x, tf.transform.rotation.w] == [q["x"], q["w"]]
        else:
            assert len(back.skeleton) == 18 and back.skeleton[2].x == pytest.approx(300 / 640)
            assert back.skeleton[2].c == pytest.approx(0.8) and back.skeleton[0].c == 0


# ------------------------------------------------------------------ against a roscore


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def ros_env(tmp_path_factory):
    """A roscore of its own on a free loopback port; the environment that reaches it."""
    import xmlrpc.client

    if shutil.which("roscore") is None:
        pytest.fail("roscore is not installed (apt-get install ros-core)")
    home = tmp_path_factory.mktemp("ros_home")
    port = _free_port()
    env = {
        **os.environ,
        "ROS_MASTER_URI": f"http://127.0.0.1:{port}",
        "ROS_IP": "127.0.0.1",
        "ROS_HOME": str(home),
        "ROS_LOG_DIR": str(home / "log"),
    }
    env.pop("ROS_HOSTNAME", None)
    log = (home / "roscore.log").open("w")
    core = subprocess.Popen(
        ["roscore", "-p", str(port)], env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
    )
    deadline = time.monotonic() + 60
    while True:
        try:
            with xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"]) as master:
                master.getPid("/test")
            break
        except OSError:
            if core.poll() is not None or time.monotonic() > deadline:
                pytest.fail(f"roscore did not start: {(home / 'roscore.log').read_text()[-2000:]}")
            time.sleep(0.2)
    yield env
    os.killpg(core.pid, signal.SIGINT)  # roscore's own session: it and its rosmaster / rosout
    try:
        core.wait(timeout=15)
    except subprocess.TimeoutExpired:
        os.killpg(core.pid, signal.SIGKILL)
        core.wait()
    log.close()


class Listener:
    def __init__(self, env, topic_list):
        self.proc = subprocess.Popen(
            [sys.executable, str(HELPERS), "listen", *topic_list],
            env=env,
            text=True,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
        )
        assert self.proc.stdout.readline().strip() == "ready"

    def result(self) -> dict:
        out, _ = self.proc.communicate("", timeout=60)
        assert self.proc.returncode == 0
        return json.loads(out.strip().splitlines()[-1])


HRI_TOPICS = [
    "/hri_intent/events",
    "/humans/persons/tracked",
    "/humans/bodies/tracked",
    "/humans/faces/tracked",
    "/hri_intent/potential_intent",
]
PERSON0 = ["/humans/persons/p0/engagement_status", "/humans/bodies/b0/skeleton2d", "/humans/persons/p0/body_id"]


def _hri_intent(env, *args, robot="none") -> subprocess.CompletedProcess:
    exe = Path(sys.executable).with_name("hri-intent")
    return subprocess.run(
        [str(exe), *args, "--robot", robot, "--no-progress"], env=env, capture_output=True, text=True, timeout=300
    )


def test_demo_fast_delivers_its_events_and_ros4hri_topics(ros_env, tmp_path):
    listener = Listener(ros_env, HRI_TOPICS)
    events = tmp_path / "events.jsonl"
    run = _hri_intent(ros_env, "demo", "--ros", "--fast", "--events", str(events))
    assert run.returncode == 0, run.stderr
    got = listener.result()
    lines = events.read_text().splitlines()
    assert got["/hri_intent/events"]["data"] == lines  # every event, in order, as --events wrote it
    gestures = [json.loads(x)["label"] for x in got["/hri_intent/events"]["data"] if json.loads(x)["type"] == "gesture"]
    assert gestures == ["wave_right", "handshake_right", "wave_left", "bow"]  # the demo's (README: CLI)
    persons = got["/humans/persons/tracked"]
    assert persons["type"] == "hri_msgs/IdsList" and persons["md5sum"] == UPSTREAM_MD5["hri_msgs/IdsList"]
    assert persons["count"] == DEMO_FRAMES and got["/humans/bodies/tracked"]["count"] == DEMO_FRAMES
    assert ["p0"] in [ids for _, ids in persons["data"]]
    stamps = [s for s, _ in persons["data"]]
    assert stamps == sorted(stamps)
    pi = got["/hri_intent/potential_intent"]
    assert pi["type"] == "hri_intent/PotentialIntent" and pi["md5sum"] == messages.ros1_classes()[pi["type"]]._md5sum
    assert pi["count"] > DEMO_FRAMES / 2
    print("\nreceived per topic:", {t: v["count"] for t, v in got.items()}, file=sys.stderr)


def test_a_recording_is_published_at_its_own_pace(ros_env, tmp_path):
    rows = DEMO.read_text().splitlines()
    short = tmp_path / "short.csv"
    short.write_text("\n".join(rows[:31]) + "\n")  # the header and 30 frames (3 s at 10 FPS)
    listener = Listener(ros_env, ["/humans/persons/tracked", *PERSON0])
    run = _hri_intent(ros_env, "run", "--source", str(short), "--ros")
    assert run.returncode == 0, run.stderr
    result = listener.result()
    got = result["/humans/persons/tracked"]
    assert got["count"] == 30
    stamps_s = [s / 1e9 for s, _ in got["data"]]
    recv = got["recv"]
    span = stamps_s[-1] - stamps_s[0]
    assert span > 2.5
    # received no faster than the recording's own clock (a loaded machine can only be slower)
    assert recv[-1] - recv[0] >= span - 0.05
    # person 0's own topics start with the person; a subscriber waiting for them
    # connects a moment later (in a --fast run the person may be gone by then)
    eng, sk, body = (result[t] for t in PERSON0)
    assert body["data"] == ["b0"]  # latched: said once, before this subscriber had connected
    assert eng["md5sum"] == UPSTREAM_MD5["hri_msgs/EngagementLevel"] and 20 <= eng["count"] <= 30
    assert set(eng["data"]) <= {0, 1, 2, 3, 4} and 3 in eng["data"]  # engaged within the 3 s
    assert sk["md5sum"] == UPSTREAM_MD5["hri_msgs/Skeleton2D"] and 20 <= sk["count"] <= 30


def test_a_ros_image_topic_is_a_source(ros_env):
    consumer = subprocess.Popen(
        [sys.executable, str(HELPERS), "consume-images", "/cam/image_raw"],
        env=ros_env,
        text=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    time.sleep(1.0)  # the consumer subscribes first
    camera = subprocess.run(
        [sys.executable, str(HELPERS), "publish-images", "/cam/image_raw", "10"],
        env=ros_env,
        timeout=120,
        capture_output=True,
        text=True,
    )
    assert camera.returncode == 0, camera.stderr
    out, err = consumer.communicate(timeout=60)
    assert consumer.returncode == 0, err
    frames = [json.loads(x) for x in out.splitlines()]
    assert len(frames) >= 5  # a slow consumer drops images, never queues them
    for f in frames:
        i = f["bgr"][2]  # the red channel carries the image index; BGR order out of rgb8
        assert f["bgr"] == [200, 100 + i, i] and f["shape"] == [24, 32, 3]
        assert f["t"] == pytest.approx(0.1 * i - 0.1 * frames[0]["bgr"][2], abs=1e-6)  # header stamps
        assert f["origin_s"] == pytest.approx(1_700_000_000 + 0.1 * frames[0]["bgr"][2])
    assert frames[-1]["K"] == [[400.0, 0, 16], [0, 410.0, 12], [0, 0, 1]]  # from CameraInfo


def test_a_touch_closes_a_handshake(ros_env, tmp_path):
    rows = DEMO.read_text().splitlines()
    # person 1 of the demo: engaged at 18.8 s, the right handshake at 21.4 s (time is the last column)
    clip = tmp_path / "handshake.csv"
    clip.write_text("\n".join([rows[0], *(r for r in rows[1:] if 15.5 <= float(r.rsplit(",", 1)[1]) < 24)]) + "\n")
    hand = subprocess.Popen(
        [sys.executable, str(HELPERS), "touch-hand"],
        env=ros_env,
        text=True,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
    )
    assert hand.stdout.readline().strip() == "ready"
    events = tmp_path / "events.jsonl"
    run = _hri_intent(ros_env, "run", "--source", str(clip), "--ros", "--events", str(events), robot="ros")
    out, _ = hand.communicate("", timeout=60)
    assert run.returncode == 0, run.stderr
    actions = json.loads(out.strip().splitlines()[-1])
    assert actions[:3] == [
        {"action": "raise_arm", "args": ["right"]},
        {"action": "shake", "args": ["right"]},
        {"action": "lower_arms", "args": []},
    ]
    logged = [(e["action"], e["t"]) for e in map(json.loads, events.read_text().splitlines()) if "action" in e]
    assert [a for a, _ in logged[:2]] == ["raise_arm", "shake"]
    assert logged[1][1] - logged[0][1] < 2.0  # shaken at the touch, long before the 5 s timeout


def test_no_master_is_a_one_line_error(tmp_path):
    env = {**os.environ, "ROS_MASTER_URI": f"http://127.0.0.1:{_free_port()}", "ROS_HOME": str(tmp_path)}
    run = _hri_intent(env, "demo", "--ros")
    assert run.returncode == 2
    assert run.stderr.strip().splitlines()[-1].startswith("hri-intent: error: no ROS master at http://127.0.0.1:")
    assert "Traceback" not in run.stderr
