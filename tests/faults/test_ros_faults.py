"""Faults of the ROS parts: bad images on a ROS topic or in a bag are skipped
and counted, and too many in a row stop the source; a dead or restarted
master neither freezes the run loop nor leaves the node unknown to it; a
silent topic is waited for with ``reconnect``; a bag cut short is read up to
the cut; a full disk under an MCAP recording is a one-line error.

The ROS cases run processes against a roscore of their own (a free loopback
port, stopped at the end of each test), as tests/test_ros.py does; they are
skipped without Debian's rospy, except when HRI_INTENT_REQUIRE_ROS=1. Run as
a script, this file is their helper processes (``python test_ros_faults.py ROLE ...``).
"""

from __future__ import annotations

import json
import logging
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import hri_intent

# the hri_intent this test imports (installed, or the source tree with its built core), for the subprocesses
PACKAGE_PARENT = str(Path(hri_intent.__file__).resolve().parents[1])
HERE = Path(__file__).resolve()
STAMP0_S = 1_700_000_000


# ------------------------------------------------------------------ helper processes (run as a script)


def _image(kind: str, i: int):
    """A sensor_msgs Image or CompressedImage of ``kind``, 48 x 64, the red channel = ``i``."""
    import cv2
    import rospy
    from sensor_msgs.msg import CompressedImage, Image

    rgb = np.zeros((48, 64, 3), np.uint8)
    rgb[..., 0], rgb[..., 2] = i, 200
    if kind == "jpeg":
        m = CompressedImage(format="jpeg", data=cv2.imencode(".jpg", rgb[:, :, ::-1])[1].tobytes())
    elif kind == "badjpeg":
        m = CompressedImage(format="jpeg", data=b"\xff\xd8\xff\xe0 not a JPEG")
    elif kind == "good":
        m = Image(height=48, width=64, encoding="rgb8", step=192, data=rgb.tobytes())
    elif kind == "mono16":
        m = Image(height=48, width=64, encoding="mono16", step=128, data=np.full((48, 64), i * 257, "<u2").tobytes())
    elif kind in ("yuv422", "16UC1"):
        m = Image(height=48, width=64, encoding=kind, step=128, data=bytes(48 * 128))
    elif kind == "empty":
        m = Image(height=0, width=0, encoding="rgb8", step=0, data=b"")
    elif kind == "short":
        m = Image(height=48, width=64, encoding="rgb8", step=192, data=bytes(100))
    else:
        raise ValueError(kind)
    m.header.stamp = rospy.Time(STAMP0_S, 0) + rospy.Duration.from_sec(0.1 * i)
    return m


def publish(topic: str, kinds: list[str]) -> None:
    """Says ``ready`` once registered; once a subscriber is connected, the
    images at 10 Hz (``pause``: 3.5 s without one)."""
    import rospy
    from sensor_msgs.msg import CompressedImage, Image

    rospy.init_node("camera", anonymous=True, disable_signals=True)
    cls = CompressedImage if topic.endswith("/compressed") else Image
    pub = rospy.Publisher(topic, cls, queue_size=None)
    print("ready", flush=True)
    while pub.get_num_connections() == 0:
        time.sleep(0.05)
    time.sleep(0.5)
    for i, kind in enumerate(kinds):
        if kind == "pause":
            time.sleep(3.5)
            continue
        pub.publish(_image(kind, i))
        time.sleep(0.1)
    time.sleep(0.3)
    rospy.signal_shutdown("done")


class _Echo:
    K_file = None

    def process(self, img, t, i):
        return {"t": round(t, 3), "i": i, "red": int(img[0, 0, 2]), "shape": list(img.shape)}


