"""The ROS 2 node on DDS (``--ros2``, ``ros2:`` sources, ``--robot ros``) against
Cyclone DDS readers and writers of the test's own, in a DDS domain of its own.

Every participant here keeps to the loopback interface with no multicast
(``CYCLONEDDS_URI``: the ``lo`` interface, multicast off, the peer
127.0.0.1); the hri-intent processes inherit the same. The bytes on the wire
are checked against rosbags' CDR serialiser (an implementation not ours), the
message definitions against rosbags' store of the ROS 2 releases.

Needs the ros2 extra (cyclonedds) and rosbags; skipped without them, except
when HRI_INTENT_REQUIRE_ROS2=1: then a failure.
"""

from __future__ import annotations

import json
import math
import os
import random
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

if os.environ.get("HRI_INTENT_REQUIRE_ROS2") == "1":
    import cyclonedds  # noqa: F401
    import rosbags  # noqa: F401
else:
    pytest.importorskip("cyclonedds", reason="the ros2 extra (cyclonedds) is not installed")
    pytest.importorskip("rosbags", reason="rosbags is not installed")

from hri_intent.ros import dds, messages, topics  # noqa: E402

DEMO = Path(topics.__file__).resolve().parents[1] / "data" / "demo_recording.csv"
DEMO_FRAMES = 678
DEMO_GESTURES = ["wave_right", "handshake_right", "wave_left", "bow"]
# Loopback only: no multicast, the one peer this machine (the README's settings for tests).
LOOPBACK = (
    "<CycloneDDS><Domain Id='any'><General><Interfaces><NetworkInterface name='lo'/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer Address='127.0.0.1'/></Peers>"
    "</Discovery></Domain></CycloneDDS>"
)


@pytest.fixture(scope="module")
def domain():
    """A DDS domain of this module's own (other tests on the machine keep to theirs), loopback only."""
    d = random.Random(os.getpid()).randrange(120, 230)
    saved = {k: os.environ.get(k) for k in ("CYCLONEDDS_URI", "ROS_DOMAIN_ID")}
    os.environ["CYCLONEDDS_URI"], os.environ["ROS_DOMAIN_ID"] = LOOPBACK, str(d)
    yield d
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v


def _qos(reliable=True, transient_local=False, keep_all=True):
    from cyclonedds.qos import Policy, Qos
    from cyclonedds.util import duration

    return Qos(
        Policy.Reliability.Reliable(duration(seconds=1)) if reliable else Policy.Reliability.BestEffort,
        Policy.Durability.TransientLocal if transient_local else Policy.Durability.Volatile,
        Policy.History.KeepAll if keep_all else Policy.History.KeepLast(1),
    )


class Listener:
    """DDS readers of the test's own (a participant apart from the node's), taking
    samples on a thread; ``raw`` keeps each sample's serialised bytes as received."""

    def __init__(self, domain_id: int, wanted: dict[str, str], transient_local=False, raw=False):
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.sub import DataReader
        from cyclonedds.topic import Topic

        self.dp = DomainParticipant(domain_id)
        self.readers = {
            t: DataReader(
                self.dp, Topic(self.dp, dds.dds_topic(t), dds.dds_type(ty)), _qos(transient_local=transient_local)
            )
            for t, ty in wanted.items()
        }
        self.got: dict[str, list] = {t: [] for t in wanted}
        self.raw: dict[str, list[bytes]] = {t: [] for t in wanted}
        self.last = time.monotonic()
        self._raw, self._stop = raw, threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _take(self, reader):
        if not self._raw:
            return reader.take(N=1000), []
        import cyclonedds.sub as sub

        seen: list[bytes] = []
        orig = sub.ddspy_take

        def take(*a):  # the binding's take returns (serialised sample, info) pairs before it deserialises
            ret = orig(*a)
            if not isinstance(ret, int):
                seen.extend(bytes(d) for d, info in ret if info.valid_data)
            return ret

        sub.ddspy_take = take
        try:
            return reader.take(N=1000), seen
        finally:
            sub.ddspy_take = orig

    def _run(self):
        from cyclonedds.internal import InvalidSample

        while not self._stop.is_set():
            for t, r in self.readers.items():
                samples, raw = self._take(r)
                samples = [s for s in samples if not isinstance(s, InvalidSample)]  # a writer's end
                if samples:
                    self.got[t] += samples
                    self.raw[t] += raw
                    self.last = time.monotonic()
            time.sleep(0.02)

    def wait_for(self, topic: str, n: int, timeout_s: float = 10.0) -> list:
        deadline = time.monotonic() + timeout_s
        while len(self.got[topic]) < n and time.monotonic() < deadline:
            time.sleep(0.02)
        return self.got[topic]

    def result(self, quiet_s: float = 1.0) -> dict[str, list]:
        while time.monotonic() - self.last < quiet_s:
            time.sleep(0.05)
        self._stop.set()
        self._thread.join()
        return self.got


