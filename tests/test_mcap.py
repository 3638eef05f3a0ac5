"""ROS 2 bags (MCAP) without ROS 2: the demo recorded with --record-mcap and
read back with the mcap reader, checked against the --events lines; the CDR
bytes against hand-encoded ones; images of a bag as a source."""

from __future__ import annotations

import json
import os
import struct
import sys
from pathlib import Path

import numpy as np
import pytest

mcap_reader = pytest.importorskip("mcap.reader")
from mcap_ros2.decoder import DecoderFactory  # noqa: E402
from mcap_ros2.writer import Writer  # noqa: E402

from hri_intent.cli import main  # noqa: E402
from hri_intent.observations import RecordingError  # noqa: E402
from hri_intent.ros import RosUnavailable  # noqa: E402
from hri_intent.ros.mcap_io import BagImageSource, McapSink  # noqa: E402
from hri_intent.ros.messages import ros2_msgdef  # noqa: E402
from hri_intent.ros.topics import Message  # noqa: E402

DEMO_FRAMES = 678  # rows of the bundled demo recording
DEMO_GESTURES = ["wave_right", "handshake_right", "wave_left", "bow"]  # what the demo finds (README: CLI)


def _decoded(path: Path, topics=None):
    with path.open("rb") as f:
        reader = mcap_reader.make_reader(f, decoder_factories=[DecoderFactory()])
        return [(s, c, m, d) for s, c, m, d in reader.iter_decoded_messages(topics=topics, log_time_order=True)]


@pytest.fixture(scope="module")
def demo_bag(tmp_path_factory):
    out = tmp_path_factory.mktemp("bag")
    bag, events = out / "demo.mcap", out / "events.jsonl"
    assert main(["demo", "--record-mcap", str(bag), "--events", str(events), "--robot", "none", "--no-progress"]) == 0
    return bag, events.read_text().splitlines()


def test_demo_events_decode_to_the_events_lines(demo_bag):
    bag, lines = demo_bag
    got = _decoded(bag, ["/hri_intent/events"])
    assert [d.data for _, _, _, d in got] == lines
    gestures = [json.loads(x)["label"] for x in lines if json.loads(x)["type"] == "gesture"]
    assert gestures == DEMO_GESTURES
    for schema, channel, _message, _ in got:
        assert schema.name == "std_msgs/msg/String" and schema.encoding == "ros2msg"
        assert channel.message_encoding == "cdr"
    # a message's log time is the event's time on the recording's clock
    t = [(m.log_time, json.loads(d.data)["t"]) for _, _, m, d in got]
    assert all(abs((a[0] - t[0][0]) / 1e9 - (a[1] - t[0][1])) < 1e-6 for a in t)


def test_demo_bag_has_the_ros4hri_topics(demo_bag):
    bag, lines = demo_bag
    with bag.open("rb") as f:
        reader = mcap_reader.make_reader(f)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
    topics = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
    # rosbag2's ros2msg layout: dependencies after 80 '=' and "MSG: pkg/msg/Type"
    ids_schema = next(s for s in summary.schemas.values() if s.name == "hri_msgs/msg/IdsList").data.decode()
    assert ids_schema.split("\n" + "=" * 80 + "\n")[1].startswith("MSG: std_msgs/msg/Header\n")
    counts = {summary.channels[k].topic: v for k, v in summary.statistics.channel_message_counts.items()}
    for t in ("/humans/bodies/tracked", "/humans/faces/tracked", "/humans/persons/tracked"):
        assert topics[t] == "hri_msgs/msg/IdsList" and counts[t] == DEMO_FRAMES
    appeared = [json.loads(x)["person"] for x in lines if json.loads(x)["type"] == "person_appeared"]
    for pid in appeared:
        assert topics[f"/humans/persons/p{pid}/engagement_status"] == "hri_msgs/msg/EngagementLevel"
        assert topics[f"/humans/bodies/b{pid}/skeleton2d"] == "hri_msgs/msg/Skeleton2D"
    # one PotentialIntent per seen person and frame = one skeleton per seen body and frame
    skeletons = sum(v for t, v in counts.items() if t.endswith("/skeleton2d"))
    assert counts["/hri_intent/potential_intent"] == skeletons > DEMO_FRAMES / 2