def consume(topic: str, n_images: int, max_bad_in_row: int, reconnect: bool) -> None:
    """RosImageSource (idle 1 s) with a front end that echoes its images: a JSON
    line per frame, then the source's counts; ends after ``n_images`` (frames
    and dropped images) when > 0. A RecordingError: its line on stderr, exit 2."""
    import rospy

    from hri_intent.observations import RecordingError, SourceStats
    from hri_intent.ros.node import RosImageSource

    stats = SourceStats(max_bad_in_row=max_bad_in_row)
    try:
        with RosImageSource(topic, _Echo, stats=stats, idle_s=1.0, reconnect=reconnect) as src:
            for frame in src:
                print(json.dumps(frame), flush=True)
                if 0 < n_images <= stats.frames + stats.dropped:
                    break
    except RecordingError as e:
        print(f"error: {e}", file=sys.stderr, flush=True)
        sys.exit(2)
    finally:
        rospy.signal_shutdown("done")
    print(json.dumps({"frames": stats.frames, "dropped": stats.dropped, "bad": stats.bad}), flush=True)


def flood(n_messages: int) -> None:
    """A Ros1Sink whose publisher takes 10 ms a message, given ``n_messages``
    events at once: one JSON line with the time the writes and close took and the drops."""
    from hri_intent.ros.node import Ros1Sink
    from hri_intent.ros.topics import Message

    sink = Ros1Sink(connect_timeout_s=0.5, queue_size=50, close_timeout_s=1.0)
    publish_one = sink._publish

    def slow(message):
        time.sleep(0.01)
        publish_one(message)

    sink._publish = slow
    t0 = time.monotonic()
    for k in range(n_messages):
        sink.write(Message("/hri_intent/events", "std_msgs/String", {"data": str(k)}), k)
    t1 = time.monotonic()
    sink.close()
    t2 = time.monotonic()
    print(json.dumps({"write_s": t1 - t0, "close_s": t2 - t1, "dropped": sink.dropped}), flush=True)


if __name__ == "__main__":
    # as the command line does: rospy configures the root logger its own way
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(levelname)s %(message)s"))
    logging.getLogger("hri_intent").addHandler(handler)
    logging.getLogger("hri_intent").setLevel(logging.INFO)
    logging.getLogger("hri_intent").propagate = False
    role, *rest = sys.argv[1:]
    if role == "publish":
        publish(rest[0], rest[1:])
    elif role == "consume":
        consume(rest[0], int(rest[1]), int(rest[2]), rest[3] == "reconnect")
    else:
        flood(int(rest[0]))
    sys.exit(0)


# ------------------------------------------------------------------ the tests

import pytest  # noqa: E402

mcap_reader = pytest.importorskip("mcap.reader")
from mcap_ros2.writer import Writer  # noqa: E402

from hri_intent.cli import main  # noqa: E402
from hri_intent.observations import RecordingError, SourceStats, TooManyBadFrames  # noqa: E402
from hri_intent.ros.mcap_io import BagImageSource, McapSink, read_messages  # noqa: E402
from hri_intent.ros.topics import Message  # noqa: E402
from tests.test_mcap import IMAGE_MSGDEF, EchoFrontEnd  # noqa: E402

DEMO = Path(__file__).resolve().parents[2] / "python" / "hri_intent" / "data" / "demo_recording.csv"