def _hri_intent(*args, robot="none", timeout=300) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "hri_intent", *args, "--robot", robot, "--no-progress"],
        env={**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)},
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def _clip(tmp_path: Path, t0: float, t1: float) -> Path:
    """The demo recording's frames with t0 <= time < t1 (time is the last column)."""
    rows = DEMO.read_text().splitlines()
    keep = [r for r in rows[1:] if t0 <= float(r.rsplit(",", 1)[1]) < t1]
    out = tmp_path / f"clip_{t0:g}_{t1:g}.csv"
    out.write_text("\n".join([rows[0], *keep]) + "\n")
    return out


WANTED = {
    "/hri_intent/events": "std_msgs/String",
    "/humans/persons/tracked": "hri_msgs/IdsList",
    "/humans/bodies/tracked": "hri_msgs/IdsList",
    "/humans/persons/known": "hri_msgs/IdsList",
    "/hri_intent/potential_intent": "hri_intent/PotentialIntent",
    "/tf": "tf2_msgs/TFMessage",
}


def _publications(domain_id: int):
    """The DDS publications on the network and the latest ros_discovery_info of each participant."""
    from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic

    dp = DomainParticipant(domain_id)
    pubs = BuiltinDataReader(dp, BuiltinTopicDcpsPublication)
    info_type = dds.dds_type("rmw_dds_common/ParticipantEntitiesInfo", dds.gid_size())
    info = DataReader(dp, Topic(dp, "ros_discovery_info", info_type), _qos(transient_local=True))
    return dp, pubs, info


