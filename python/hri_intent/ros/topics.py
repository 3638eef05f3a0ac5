"""ROS4HRI (REP-155) messages from the system's state: pure functions, no ROS.

Every message is a plain dict shaped as its ROS 2 definition (``msg/ros2/``);
a header stamp is ``{"sec", "nanosec"}``. The ROS 1 node (:mod:`.node`) and
the MCAP writer (:mod:`.mcap_io`) turn the same dicts into their encodings.

Ids: the tracker's person ``N`` is ``pN`` on ``/humans/persons/``, its body
``bN`` and its face ``fN`` (a ROS name must start with a letter), linked by
``/humans/persons/pN/body_id`` and ``face_id``.

Frames: the skeleton is in normalised image coordinates ((0, 0) top left,
(1, 1) bottom right); the face frame ``face_fN`` is given in the camera's
optical frame (x right, y down, z forward, metres) and follows REP-155: x out
of the face, y to the person's left, z up the head.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..body25 import Joint, present

__all__ = [
    "Message",
    "EVENTS_TOPIC",
    "INTENT_TOPIC",
    "TF_TOPIC",
    "TRACKED_TOPICS",
    "KNOWN_TOPIC",
    "latched",
    "known_message",
    "COCO18_FROM_BODY25",
    "ENGAGEMENT_LEVEL",
    "person_id",
    "body_id",
    "face_id",
    "stamp",
    "skeleton_points",
    "face_axes",
    "quaternion_xyzw",
    "frame_messages",
    "event_messages",
]

EVENTS_TOPIC = "/hri_intent/events"
INTENT_TOPIC = "/hri_intent/potential_intent"
TF_TOPIC = "/tf"
TRACKED_TOPICS = ("/humans/bodies/tracked", "/humans/faces/tracked", "/humans/persons/tracked")
# Every person id seen since the start (the ROS 2 node's; REP-155's "known"): a new id is never another
# person's, and a person who returns within system.reid_window_s is known under their old id.
KNOWN_TOPIC = "/humans/persons/known"

# hri_msgs/Skeleton2D keypoint k is BODY_25 joint COCO18_FROM_BODY25[k] (note
# hri_msgs numbers LEFT_EYE 14 and RIGHT_EYE 15, LEFT_EAR 16 and RIGHT_EAR 17).
COCO18_FROM_BODY25 = (
    Joint.NOSE,
    Joint.NECK,
    Joint.R_SHOULDER,
    Joint.R_ELBOW,
    Joint.R_WRIST,
    Joint.L_SHOULDER,
    Joint.L_ELBOW,
    Joint.L_WRIST,
    Joint.R_HIP,
    Joint.R_KNEE,
    Joint.R_ANKLE,
    Joint.L_HIP,
    Joint.L_KNEE,
    Joint.L_ANKLE,
    Joint.L_EYE,
    Joint.R_EYE,
    Joint.L_EAR,
    Joint.R_EAR,
)

# hri_msgs/EngagementLevel constants by the system's engagement state.
ENGAGEMENT_LEVEL = {"unknown": 0, "disengaged": 1, "engaging": 2, "engaged": 3, "disengaging": 4}


@dataclass(frozen=True)
class Message:
    topic: str
    type: str  # "package/Type", as ROS 1 names it
    fields: dict[str, Any]


def person_id(pid: int) -> str:
    return f"p{pid}"


def body_id(pid: int) -> str:
    return f"b{pid}"


def face_id(pid: int) -> str:
    return f"f{pid}"


def latched(topic: str) -> bool:
    """A topic whose last message a later subscriber gets (ROS 1 latched, ROS 2 transient local): a
    person's body_id and face_id are said once (REP-155), the known persons when they change."""
    return topic.endswith(("/body_id", "/face_id")) or topic == KNOWN_TOPIC


def known_message(header: dict[str, Any], ids: list[str]) -> Message:
    """The persons known so far (``ids``, in the order first seen) on /humans/persons/known."""
    return Message(KNOWN_TOPIC, "hri_msgs/IdsList", {"header": header, "ids": list(ids)})