def test_demo_bag_messages_decode(demo_bag):
    bag, _ = demo_bag
    tracked = _decoded(bag, ["/humans/persons/tracked"])
    assert tracked[0][3].ids == ["p0"] and tracked[0][3].header.frame_id == "camera"
    stamps = [d.header.stamp.sec * 10**9 + d.header.stamp.nanosec for *_, d in tracked]
    assert stamps == [m.log_time for _, _, m, _ in tracked] and stamps == sorted(stamps)
    (_, _, _, sk), *_ = _decoded(bag, ["/humans/bodies/b0/skeleton2d"])
    assert len(sk.skeleton) == 18 and all(0 <= p.x <= 1 and 0 <= p.y <= 1 for p in sk.skeleton)
    intents = [d for *_, d in _decoded(bag, ["/hri_intent/potential_intent"])]
    assert {d.person_id for d in intents} == {"p0", "p1", "p2", "p3"}
    assert any(d.potential_intent for d in intents) and any(not d.potential_intent for d in intents)
    assert all(d.posture_measured == np.isfinite(d.posture) for d in intents)


def _cdr(message_type: str, fields: dict) -> bytes:
    import io

    buf = io.BytesIO()
    w = Writer(buf)
    w.write_message(
        "/x",
        w.register_msgdef(f"{message_type.split('/')[0]}/msg/{message_type.split('/')[1]}", ros2_msgdef(message_type)),
        fields,
        log_time=1,
    )
    w.finish()
    buf.seek(0)
    (msg,) = [m for _, _, m in mcap_reader.make_reader(buf).iter_messages()]
    return msg.data


def _string(s: str, offset: int) -> tuple[bytes, int]:
    """A CDR string at ``offset`` (from the start of the payload): aligned length
    (with the NUL), bytes, NUL."""
    pad = (-offset) % 4
    b = b"\0" * pad + struct.pack("<I", len(s) + 1) + s.encode() + b"\0"
    return b, offset + len(b)


def test_cdr_bytes_match_a_hand_encoding():
    enc = b"\x00\x01\x00\x00"  # CDR, little endian
    assert _cdr("std_msgs/String", {"data": "hi"}) == enc + struct.pack("<I", 3) + b"hi\0"
    header = {"stamp": {"sec": 7, "nanosec": 9}, "frame_id": "cam"}
    body = struct.pack("<iI", 7, 9)
    s, off = _string("cam", len(body))
    body += s
    pad = (-off) % 4
    body += b"\0" * pad + struct.pack("<I", 2)
    off += pad + 4
    for x in ("p0", "p12"):
        s, off = _string(x, off)
        body += s
    assert _cdr("hri_msgs/IdsList", {"header": header, "ids": ["p0", "p12"]}) == enc + body
    # Skeleton2D (ROS 2 release): a fixed array of 18 points, no length before it
    pts = [{"x": k / 18, "y": 1 - k / 18, "c": 0.5} for k in range(18)]
    s, off = _string("cam", 8)
    expect = (
        struct.pack("<iI", 7, 9)
        + s
        + b"\0" * ((-off) % 4)
        + b"".join(struct.pack("<3f", p["x"], p["y"], p["c"]) for p in pts)
    )
    assert _cdr("hri_msgs/Skeleton2D", {"header": header, "skeleton": pts}) == enc + expect


# ------------------------------------------------------------------ bags as sources

