"""The ROS4HRI messages of hri_intent.ros.topics (pure, no ROS needed):
keypoint order by name, the face frame, quaternions against scipy, and the
topics of the bundled demo checked against the system's own state."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hri_intent import _core
from hri_intent.detector import IntentResult
from hri_intent.io.sources import thesis_csv_frames
from hri_intent.live.engagement import EngagementState
from hri_intent.live.robot import RecordingRobot
from hri_intent.live.system import InteractionSystem, PersonState
from hri_intent.observations import FaceObservation, RecordingError
from hri_intent.ros import topics
from hri_intent.ros.images import camera_info_topic, camera_matrix_from_info, image_to_bgr

DEMO = Path(topics.__file__).resolve().parents[1] / "data" / "demo_recording.csv"

# OpenPose BODY_25 joint names (OpenPose doc/output.md) and hri_msgs/Skeleton2D's constants.
BODY25 = [
    "Nose",
    "Neck",
    "RShoulder",
    "RElbow",
    "RWrist",
    "LShoulder",
    "LElbow",
    "LWrist",
    "MidHip",
    "RHip",
    "RKnee",
    "RAnkle",
    "LHip",
    "LKnee",
    "LAnkle",
    "REye",
    "LEye",
    "REar",
    "LEar",
    "LBigToe",
    "LSmallToe",
    "LHeel",
    "RBigToe",
    "RSmallToe",
    "RHeel",
]
SKELETON2D = {
    "NOSE": 0,
    "NECK": 1,
    "RIGHT_SHOULDER": 2,
    "RIGHT_ELBOW": 3,
    "RIGHT_WRIST": 4,
    "LEFT_SHOULDER": 5,
    "LEFT_ELBOW": 6,
    "LEFT_WRIST": 7,
    "RIGHT_HIP": 8,
    "RIGHT_KNEE": 9,
    "RIGHT_ANKLE": 10,
    "LEFT_HIP": 11,
    "LEFT_KNEE": 12,
    "LEFT_ANKLE": 13,
    "LEFT_EYE": 14,
    "RIGHT_EYE": 15,
    "LEFT_EAR": 16,
    "RIGHT_EAR": 17,
}
SAME_JOINT = {
    "NOSE": "Nose",
    "NECK": "Neck",
    "RIGHT_SHOULDER": "RShoulder",
    "RIGHT_ELBOW": "RElbow",
    "RIGHT_WRIST": "RWrist",
    "LEFT_SHOULDER": "LShoulder",
    "LEFT_ELBOW": "LElbow",
    "LEFT_WRIST": "LWrist",
    "RIGHT_HIP": "RHip",
    "RIGHT_KNEE": "RKnee",
    "RIGHT_ANKLE": "RAnkle",
    "LEFT_HIP": "LHip",
    "LEFT_KNEE": "LKnee",
    "LEFT_ANKLE": "LAnkle",
    "LEFT_EYE": "LEye",
    "RIGHT_EYE": "REye",
    "LEFT_EAR": "LEar",
    "RIGHT_EAR": "REar",
}


def test_skeleton_points_follow_the_joint_names_and_normalise_by_the_image():
    j = np.zeros((25, 3))
    j[:, 0] = 10 + 20 * np.arange(25)  # x_px identifies the joint
    j[:, 1] = 5 + 10 * np.arange(25)
    j[:, 2] = np.linspace(0.5, 0.99, 25)
    j[BODY25.index("LEar")] = 0  # missing
    j[BODY25.index("Nose"), 0] = 900  # outside a 640 px wide image
    pts = topics.skeleton_points(j, (640, 480))
    assert len(pts) == 18
    for name, k in SKELETON2D.items():
        b = BODY25.index(SAME_JOINT[name])
        if name == "LEFT_EAR":
            assert pts[k] == {"x": 0.0, "y": 0.0, "c": 0.0}
        elif name == "NOSE":
            assert pts[k]["x"] == 1.0 and pts[k]["y"] == pytest.approx(5 / 480)
        else:
            assert pts[k] == pytest.approx({"x": j[b, 0] / 640, "y": j[b, 1] / 480, "c": j[b, 2]})


@pytest.mark.parametrize("seed", range(5))
def test_quaternion_matches_scipy(seed):
    rng = np.random.default_rng(seed)
    mats = [
        Rotation.random(random_state=seed).as_matrix(),
        Rotation.from_rotvec(np.pi * np.eye(3)[seed % 3]).as_matrix(),  # 180 degrees: w = 0
        Rotation.from_rotvec(
            (np.pi - 1e-9) * rng.normal(size=3) / np.linalg.norm(rng.normal(size=3) + 1e-3)
        ).as_matrix(),
        np.eye(3),
    ]
    for M in mats:
        q = np.array(topics.quaternion_xyzw(M))
        ref = Rotation.from_matrix(M).as_quat()  # scipy's order is (x, y, z, w) too
        assert abs(abs(q @ ref) - 1) < 1e-12, (q, ref)
        assert q[3] >= 0 and abs(np.linalg.norm(q) - 1) < 1e-12


def test_face_frame_points_out_of_the_face_with_z_up():
    A = topics.face_axes(np.eye(3))  # a frontal head (OpenFace: R = I) faces the camera
    assert np.allclose(A[:, 0], [0, 0, -1])  # x: out of the face, towards the camera
    assert np.allclose(A[:, 1], [1, 0, 0])  # y: the person's left, the image's right
    assert np.allclose(A[:, 2], [0, -1, 0])  # z: up (the camera's y points down)
    for seed in range(5):
        R = Rotation.random(random_state=seed).as_matrix()
        A = topics.face_axes(R)
        assert np.allclose(A.T @ A, np.eye(3)) and np.linalg.det(A) == pytest.approx(1.0)
        # the face's forward in the camera frame is the OpenFace convention's -R[:, 2]
        assert np.allclose(Rotation.from_quat(topics.quaternion_xyzw(A)).apply([1, 0, 0]), -R[:, 2])


def test_stamp_splits_nanoseconds():
    assert topics.stamp(1_999_999_999) == {"sec": 1, "nanosec": 999_999_999}
    assert topics.stamp(1_700_000_000_250_000_000) == {"sec": 1_700_000_000, "nanosec": 250_000_000}


def test_camera_info_topic_follows_image_transport():
    assert camera_info_topic("/camera/image_raw") == "/camera/camera_info"
    assert camera_info_topic("/camera/image_raw/compressed") == "/camera/camera_info"
    assert camera_info_topic("/head/rgb/image_rect_color/") == "/head/rgb/camera_info"


class Img:
    def __init__(self, encoding, pixels, pad=0):
        self.encoding, self.height, self.width = encoding, pixels.shape[0], pixels.shape[1]
        rows = pixels.reshape(self.height, -1)
        self.step = rows.shape[1] + pad
        self.data = np.concatenate([rows, np.full((self.height, pad), 9, np.uint8)], axis=1).tobytes()


def test_ros_images_become_bgr():
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, (5, 7, 3), dtype=np.uint8)
    alpha = np.full((5, 7, 1), 255, np.uint8)
    assert np.array_equal(image_to_bgr(Img("rgb8", rgb, pad=3)), rgb[:, :, ::-1])
    assert np.array_equal(image_to_bgr(Img("bgr8", rgb)), rgb)
    assert np.array_equal(image_to_bgr(Img("rgba8", np.concatenate([rgb, alpha], 2), pad=4)), rgb[:, :, ::-1])
    assert np.array_equal(image_to_bgr(Img("bgra8", np.concatenate([rgb, alpha], 2))), rgb)
    gray = rgb[:, :, 0]
    assert np.array_equal(image_to_bgr(Img("mono8", gray[:, :, None], pad=1)), np.repeat(gray[:, :, None], 3, 2))
    with pytest.raises(RecordingError, match="encoding '16UC1' not supported"):
        image_to_bgr(Img("16UC1", rgb[:, :, :2]))
    short = Img("rgb8", rgb)
    short.data = short.data[:-1]
    with pytest.raises(RecordingError, match="too short"):
        image_to_bgr(short)


def test_camera_info_k_is_row_major_and_zero_means_uncalibrated():
    assert np.array_equal(
        camera_matrix_from_info([500, 0, 320, 0, 505, 240, 0, 0, 1]), [[500, 0, 320], [0, 505, 240], [0, 0, 1]]
    )
    assert camera_matrix_from_info([0.0] * 9) is None


def test_a_face_becomes_its_tf_frame_and_tracked_face():
    R = np.asarray(_core.openface_rotation(0.1, -0.3, 0.05))
    face = FaceObservation(np.array([0.2, -0.1, 1.4]), R)
    j = np.zeros((25, 3))
    j[1] = (320, 200, 0.9)
    r = IntentResult(0.8, 0.7, float("nan"), 0.75, True, frozenset({"gaze", "head"}), 0.12)
    st = PersonState(3, 0.0, 2.5, engaged=True, state=EngagementState.ENGAGED, intent=r, joints=j, face=face)

    class F:
        t_s, image_size = 2.5, (640, 480)

    out = {m.topic: m for m in topics.frame_messages(100_500_000_000, F, {3: st}, "cam")}
    assert out["/humans/faces/tracked"].fields["ids"] == ["f3"]
    assert out["/humans/bodies/tracked"].fields["ids"] == ["b3"]
    assert out["/humans/persons/tracked"].fields == {
        "header": {"stamp": {"sec": 100, "nanosec": 500_000_000}, "frame_id": "cam"},
        "ids": ["p3"],
    }
    assert out["/humans/persons/p3/engagement_status"].fields["level"] == 3
    (tf,) = out["/tf"].fields["transforms"]
    assert tf["child_frame_id"] == "face_f3" and tf["header"]["frame_id"] == "cam"
    assert [tf["transform"]["translation"][k] for k in "xyz"] == [0.2, -0.1, 1.4]
    q = [tf["transform"]["rotation"][k] for k in "xyzw"]
    assert np.allclose(Rotation.from_quat(q).as_matrix(), topics.face_axes(R))
    pi = out["/hri_intent/potential_intent"].fields
    assert pi["person_id"] == "p3" and pi["fused"] == 0.75 and pi["potential_intent"] is True
    assert (pi["gaze_measured"], pi["head_measured"], pi["posture_measured"]) == (True, True, False)
    # a frame whose face was missed but held (system.face_hold_s): scored from it, not measured now
    held = PersonState(
        3,
        0.0,
        2.5,
        engaged=True,
        state=EngagementState.ENGAGED,
        intent=r,
        joints=j,
        face=None,
        last_face=face,
        last_face_t=2.4,
    )
    out = {m.topic: m for m in topics.frame_messages(100_500_000_000, F, {3: held}, "cam")}
    pi = out["/hri_intent/potential_intent"].fields
    assert pi["fused"] == 0.75 and (pi["gaze_measured"], pi["head_measured"]) == (False, False)
    assert out["/humans/faces/tracked"].fields["ids"] == [] and "/tf" not in out


class Collect:
    """Every frame's messages and the system's state beside them."""

    def __init__(self, system):
        self.system, self.frames = system, []

    def step(self, f):
        ev = self.system.step(f)
        msgs = topics.frame_messages(round(f.t_s * 1e9), f, self.system.people) if self.system.t == f.t_s else []
        self.frames.append((f, {pid: (st.intent, st.state) for pid, st in self.system.people.items()}, msgs, ev))


@pytest.fixture(scope="module")
def demo():
    c = Collect(InteractionSystem(robot=RecordingRobot()))
    for f in thesis_csv_frames(DEMO):
        c.step(f)
    return c


def test_demo_topics_agree_with_the_system_state(demo):
    n_engaged = 0
    for f, people, msgs, events in demo.frames:
        by_topic = {}
        for m in msgs:
            by_topic.setdefault(m.topic, []).append(m)
        persons = by_topic["/humans/persons/tracked"][0].fields["ids"]
        assert persons == [f"p{pid}" for pid in sorted(people)]
        bodies = by_topic["/humans/bodies/tracked"][0].fields["ids"]
        assert len(bodies) == len(f.people)  # one skeleton per frame in a thesis recording, or none
        assert by_topic["/humans/faces/tracked"][0].fields["ids"] == []  # thesis recordings have no face
        for pid, (_intent, state) in people.items():
            (eng,) = by_topic[f"/humans/persons/p{pid}/engagement_status"]
            assert eng.fields["level"] == topics.ENGAGEMENT_LEVEL[state.value]
            n_engaged += state == EngagementState.ENGAGED
        for m in by_topic.get("/hri_intent/potential_intent", []):
            intent = people[int(m.fields["person_id"][1:])][0]
            assert np.array_equal(m.fields["fused"], intent.fused, equal_nan=True)
            assert m.fields["potential_intent"] == intent.potential_intent
        for e in events:  # an engagement change shows on that frame's engagement topic
            if e["type"] == "intent_changed":
                (eng,) = by_topic[f"/humans/persons/p{e['person']}/engagement_status"]
                assert eng.fields["level"] == topics.ENGAGEMENT_LEVEL[e["state"]]
    assert n_engaged > 100


def test_demo_skeleton_is_the_recording_normalised(demo):
    f, _, msgs, _ = next(x for x in demo.frames if x[0].people)
    (sk,) = [m for m in msgs if m.topic.endswith("/skeleton2d")]
    j = f.people[0].joints
    neck, r_wrist = sk.fields["skeleton"][1], sk.fields["skeleton"][4]
    assert neck["x"] == pytest.approx(j[1, 0] / 640) and neck["y"] == pytest.approx(j[1, 1] / 480)
    assert r_wrist["x"] == pytest.approx(j[4, 0] / 640) and r_wrist["c"] == pytest.approx(j[4, 2])


def test_events_are_their_json_lines_and_new_people_get_body_and_face_ids():
    events = [
        {"type": "person_appeared", "t": 0.0, "person": 2},
        {
            "type": "gesture",
            "t": 3.1,
            "person": 2,
            "label": "bow",
            "score": 0.9,
            "start_s": 1.0,
            "end_s": 3.0,
            "rule": None,
        },
    ]
    out = topics.event_messages(events)
    assert [(m.topic, m.fields["data"]) for m in out] == [
        ("/hri_intent/events", json.dumps(events[0])),
        ("/humans/persons/p2/body_id", "b2"),
        ("/humans/persons/p2/face_id", "f2"),
        ("/hri_intent/events", json.dumps(events[1])),
    ]