def _image_fields(kind: str, i: int, ns: int) -> dict:
    """A ROS 2 sensor_msgs/Image of ``kind`` (good: rgb8 48 x 64, the red channel = ``i``, green
    and blue noise, as a camera's images do not compress to nothing)."""
    rgb = np.random.default_rng(i).integers(0, 256, (48, 64, 3), dtype=np.uint8)
    rgb[..., 0] = i
    fields = {"height": 48, "width": 64, "encoding": "rgb8", "is_bigendian": 0, "step": 192, "data": rgb.tobytes()}
    if kind == "16UC1":
        fields.update(encoding="16UC1", step=128, data=bytes(48 * 128))
    elif kind == "mono16":
        fields.update(encoding="mono16", step=128, data=np.full((48, 64), i * 257, "<u2").tobytes())
    elif kind == "empty":
        fields.update(height=0, width=0, step=0, data=b"")
    elif kind == "short":
        fields.update(data=bytes(100))
    return {"header": {"stamp": {"sec": ns // 10**9, "nanosec": ns % 10**9}, "frame_id": "cam"}, **fields}


def _bag(path: Path, kinds: list[str], chunk_size: int = 1 << 20) -> Path:
    """Images of ``kinds`` on /cam/image_raw, 0.1 s apart."""
    with path.open("wb") as f:
        w = Writer(f, chunk_size=chunk_size)
        schema = w.register_msgdef("sensor_msgs/msg/Image", IMAGE_MSGDEF)
        for i, kind in enumerate(kinds):
            ns = STAMP0_S * 10**9 + i * 100_000_000
            w.write_message("/cam/image_raw", schema, _image_fields(kind, i, ns), log_time=ns)
        w.finish()
    return path


def test_bad_images_in_a_bag_are_skipped_and_counted(tmp_path, caplog):
    bag = _bag(tmp_path / "bad.mcap", ["good", "16UC1", "mono16", "empty", "short", "16UC1", "good"])
    fe, stats = EchoFrontEnd(), SourceStats()
    with caplog.at_level(logging.WARNING, "hri_intent"):
        frames = list(BagImageSource(bag, "/cam/image_raw", lambda: fe, stats=stats))
    assert [i for _, i in frames] == [0, 2, 6]  # the messages' indices
    assert [int(img[0, 0, 2]) for img, *_ in fe.seen] == [0, 2, 6]  # rgb8's red, mono16's high byte
    assert stats.frames == 3 and stats.bad == {"image encoding": 2, "empty image": 1, "short image data": 1}
    warnings = [r.getMessage() for r in caplog.records]
    assert len(warnings) == 3 and all("skipped a bad frame" in w for w in warnings)  # the first of each kind
    assert f"{bag}:/cam/image_raw message 1: image encoding '16UC1' not supported" in warnings[0]


def test_a_bag_of_bad_images_stops_after_max_bad_in_row(tmp_path):
    bag = _bag(tmp_path / "bad.mcap", ["good"] + ["16UC1"] * 10)
    stats = SourceStats(max_bad_in_row=5)
    with pytest.raises(TooManyBadFrames, match=r"^5 bad frames in a row, the last: .*message 5: image encoding"):
        list(BagImageSource(bag, "/cam/image_raw", EchoFrontEnd, stats=stats))
    assert stats.frames == 1


def test_image_faults_have_a_kind(tmp_path):
    from types import SimpleNamespace

    from hri_intent.ros.images import BadImage, image_to_bgr

    def image(encoding, data, h=2, w=4, step=None):
        return SimpleNamespace(
            height=h,
            width=w,
            encoding=encoding,
            step=len(data) // h if step is None else step,
            data=data,
            is_bigendian=0,
        )

    cases = {
        "image encoding": [image("16UC1", bytes(16)), image("32FC1", bytes(32)), image("yuv422", bytes(12), w=3)],
        "empty image": [image("rgb8", b"", 0, 0, 0), SimpleNamespace(format="jpeg", data=b"")],
        "short image data": [image("rgb8", bytes(10), step=12), image("rgb8", bytes(24), step=6)],
        "undecodable image": [SimpleNamespace(format="jpeg", data=b"\xff\xd8\xff\xe0 not a JPEG")],
    }
    for kind, msgs in cases.items():
        for msg in msgs:
            with pytest.raises(BadImage) as e:
                image_to_bgr(msg)
            assert e.value.kind == kind, (kind, str(e.value))
    # the 16-bit and 4:2:2 camera encodings: big-endian mono16, a grey UYVY (Y 120, U = V = 128)
    mono = image("mono16", np.array([[0x1234] * 4] * 2, ">u2").tobytes())
    mono.is_bigendian = 1
    assert image_to_bgr(mono).tolist() == [[[0x12] * 3] * 4] * 2
    grey = image_to_bgr(image("yuv422", bytes([128, 120] * 8)))
    assert grey.shape == (2, 4, 3) and np.all(np.abs(grey.astype(int) - grey[0, 0, 0]) <= 1)


def test_a_bag_cut_short_is_read_up_to_the_cut(tmp_path, caplog):
    whole = _bag(tmp_path / "whole.mcap", ["good"] * 20, chunk_size=20_000)  # a chunk every 2 images
    data = whole.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: int(0.9 * len(data))])
    fe = EchoFrontEnd()
    with caplog.at_level(logging.WARNING, "hri_intent"):
        src = BagImageSource(cut, "/cam/image_raw", lambda: fe)
        frames = list(src)
    n = len(frames)
    assert 14 <= n < 20 and [i for _, i in frames] == list(range(n))
    assert [int(img[0, 0, 2]) for img, *_ in fe.seen] == list(range(n)) and src.origin_s == STAMP0_S
    (warning,) = [r.getMessage() for r in caplog.records]
    assert warning.startswith(f"{cut}: truncated at byte ") and warning.endswith(
        f"; read the {n} messages of /cam/image_raw before it"
    )
    # read_messages alone says it once too; a bag with no message before the cut is a one-line error
    caplog.clear()
    with caplog.at_level(logging.WARNING, "hri_intent"):
        assert len(list(read_messages(cut))) == n
    assert [r.getMessage().split(";")[1] for r in caplog.records] == [f" read the {n} messages before it"]
    cut.write_bytes(data[:100])
    with pytest.raises(RecordingError, match=r"not a readable MCAP file \(truncated at byte \d+, before any topic\)"):
        BagImageSource(cut, "/cam/image_raw", EchoFrontEnd)


def test_a_demo_recording_cut_short_still_has_its_events(tmp_path):
    bag = tmp_path / "demo.mcap"
    assert main(["demo", "--record-mcap", str(bag), "--robot", "none", "--no-progress"]) == 0
    whole = [m for m in read_messages(bag, ["/hri_intent/events"])]
    data = bag.read_bytes()
    bag.write_bytes(data[: int(0.9 * len(data))])
    events = [m for m in read_messages(bag, ["/hri_intent/events"])]
    assert 0 < len(events) <= len(whole)
    assert [m[3].data for m in events] == [m[3].data for m in whole[: len(events)]]


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full (a device that is always full)")
def test_a_full_disk_under_an_mcap_recording_is_a_one_line_error(capsys):
    sink = McapSink("/dev/full")
    with pytest.raises(RecordingError, match=r"^cannot write /dev/full: No space left on device$"):
        for k in range(100_000):  # until a chunk (1 MB) goes to the file
            sink.write(Message("/hri_intent/events", "std_msgs/String", {"data": "x" * 100}), k)
    sink.close()  # after a failed write: quiet
    sink = McapSink("/dev/full")
    sink.write(Message("/hri_intent/events", "std_msgs/String", {"data": "{}"}), 1)
    with pytest.raises(RecordingError, match=r"^cannot write /dev/full: No space left on device$"):
        sink.close()  # the first bytes reach the file at the end
    assert main(["demo", "--record-mcap", "/dev/full", "--robot", "none", "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == "hri-intent: error: cannot write /dev/full: No space left on device"
    assert not any("Traceback" in line for line in err)


# ------------------------------------------------------------------ against a roscore

needs_ros = pytest.mark.skipif(
    os.environ.get("HRI_INTENT_REQUIRE_ROS") != "1" and shutil.which("roscore") is None,
    reason="ROS 1 (roscore, Debian's python3-rospy) is not installed",
)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Roscore:
    """A roscore on a free loopback port, in a session of its own (it, rosmaster, rosout)."""

    def __init__(self, home: Path):
        port = _free_port()
        self.home, self.port = home, port
        self.env = {
            **os.environ,
            "ROS_MASTER_URI": f"http://127.0.0.1:{port}",
            "ROS_IP": "127.0.0.1",
            "ROS_HOME": str(home),
            "ROS_LOG_DIR": str(home / "log"),
            "PYTHONPATH": os.pathsep.join([PACKAGE_PARENT, os.environ.get("PYTHONPATH", "")]),
        }
        self.env.pop("ROS_HOSTNAME", None)
        self.proc: subprocess.Popen | None = None

    def start(self) -> None:
        import xmlrpc.client

        with (self.home / "roscore.log").open("a") as log:  # the child has its own descriptor
            self.proc = subprocess.Popen(
                ["roscore", "-p", str(self.port)],
                env=self.env,
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
        deadline = time.monotonic() + 60
        while True:
            try:
                with xmlrpc.client.ServerProxy(self.env["ROS_MASTER_URI"]) as master:
                    master.getPid("/test")
                return
            except OSError:
                if self.proc.poll() is not None or time.monotonic() > deadline:
                    pytest.fail(f"roscore did not start: {(self.home / 'roscore.log').read_text()[-2000:]}")
                time.sleep(0.2)

    def stop(self) -> None:
        if self.proc is None:
            return
        os.killpg(self.proc.pid, signal.SIGINT)
        try:
            self.proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
        self.proc = None


@pytest.fixture
def roscore(tmp_path):
    if os.environ.get("HRI_INTENT_REQUIRE_ROS") != "1":
        pytest.importorskip("rospy", reason="ROS 1 (Debian's python3-rospy) is not importable from this Python")
    core = Roscore(tmp_path)
    core.start()
    yield core
    core.stop()


def _helper(core: Roscore, *args: str, **popen) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, str(HERE), *args],
        env=core.env,
        text=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        **popen,
    )


def _camera_and_consumer(core: Roscore, topic: str, kinds: list[str], *consumer_args: str) -> tuple[list, str, int]:
    camera = _helper(core, "publish", topic, *kinds)
    try:
        assert camera.stdout.readline().strip() == "ready", camera.stderr.read()
        consumer = _helper(core, "consume", topic, *consumer_args)
        out, err = consumer.communicate(timeout=60)
    finally:
        camera.kill()
        camera.communicate()
    return [json.loads(x) for x in out.splitlines()], err, consumer.returncode


@needs_ros
def test_bad_images_on_a_ros_topic_are_skipped_and_counted(roscore):
    kinds = ["good", "16UC1", "good", "empty", "short", "yuv422", "16UC1", "mono16", "good"]
    lines, err, rc = _camera_and_consumer(roscore, "/cam/image_raw", kinds, "0", "30", "once")
    assert rc == 0, err
    *frames, counts = lines
    expected_bad = {"image encoding": 2, "empty image": 1, "short image data": 1}
    # the subscriber keeps the newest image only: on a loaded machine an image (good or bad) may be replaced
    # before it is read, and is counted as dropped instead
    bad = sum(counts["bad"].values())
    assert all(counts["bad"].get(k, 0) <= n for k, n in expected_bad.items()) and set(counts["bad"]) <= set(
        expected_bad
    )
    assert counts["frames"] + bad + counts["dropped"] == len(kinds) and counts["frames"] == len(frames)
    if not counts["dropped"]:  # rgb8 0, 2; a black yuv422; a mono16 of 7; rgb8 8
        assert counts["bad"] == expected_bad and [f["red"] for f in frames] == [0, 2, 0, 7, 8]
        assert err.count("skipped a bad frame") == 3
    assert "Traceback" not in err
    # a CompressedImage topic: an undecodable JPEG between good ones
    lines, err, rc = _camera_and_consumer(
        roscore, "/cam/image_raw/compressed", ["jpeg", "badjpeg", "jpeg"], "0", "30", "once"
    )
    assert rc == 0, err
    *frames, counts = lines
    bad = sum(counts["bad"].values())
    assert set(counts["bad"]) <= {"undecodable image"} and counts["frames"] + bad + counts["dropped"] == 3
    if not counts["dropped"]:
        assert counts["bad"] == {"undecodable image": 1}


@needs_ros
def test_a_ros_topic_of_bad_images_stops_after_max_bad_in_row(roscore):
    lines, err, rc = _camera_and_consumer(roscore, "/cam/image_raw", ["good"] + ["16UC1"] * 8, "0", "5", "once")
    assert rc == 2
    assert err.strip().splitlines()[-1].startswith("error: 5 bad frames in a row, the last: /cam/image_raw: image")
    assert "Traceback" not in err


@needs_ros
def test_with_reconnect_a_silent_topic_is_waited_for(roscore):
    kinds = ["good"] * 3 + ["pause"] + ["good"] * 3
    lines, err, rc = _camera_and_consumer(roscore, "/cam/image_raw", kinds, "6", "30", "reconnect")
    assert rc == 0, err
    *frames, counts = lines
    assert counts["frames"] + counts["dropped"] == 6 and frames[-1]["red"] == 6
    assert "no images on /cam/image_raw for 1 s" in err and "no images on /cam/image_raw for 3 s" in err
    # without it the source ends 1 s (idle_s) after the last image
    lines, err, rc = _camera_and_consumer(roscore, "/cam/image_raw", kinds, "6", "30", "once")
    assert rc == 0, err
    *frames, counts = lines
    assert counts["frames"] + counts["dropped"] == 3
    assert "no images on /cam/image_raw for 1 s: the source ends" in err


@needs_ros
def test_a_sink_that_falls_behind_drops_the_oldest_and_never_blocks(roscore):
    flooder = _helper(roscore, "flood", "500")
    out, err = flooder.communicate(timeout=60)
    assert flooder.returncode == 0, err
    got = json.loads(out.strip().splitlines()[-1])
    assert got["write_s"] < 0.5  # 500 messages at 10 ms each would take 5 s
    assert 300 < got["dropped"] < 500 and got["close_s"] < 4.0  # 1 s for the queue, 2 s for rospy's shutdown
    assert err.count("ROS publishing fell behind (50 messages queued): dropping the oldest") == 1


def _demo_slice(tmp_path: Path) -> Path:
    """The demo recording's frames 131-201 (t 12.9-21.5 s): person 0 leaves, person 1 comes and shakes hands."""
    rows = DEMO.read_text().splitlines()
    path = tmp_path / "slice.csv"
    path.write_text("\n".join([rows[0], *rows[131:202]]) + "\n")
    return path


def _run_node(core: Roscore, recording: Path, events: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "hri_intent", "run", "--source", str(recording), "--ros"]
        + ["--events", str(events), "--robot", "none", "--no-progress"],
        env=core.env,
        text=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )


def _when_events_start(events: Path, timeout_s: float = 60) -> None:
    deadline = time.monotonic() + timeout_s
    while not (events.exists() and events.read_text()):
        assert time.monotonic() < deadline, "no events"
        time.sleep(0.05)


@needs_ros
def test_a_dead_master_neither_freezes_nor_ends_the_run(roscore, tmp_path):
    recording = _demo_slice(tmp_path)
    expected = tmp_path / "expected.jsonl"
    assert main(["run", "--source", str(recording), "--events", str(expected), "--robot", "none", "--no-progress"]) == 0
    events = tmp_path / "events.jsonl"
    node = _run_node(roscore, recording, events)
    _when_events_start(events)
    t0 = time.monotonic()
    roscore.stop()  # 1.8 s before person 1 comes: their topics cannot be registered
    try:
        _, err = node.communicate(timeout=60)
    finally:
        node.kill()
    assert node.returncode == 0, err
    assert time.monotonic() - t0 < 20  # the recording's 8.6 s at its own pace, and a bounded close
    assert events.read_text() == expected.read_text()
    assert err.count("ROS master at http://127.0.0.1:") == 1 and "lost; retrying" in err
    assert "Traceback" not in err


@needs_ros
def test_a_restarted_master_learns_the_node_again(roscore, tmp_path):
    recording = _demo_slice(tmp_path)
    events = tmp_path / "events.jsonl"
    node = _run_node(roscore, recording, events)
    _when_events_start(events)
    roscore.stop()
    roscore.start()
    listener = subprocess.Popen(
        [sys.executable, str(HERE.parents[1] / "ros_helpers.py"), "listen", "/humans/persons/tracked"],
        env=roscore.env,
        text=True,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
    )
    try:
        assert listener.stdout.readline().strip() == "ready"
        _, err = node.communicate(timeout=60)
        out, _ = listener.communicate("", timeout=60)
    finally:
        node.kill()
        listener.kill()
    assert node.returncode == 0, err
    got = json.loads(out.strip().splitlines()[-1])["/humans/persons/tracked"]
    assert got["count"] >= 10 and ["p1"] in [ids for _, ids in got["data"]]  # person 1 came after the restart
    assert "lost; retrying" in err and "is back" in err and "Traceback" not in err