# the Header and Time definitions every message definition below ends with
HEADER_MSGDEFS = """================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
"""
IMAGE_MSGDEF = (
    """std_msgs/Header header
uint32 height
uint32 width
string encoding
uint8 is_bigendian
uint32 step
uint8[] data
"""
    + HEADER_MSGDEFS
)
CAMERA_INFO_MSGDEF = (
    """std_msgs/Header header
uint32 height
uint32 width
string distortion_model
float64[] d
float64[9] k
float64[9] r
float64[12] p
uint32 binning_x
uint32 binning_y
RegionOfInterest roi
================================================================================
MSG: sensor_msgs/RegionOfInterest
uint32 x_offset
uint32 y_offset
uint32 height
uint32 width
bool do_rectify
"""
    + HEADER_MSGDEFS
)
K = [[500.0, 0, 256], [0, 510.0, 256], [0, 0, 1]]


def _write_image_bag(
    path: Path, images_rgb: list[np.ndarray], t0_ns: int = 1_700_000_000_000_000_000, dt_s: float = 0.1, pad: int = 0
) -> None:
    """rgb8 images (rows padded by ``pad`` bytes) on /cam/image_raw, one CameraInfo on /cam/camera_info."""
    with path.open("wb") as f:
        w = Writer(f)
        img_schema = w.register_msgdef("sensor_msgs/msg/Image", IMAGE_MSGDEF)
        info_schema = w.register_msgdef("sensor_msgs/msg/CameraInfo", CAMERA_INFO_MSGDEF)
        h, wd = images_rgb[0].shape[:2]
        w.write_message(
            "/cam/camera_info",
            info_schema,
            {
                "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "cam"},
                "height": h,
                "width": wd,
                "distortion_model": "plumb_bob",
                "d": [0.0] * 5,
                "k": sum(K, []),
                "r": [1.0, 0, 0, 0, 1, 0, 0, 0, 1],
                "p": [0.0] * 12,
                "binning_x": 0,
                "binning_y": 0,
                "roi": {"x_offset": 0, "y_offset": 0, "height": 0, "width": 0, "do_rectify": False},
            },
            log_time=t0_ns,
        )
        for i, img in enumerate(images_rgb):
            rows = np.concatenate([img.reshape(h, -1), np.full((h, pad), 7, np.uint8)], axis=1)
            ns = t0_ns + round(i * dt_s * 1e9)
            w.write_message(
                "/cam/image_raw",
                img_schema,
                {
                    "header": {"stamp": {"sec": ns // 10**9, "nanosec": ns % 10**9}, "frame_id": "cam"},
                    "height": h,
                    "width": wd,
                    "encoding": "rgb8",
                    "is_bigendian": 0,
                    "step": wd * 3 + pad,
                    "data": rows.tobytes(),
                },
                log_time=ns,
            )
        w.finish()


class EchoFrontEnd:
    """Stands in for MediaPipe: keeps the images and the camera matrix it was given."""

    def __init__(self):
        self.K_file, self.seen = None, []

    def process(self, img, t, i):
        self.seen.append((img, t, i, self.K_file))
        return (t, i)


def test_bag_images_reach_the_front_end_as_bgr_with_the_bag_intrinsics(tmp_path):
    rng = np.random.default_rng(3)
    images = [rng.integers(0, 256, (24, 32, 3), dtype=np.uint8) for _ in range(4)]
    bag = tmp_path / "cam.mcap"
    _write_image_bag(bag, images, pad=4)
    fe = EchoFrontEnd()
    src = BagImageSource(bag, "/cam/image_raw", lambda: fe)
    assert [f for f in src] == [(pytest.approx(0.1 * i), i) for i in range(4)]
    assert src.origin_s == pytest.approx(1.7e9)
    for (img, _t, _i, k), rgb in zip(fe.seen, images):
        assert np.array_equal(img, rgb[:, :, ::-1]) and np.array_equal(k, K)


def test_bag_source_errors_are_one_line(tmp_path, capsys):
    bag = tmp_path / "cam.mcap"
    _write_image_bag(bag, [np.zeros((4, 4, 3), np.uint8)])
    with pytest.raises(RecordingError, match=r"no topic /nope \(image topics: /cam/image_raw\)"):
        BagImageSource(bag, "/nope", EchoFrontEnd)
    with pytest.raises(RecordingError, match="carries sensor_msgs/msg/CameraInfo"):
        BagImageSource(bag, "/cam/camera_info", EchoFrontEnd)
    (tmp_path / "junk.mcap").write_bytes(b"not an mcap file")
    for spec in (f"{tmp_path}/missing.mcap:/cam/image_raw", f"{tmp_path}/junk.mcap:/cam/image_raw"):
        assert main(["run", "--source", spec, "--robot", "none"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("hri-intent: error:"), err


def test_a_missing_mcap_extra_names_it(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "mcap_ros2.writer", None)  # as if not installed
    with pytest.raises(RosUnavailable, match=r"pip install 'hri_intent\[mcap\]'"):
        McapSink(tmp_path / "x.mcap")
    assert main(["demo", "--record-mcap", str(tmp_path / "x.mcap"), "--robot", "none"]) == 2
    err = capsys.readouterr().err
    assert err.strip().splitlines()[-1].startswith("hri-intent: error: MCAP files need the mcap extra")
    assert "Traceback" not in err


def test_a_sink_writes_what_it_is_given(tmp_path):
    sink = McapSink(tmp_path / "one.mcap")
    sink.write(Message("/hri_intent/events", "std_msgs/String", {"data": "{}"}), 5)
    sink.close()
    ((schema, channel, message, decoded),) = _decoded(tmp_path / "one.mcap")
    assert (channel.topic, message.log_time, decoded.data) == ("/hri_intent/events", 5, "{}")


# ------------------------------------------------------------------ a bag through MediaPipe


def _vision_available() -> bool:
    if os.environ.get("HRI_INTENT_REQUIRE_VISION") == "1":
        return True
    try:
        import cv2  # noqa: F401
        import mediapipe  # noqa: F401
    except ImportError:
        return False
    return True


@pytest.mark.skipif(not _vision_available(), reason="the vision extra (mediapipe, OpenCV) is not installed")
def test_a_bag_of_a_real_photo_through_the_system_gives_a_face_frame(tmp_path):
    from skimage import data

    bag, out, events = tmp_path / "astro.mcap", tmp_path / "out.mcap", tmp_path / "events.jsonl"
    _write_image_bag(bag, [data.astronaut()] * 20, dt_s=1 / 15)  # 512 x 512 RGB, 1.3 s
    assert (
        main(
            [
                "run",
                "--source",
                f"{bag}:/cam/image_raw",
                "--record-mcap",
                str(out),
                "--events",
                str(events),
                "--robot",
                "none",
                "--workers",
                "1",
                "--max-faces",
                "1",
                "--camera-frame",
                "cam",
            ]
        )
        == 0
    )
    lines = [json.loads(x) for x in events.read_text().splitlines()]
    assert lines[0]["type"] == "person_appeared" and any(e["type"] == "intent_changed" and e["intent"] for e in lines)
    tfs = [d for *_, d in _decoded(out, ["/tf"])]
    assert len(tfs) >= 15
    tf = tfs[-1].transforms[0]
    assert tf.child_frame_id == "face_f0" and tf.header.frame_id == "cam"
    assert 0.3 < tf.transform.translation.z < 1.5  # about an arm's length in front of the camera
    from scipy.spatial.transform import Rotation

    q = tf.transform.rotation
    out_of_face = Rotation.from_quat([q.x, q.y, q.z, q.w]).apply([1, 0, 0])
    assert out_of_face[2] < -0.9  # a frontal face looks back at the camera (-z)
    # stamps on the bag's clock
    (_, _, m, _), *_ = _decoded(out, ["/humans/faces/tracked"])
    assert m.log_time == 1_700_000_000_000_000_000