def stamp(t_ns: int) -> dict[str, int]:
    """Nanoseconds since the epoch as a ROS stamp (whole seconds, nanoseconds in [0, 1e9))."""
    return {"sec": t_ns // 1_000_000_000, "nanosec": t_ns % 1_000_000_000}


def _header(t_ns: int, frame_id: str = "") -> dict[str, Any]:
    return {"stamp": stamp(t_ns), "frame_id": frame_id}


def skeleton_points(joints_px: np.ndarray, image_size: tuple[int, int]) -> list[dict[str, float]]:
    """BODY_25 joints (x_px, y_px, confidence) as the 18 hri_msgs/Skeleton2D
    points, x / width and y / height clipped to [0, 1]; a missing joint (0, 0, 0) stays 0."""
    w, h = image_size
    out = []
    for j in COCO18_FROM_BODY25:
        x, y, c = (float(v) for v in joints_px[j])
        if not present(joints_px, j):
            out.append({"x": 0.0, "y": 0.0, "c": 0.0})
        else:
            out.append({"x": min(max(x / w, 0.0), 1.0), "y": min(max(y / h, 0.0), 1.0), "c": c})
    return out


def face_axes(head_rotation: np.ndarray) -> np.ndarray:
    """The REP-155 face frame's axes (columns) in the camera frame, from the
    OpenFace head rotation R (frontal = identity, forward = -R[:, 2], the
    head's y axis pointing down the face): x = -R[:, 2] (out of the face),
    y = R[:, 0] (the person's left), z = -R[:, 1] (up)."""
    R = np.asarray(head_rotation, float)
    return np.column_stack([-R[:, 2], R[:, 0], -R[:, 1]])


def quaternion_xyzw(M: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (x, y, z, w), w >= 0, of a rotation matrix (Shepperd's
    method: divide by the largest of the four squared components)."""
    m = np.asarray(M, float)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    k = int(np.argmax([tr, m[0, 0], m[1, 1], m[2, 2]]))
    if k == 0:
        s = 2.0 * math.sqrt(max(1.0 + tr, 0.0))
        q = (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4
    elif k == 1:
        s = 2.0 * math.sqrt(max(1.0 + m[0, 0] - m[1, 1] - m[2, 2], 0.0))
        q = s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s
    elif k == 2:
        s = 2.0 * math.sqrt(max(1.0 - m[0, 0] + m[1, 1] - m[2, 2], 0.0))
        q = (m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s
    else:
        s = 2.0 * math.sqrt(max(1.0 - m[0, 0] - m[1, 1] + m[2, 2], 0.0))
        q = (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4, (m[1, 0] - m[0, 1]) / s
    n = math.sqrt(sum(v * v for v in q))
    sign = -1.0 if q[3] < 0 else 1.0
    return tuple(sign * v / n for v in q)  # type: ignore[return-value]


def _face_transform(face: Any, t_ns: int, camera_frame: str, fid: str) -> dict[str, Any] | None:
    p = np.asarray(face.head_position_m, float)
    R = np.asarray(face.head_rotation, float)
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(R))):
        return None
    x, y, z, w = quaternion_xyzw(face_axes(R))
    return {
        "header": _header(t_ns, camera_frame),
        "child_frame_id": f"face_{fid}",
        "transform": {
            "translation": {"x": float(p[0]), "y": float(p[1]), "z": float(p[2])},
            "rotation": {"x": x, "y": y, "z": z, "w": w},
        },
    }


def frame_messages(t_ns: int, frame: Any, people: Mapping[int, Any], camera_frame: str = "camera") -> list[Message]:
    """The messages of one processed frame, stamped ``t_ns`` (ns since the epoch).

    ``frame``: the :class:`~hri_intent.sources.Frame` the system just stepped;
    ``people``: the system's people (person id -> PersonState). A person was
    seen in this frame when its ``last_t`` is the frame's time.
    """
    seen = {pid: st for pid, st in sorted(people.items()) if st.last_t == float(frame.t_s)}
    bodies = [pid for pid, st in seen.items() if st.joints is not None]
    faces = [pid for pid, st in seen.items() if st.face is not None]
    hdr = _header(t_ns, camera_frame)
    out = [
        Message(TRACKED_TOPICS[0], "hri_msgs/IdsList", {"header": hdr, "ids": [body_id(p) for p in bodies]}),
        Message(TRACKED_TOPICS[1], "hri_msgs/IdsList", {"header": hdr, "ids": [face_id(p) for p in faces]}),
        Message(TRACKED_TOPICS[2], "hri_msgs/IdsList", {"header": hdr, "ids": [person_id(p) for p in sorted(people)]}),
    ]
    for pid in sorted(people):
        out.append(
            Message(
                f"/humans/persons/{person_id(pid)}/engagement_status",
                "hri_msgs/EngagementLevel",
                {"header": hdr, "level": ENGAGEMENT_LEVEL[people[pid].state.value]},
            )
        )
    for pid in bodies:
        out.append(
            Message(
                f"/humans/bodies/{body_id(pid)}/skeleton2d",
                "hri_msgs/Skeleton2D",
                {"header": hdr, "skeleton": skeleton_points(seen[pid].joints, frame.image_size)},
            )
        )
    transforms = [tf for tf in (_face_transform(seen[p].face, t_ns, camera_frame, face_id(p)) for p in faces) if tf]
    if transforms:
        out.append(Message(TF_TOPIC, "tf2_msgs/TFMessage", {"transforms": transforms}))
    for pid, st in seen.items():
        r = st.intent
        if r is None:
            continue
        face_now = st.face is not None  # a face held from an earlier frame (system.face_hold_s) scores, unmeasured now
        out.append(
            Message(
                INTENT_TOPIC,
                "hri_intent/PotentialIntent",
                {
                    "header": hdr,
                    "person_id": person_id(pid),
                    "gaze": r.gaze,
                    "head": r.head,
                    "posture": r.posture,
                    "fused": r.fused,
                    "potential_intent": bool(r.potential_intent),
                    "gaze_measured": "gaze" in r.measured and face_now,
                    "head_measured": "head" in r.measured and face_now,
                    "posture_measured": "posture" in r.measured,
                    "gaze_distance_m": r.gaze_distance_m,
                },
            )
        )
    return out


def event_messages(events: Iterable[Mapping[str, Any]]) -> list[Message]:
    """Each event as its JSON line on /hri_intent/events (the same text as
    ``--events`` writes), and a new person's body and face ids."""
    out = []
    for e in events:  # an event (hri_intent.live.events) is a mapping of its JSON object
        out.append(Message(EVENTS_TOPIC, "std_msgs/String", {"data": json.dumps(dict(e))}))
        if e["type"] == "person_appeared":
            pid = e["person"]
            out.append(Message(f"/humans/persons/{person_id(pid)}/body_id", "std_msgs/String", {"data": body_id(pid)}))
            out.append(Message(f"/humans/persons/{person_id(pid)}/face_id", "std_msgs/String", {"data": face_id(pid)}))
    return out