def test_demo_delivers_its_gestures_and_one_ids_list_per_frame(domain, tmp_path):
    from cyclonedds.core import Policy

    listener = Listener(domain, WANTED)
    dp, pubs, info = _publications(domain)
    events = tmp_path / "events.jsonl"
    run = _hri_intent("demo", "--ros2", "--fast", "--events", str(events))
    assert run.returncode == 0, run.stderr
    got = listener.result()
    lines = events.read_text().splitlines()
    assert [s.data for s in got["/hri_intent/events"]] == lines  # every event in order, as --events wrote it
    gestures = [e["label"] for e in map(json.loads, lines) if e["type"] == "gesture"]
    assert gestures == DEMO_GESTURES
    persons = got["/humans/persons/tracked"]
    assert len(persons) == DEMO_FRAMES and len(got["/humans/bodies/tracked"]) == DEMO_FRAMES
    stamps = [(m.header.stamp.sec, m.header.stamp.nanosec) for m in persons]
    assert stamps == sorted(stamps) and persons[0].header.frame_id == "camera"
    assert ["p0"] in [m.ids for m in persons]
    people = sorted({i for m in persons for i in m.ids}, key=lambda i: int(i[1:]))
    assert got["/humans/persons/known"][-1].ids == people  # every person seen, in the order seen
    assert len(got["/hri_intent/potential_intent"]) > DEMO_FRAMES / 2 and got["/tf"] == []  # no faces in the demo

    # as the network saw them: ROS 2's names, plain CDR, the QoS of the README's table
    seen = {}
    for p in pubs.read(N=10_000):
        seen.setdefault(p.topic_name, p)
    assert seen["rt/humans/persons/tracked"].type_name == "hri_msgs::msg::dds_::IdsList_"
    assert seen["rt/hri_intent/potential_intent"].type_name == "hri_intent::msg::dds_::PotentialIntent_"
    assert seen["rt/hri_intent/events"].type_name == "std_msgs::msg::dds_::String_"
    for name in ("rt/humans/persons/tracked", "rt/humans/persons/p0/face_id", "rt/humans/persons/known"):
        q = seen[name].qos
        assert isinstance(q[Policy.Reliability], Policy.Reliability.Reliable), name
        assert q[Policy.DataRepresentation] == Policy.DataRepresentation(use_cdrv0_representation=True), name
    assert seen["rt/humans/persons/tracked"].qos[Policy.Durability] == Policy.Durability.Volatile
    assert seen["rt/humans/persons/p0/face_id"].qos[Policy.Durability] == Policy.Durability.TransientLocal
    assert seen["rt/humans/persons/known"].qos[Policy.Durability] == Policy.Durability.TransientLocal
    # the node on ROS 2's graph: named, its writers those publications
    nodes = [n for s in info.take(N=1000) if hasattr(s, "gid") for n in s.node_entities_info_seq]
    mine = [n for n in nodes if n.node_name == "hri_intent"]
    assert mine and mine[0].node_namespace == "/"
    gids = {bytes(g.data)[:16] for n in mine for g in n.writer_gid_seq}
    assert seen["rt/humans/persons/tracked"].key.bytes in gids
    print("\nreceived per topic:", {t: len(v) for t, v in got.items()}, file=sys.stderr)
    del pubs, info, dp


def test_a_late_subscriber_gets_the_latched_ids(domain, tmp_path):
    clip = _clip(tmp_path, 0.0, 3.0)  # person 0 from the first frame; 3 s at the recording's pace
    proc = subprocess.Popen(
        [sys.executable, "-m", "hri_intent", "run", "--source", str(clip), "--ros2", "--robot", "none"],
        env={**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)},
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        appeared = proc.stdout.readline()  # the first event: person 0 appeared, its ids published
        assert json.loads(appeared)["type"] == "person_appeared"
        time.sleep(0.5)
        late = Listener(
            domain,
            {
                "/humans/persons/p0/face_id": "std_msgs/String",
                "/humans/persons/p0/body_id": "std_msgs/String",
                "/humans/persons/known": "hri_msgs/IdsList",
            },
            transient_local=True,
        )
        face = late.wait_for("/humans/persons/p0/face_id", 1)
        body = late.wait_for("/humans/persons/p0/body_id", 1)
        known = late.wait_for("/humans/persons/known", 1)
    finally:
        out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert [m.data for m in face] == ["f0"] and [m.data for m in body] == ["b0"]
    assert known[0].ids == ["p0"]
    late.result(quiet_s=0.0)


# ------------------------------------------------------------------ bytes: rosbags' CDR


def _rosbags_store():
    """rosbags' ROS 2 store (Jazzy) with the project's hri_msgs and hri_intent definitions registered."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    for t in messages.HRI_TYPES:
        pkg, name = t.split("/")
        store.register(get_types_from_msg(messages.definition(t, 2), f"{pkg}/msg/{name}"))
    return store


def _to_rosbags(store, typename: str, value: dict):
    from rosbags.typesys.base import Nodetype

    _, fields = store.fielddefs[typename]
    kwargs = {}
    for name, (kind, detail) in fields:
        v = value[name]
        if kind == Nodetype.NAME:
            v = _to_rosbags(store, detail, v)
        elif kind in (Nodetype.ARRAY, Nodetype.SEQUENCE):
            (sub_kind, sub), _ = detail
            if sub_kind == Nodetype.NAME:
                v = [_to_rosbags(store, sub, x) for x in v]
            elif sub[0] != "string":
                dtype = {"char": "uint8", "byte": "uint8"}.get(sub[0], sub[0])
                v = np.frombuffer(v, np.uint8) if isinstance(v, bytes) else np.asarray(v, dtype=dtype)
        kwargs[name] = v
    return store.types[typename](**kwargs)


def _sample_messages() -> list[topics.Message]:
    """Messages of one frame with a person (a face, a body with missing joints), and of events."""
    from hri_intent import _core
    from hri_intent.live.engagement import EngagementState
    from hri_intent.live.system import PersonState
    from hri_intent.observations import FaceObservation

    j = np.zeros((25, 3))
    j[1], j[2], j[5] = (320, 180, 0.9), (300, 200, 0.8), (340, 201, 0.7)
    face = FaceObservation(np.array([0.1, 0.0, 1.2]), np.asarray(_core.openface_rotation(0.2, 0.1, 0.0)))
    st = PersonState(3, 0.0, 1.0, state=EngagementState.ENGAGED, joints=j, face=face)

    class Intent:
        gaze, head, posture, fused, potential_intent = 0.9, float("nan"), 0.5, 0.7, True
        measured, gaze_distance_m = ("gaze", "posture"), 0.3

    st.intent = Intent()

    class F:
        t_s, image_size = 1.0, (640, 480)

    out = topics.frame_messages(1_700_000_000_123_456_789, F, {3: st}, "cam")
    out += topics.event_messages([{"type": "person_appeared", "t": 1.0, "person": 3}])
    out.append(topics.known_message(out[0].fields["header"], ["p0", "p3"]))
    return out


def test_the_bytes_on_the_wire_are_rosbags_cdr(domain):
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic

    store = _rosbags_store()
    sample = _sample_messages()
    by_topic = {m.topic: m for m in sample}
    assert {"/tf", "/hri_intent/potential_intent", "/humans/bodies/b3/skeleton2d"} <= set(by_topic)
    images = {
        "/cam/image_raw": (
            "sensor_msgs/Image",
            {
                "header": topics._header(5, "cam"),
                "height": 2,
                "width": 3,
                "encoding": "rgb8",
                "is_bigendian": 0,
                "step": 9,
                "data": bytes(range(18)),
            },
        ),
        "/cam/camera_info": (
            "sensor_msgs/CameraInfo",
            {
                "header": topics._header(5, "cam"),
                "height": 480,
                "width": 640,
                "distortion_model": "plumb_bob",
                "d": [0.1, -0.2, 0.0, 0.0, 0.01],
                "k": [500.0, 0, 320, 0, 510.0, 240, 0, 0, 1],
                "r": [1.0, 0, 0, 0, 1, 0, 0, 0, 1],
                "p": [500.0, 0, 320, 0, 0, 510.0, 240, 0, 0, 0, 1, 0],
                "binning_x": 0,
                "binning_y": 0,
                "roi": {"x_offset": 1, "y_offset": 2, "height": 3, "width": 4, "do_rectify": True},
            },
        ),
        "/hri_intent/robot/touch": ("std_msgs/Bool", {"data": True}),
    }
    wanted = {m.topic: m.type for m in sample} | {t: ty for t, (ty, _) in images.items()}
    listener = Listener(domain, wanted, raw=True)
    writer_dp = DomainParticipant(domain)
    values = [(m.topic, m.type, m.fields) for m in sample] + [(t, ty, v) for t, (ty, v) in images.items()]
    writers = []
    for topic, msg_type, value in values:  # the writers the node makes, in a participant of the test's
        t = Topic(writer_dp, dds.dds_topic(topic), dds.dds_type(msg_type))
        writers.append((DataWriter(writer_dp, t, dds.DEFAULT_QOS.qos()), topic, msg_type, value))
    time.sleep(1.0)  # discovery
    for w, _, msg_type, value in writers:
        w.write(dds.to_dds(dds.dds_type(msg_type), value))
    for _, topic, _, _ in writers:
        listener.wait_for(topic, 1)
    listener.result(quiet_s=0.2)
    for _, topic, msg_type, value in writers:
        (wire,) = listener.raw[topic]
        pkg, name = msg_type.split("/")
        expect = store.serialize_cdr(_to_rosbags(store, f"{pkg}/msg/{name}", value), f"{pkg}/msg/{name}")
        assert wire[:4] == b"\x00\x01\x00\x00", topic  # CDR little-endian (XCDR1), no options
        # the writer pads a sample to a multiple of 4 bytes with zeros (readers go by the data's own lengths)
        assert wire[: len(expect)] == bytes(expect) and set(wire[len(expect) :]) <= {0}, topic
        assert len(wire) - len(expect) < 4, topic
    nan = listener.got["/hri_intent/potential_intent"][0]
    assert math.isnan(nan.head) and nan.gaze == pytest.approx(0.9)
    del writers, writer_dp


@pytest.mark.parametrize("distro, size", [("humble", 24), ("jazzy", 16), ("kilted", 16)])
def test_discovery_info_is_rosbags_cdr_of_each_distro(distro, size):
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(
        {"humble": Stores.ROS2_HUMBLE, "jazzy": Stores.ROS2_JAZZY, "kilted": Stores.ROS2_KILTED}[distro]
    )
    assert dds.gid_size(distro) == size
    gid = bytes(range(1, 17)).ljust(size, b"\0")
    value = {
        "gid": {"data": gid},
        "node_entities_info_seq": [
            {
                "node_namespace": "/",
                "node_name": "hri_intent",
                "reader_gid_seq": [{"data": gid}],
                "writer_gid_seq": [{"data": gid}, {"data": gid[::-1]}],
            }
        ],
    }
    cls = dds.dds_type("rmw_dds_common/ParticipantEntitiesInfo", size)
    ours = cls.serialize(dds.to_dds(cls, value), use_version_2=False)
    t = "rmw_dds_common/msg/ParticipantEntitiesInfo"
    expect = bytes(store.serialize_cdr(_to_rosbags(store, t, value), t))
    assert ours[: len(expect)] == expect and len(ours) - len(expect) < 4


def test_the_definitions_are_the_ros2_releases():
    """Our .msg files of the standard types have the fields of ROS 2's own (rosbags' Jazzy store)."""
    from rosbags.typesys import Stores, get_typestore
    from rosbags.typesys.base import Nodetype

    store = get_typestore(Stores.ROS2_JAZZY)

    def shape(kind, detail):
        if kind == Nodetype.BASE:
            return detail[0].replace("char", "uint8"), "scalar", 0
        if kind == Nodetype.NAME:
            return detail.replace("/msg/", "/"), "scalar", 0
        (sub_kind, sub), n = detail
        base = sub.replace("/msg/", "/") if sub_kind == Nodetype.NAME else sub[0].replace("char", "uint8")
        return base, "array" if kind == Nodetype.ARRAY else "sequence", n

    for msg_type in (
        "std_msgs/Header",
        "std_msgs/String",
        "std_msgs/Bool",
        "builtin_interfaces/Time",
        "geometry_msgs/TransformStamped",
        "geometry_msgs/Transform",
        "geometry_msgs/Vector3",
        "geometry_msgs/Quaternion",
        "tf2_msgs/TFMessage",
        "sensor_msgs/Image",
        "sensor_msgs/CompressedImage",
        "sensor_msgs/CameraInfo",
        "sensor_msgs/RegionOfInterest",
        "rmw_dds_common/Gid",
        "rmw_dds_common/NodeEntitiesInfo",
        "rmw_dds_common/ParticipantEntitiesInfo",
    ):
        pkg, name = msg_type.split("/")
        _, upstream = store.fielddefs[f"{pkg}/msg/{name}"]
        ours = [(f.name, f.base, f.shape, f.n) for f in dds._spec(msg_type)]
        assert ours == [(n, *shape(k, d)) for n, (k, d) in upstream], msg_type


def test_ros2_names():
    assert dds.dds_topic("/humans/persons/p0/face_id") == "rt/humans/persons/p0/face_id"
    assert dds.dds_type_name("hri_msgs/IdsList") == "hri_msgs::msg::dds_::IdsList_"
    with pytest.raises(ValueError):
        dds.dds_topic("relative")


# ------------------------------------------------------------------ the robot's side


def test_a_touch_closes_a_handshake(domain, tmp_path):
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic

    clip = _clip(tmp_path, 15.5, 24.0)  # person 1: engaged at 18.8 s, the right handshake at 21.4 s
    actions = Listener(domain, {"/hri_intent/robot/actions": "std_msgs/String"})
    dp = DomainParticipant(domain)
    bool_type = dds.dds_type("std_msgs/Bool")
    touch = DataWriter(dp, Topic(dp, "rt/hri_intent/robot/touch", bool_type), _qos(keep_all=False))
    answered = threading.Event()

    def answer():  # the robot's hand: touched once the arm is up
        while not answered.is_set():
            if any(json.loads(s.data)["action"] == "raise_arm" for s in actions.got["/hri_intent/robot/actions"]):
                touch.write(bool_type(data=True))
                answered.set()
            time.sleep(0.02)

    threading.Thread(target=answer, daemon=True).start()
    events = tmp_path / "events.jsonl"
    run = _hri_intent("run", "--source", str(clip), "--ros2", "--events", str(events), robot="ros")
    answered.set()
    assert run.returncode == 0, run.stderr
    got = [json.loads(s.data) for s in actions.result()["/hri_intent/robot/actions"]]
    assert got[:3] == [
        {"action": "raise_arm", "args": ["right"]},
        {"action": "shake", "args": ["right"]},
        {"action": "lower_arms", "args": []},
    ]
    logged = [(e["action"], e["t"]) for e in map(json.loads, events.read_text().splitlines()) if "action" in e]
    assert [a for a, _ in logged[:3]] == ["raise_arm", "shake", "lower_arms"]
    assert logged[1][1] - logged[0][1] < 2.0  # shaken at the touch, long before the 5 s timeout


def test_without_a_touch_the_raised_hand_times_out(domain, tmp_path):
    clip = _clip(tmp_path, 15.5, 24.0)
    actions = Listener(domain, {"/hri_intent/robot/actions": "std_msgs/String"})
    events = tmp_path / "events.jsonl"
    run = _hri_intent(
        "run", "--source", str(clip), "--ros2", "--touch-timeout", "1", "--events", str(events), robot="ros"
    )
    assert run.returncode == 0, run.stderr
    got = [json.loads(s.data)["action"] for s in actions.result()["/hri_intent/robot/actions"]]
    assert got[:2] == ["raise_arm", "lower_arms"] and "shake" not in got


def test_robot_ros_needs_a_ros(tmp_path):
    run = _hri_intent("demo", robot="ros")
    assert run.returncode == 2
    assert run.stderr.strip().splitlines()[-1] == (
        "hri-intent: error: --robot ros needs --ros (ROS 1) or --ros2 (ROS 2): the ROS its topics are on"
    )


# ------------------------------------------------------------------ a ROS 2 image topic as a source


class _Echo:
    """A front end that tells what it was given."""

    def __init__(self):
        self.K_file = None

    def process(self, img, t, i):
        return {"t": t, "i": i, "bgr": img[0, 0].tolist(), "shape": list(img.shape), "K": self.K_file}


@pytest.mark.parametrize("encoding", ["rgb8", "bgr8", "mono8", "png", "bad"])
def test_a_ros2_image_topic_is_a_source(domain, encoding):
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic

    from hri_intent.observations import SourceStats
    from hri_intent.ros.ros2 import Ros2ImageSource

    compressed = encoding == "png"
    if compressed:
        cv2 = pytest.importorskip("cv2")
    topic = "/cam/image_raw/compressed" if compressed else "/cam/image_raw"
    msg_type = "sensor_msgs/CompressedImage" if compressed else "sensor_msgs/Image"
    dp = DomainParticipant(domain)
    img_type, info_type = dds.dds_type(msg_type), dds.dds_type("sensor_msgs/CameraInfo")
    pub = DataWriter(dp, Topic(dp, dds.dds_topic(topic), img_type), dds.SENSOR_QOS.qos())
    info = DataWriter(dp, Topic(dp, "rt/cam/camera_info", info_type), dds.SENSOR_QOS.qos())
    K = {"height": 24, "width": 32, "k": [400.0, 0, 16, 0, 410.0, 12, 0, 0, 1]}
    stats = SourceStats()
    src = Ros2ImageSource(topic, _Echo, stats=stats, idle_s=1.0)
    assert src.msg_type == msg_type  # a publisher's type, as discovered

    def camera():
        while not pub.get_matched_subscriptions():
            time.sleep(0.02)
        time.sleep(0.3)  # the CameraInfo reader too
        for i in range(10):
            rgb = np.zeros((24, 32, 3), np.uint8)
            rgb[..., 0], rgb[..., 1], rgb[..., 2] = 10 * i, 100 + i, 200
            stamp = {"sec": 1_700_000_000, "nanosec": 100_000_000 * i}
            if compressed:
                ok, data = cv2.imencode(".png", np.ascontiguousarray(rgb[..., ::-1]))
                value = {"header": {"stamp": stamp, "frame_id": "cam"}, "format": "png", "data": data.tobytes()}
            else:
                channels = {"rgb8": rgb, "bgr8": rgb[..., ::-1], "mono8": rgb[..., :1], "bad": rgb[..., :1]}
                pixels = np.ascontiguousarray(channels[encoding])
                value = {
                    "header": {"stamp": stamp, "frame_id": "cam"},
                    "height": 24,
                    "width": 32,
                    "encoding": "mono8" if encoding == "bad" else encoding,
                    "step": 32 * pixels.shape[2],
                    "data": pixels.tobytes()[: 100 if encoding == "bad" else None],
                }
            info.write(dds.to_dds(info_type, K))  # a camera driver's CameraInfo comes with each image
            pub.write(dds.to_dds(img_type, value))
            time.sleep(0.1)
        dds._delete(pub)  # the camera goes: its readers see the writer's end, a sample without data

    threading.Thread(target=camera, daemon=True).start()
    with src:
        frames = list(src)
    if encoding == "bad":  # too little data: every image skipped as a bad frame
        assert frames == [] and stats.bad_frames == 10
        return
    assert len(frames) >= 5  # a slow consumer drops images, never queues them
    for f in frames:
        i = (f["bgr"][1] - 100) if encoding != "mono8" else f["bgr"][0] // 10
        expect = {"mono8": [10 * i] * 3}.get(encoding, [200, 100 + i, 10 * i])
        assert f["bgr"] == expect and f["shape"] == [24, 32, 3]
        i0 = (frames[0]["bgr"][1] - 100) if encoding != "mono8" else frames[0]["bgr"][0] // 10
        assert f["t"] == pytest.approx(0.1 * (i - i0), abs=1e-6)  # header stamps
    assert src.origin_s == pytest.approx(1_700_000_000 + 0.1 * i0)
    assert frames[-1]["K"].tolist() == [[400.0, 0, 16], [0, 410.0, 12], [0, 0, 1]]  # from CameraInfo


# ------------------------------------------------------------------ without the extra


def test_without_cyclonedds_a_one_line_error(tmp_path):
    code = (
        "import sys; sys.modules['cyclonedds'] = None; from hri_intent.cli import main; "
        "sys.exit(main(['demo', '--ros2', '--robot', 'none']))"
    )
    run = subprocess.run(
        [sys.executable, "-c", code],
        env={**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)},
        capture_output=True,
        text=True,
    )
    assert run.returncode == 2
    last = run.stderr.strip().splitlines()[-1]
    assert last.startswith("hri-intent: error: --ros2 and ros2: sources need the ros2 extra: ")
    assert "pip install 'hri_intent[ros2]'" in last and "Traceback" not in run.stderr
