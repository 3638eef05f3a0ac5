"""The annotated frame (live/annotate.draw_frame) on synthetic frames: labels inside the frame, the
event log's window, the reason for a missing face, the image's size and type."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("cv2")

from hri_intent.body25 import Joint  # noqa: E402
from hri_intent.live.annotate import LOG_WINDOW_S, draw_frame, face_missing_reason  # noqa: E402
from hri_intent.live.system import InteractionSystem  # noqa: E402
from hri_intent.observations import FaceObservation, Frame, PersonObservation  # noqa: E402

FPS = 30.0


def skeleton(cx: float, top: float, scale: float = 1.0, head: bool = True) -> np.ndarray:
    """An upright BODY_25 skeleton facing the camera: the nose at (cx, top), ``scale`` 1 about 300 px tall."""
    j = np.zeros((25, 3))
    pts = {
        Joint.NOSE: (0, 0),
        Joint.R_EYE: (-8, -8),
        Joint.L_EYE: (8, -8),
        Joint.R_EAR: (-20, -4),
        Joint.L_EAR: (20, -4),
        Joint.NECK: (0, 45),
        Joint.R_SHOULDER: (-45, 50),
        Joint.L_SHOULDER: (45, 50),
        Joint.R_ELBOW: (-55, 110),
        Joint.L_ELBOW: (55, 110),
        Joint.R_WRIST: (-58, 170),
        Joint.L_WRIST: (58, 170),
        Joint.MID_HIP: (0, 170),
        Joint.R_HIP: (-25, 170),
        Joint.L_HIP: (25, 170),
        Joint.R_KNEE: (-27, 240),
        Joint.L_KNEE: (27, 240),
        Joint.R_ANKLE: (-28, 300),
        Joint.L_ANKLE: (28, 300),
    }
    for k, (dx, dy) in pts.items():
        if head or k not in (Joint.NOSE, Joint.R_EYE, Joint.L_EYE, Joint.R_EAR, Joint.L_EAR):
            j[k] = (cx + scale * dx, top + scale * dy, 0.9)
    return j


def frontal_face(x_m: float = 0.0, z_m: float = 1.5) -> FaceObservation:
    look = np.array([0.0, 0.0, -1.0])
    return FaceObservation(np.array([x_m, -0.1, z_m]), np.eye(3), look, look)


def run(people: list[PersonObservation], size=(640, 480), seconds: float = 2.0, face_channel: bool = True):
    """An InteractionSystem stepped on ``seconds`` of the same people; the last frame and the system."""
    system = InteractionSystem()
    image = np.full((size[1], size[0], 3), 120, np.uint8)
    f = None
    for i in range(int(seconds * FPS)):
        f = Frame(i / FPS, size, tuple(people), index=i, image=image, face_channel=face_channel)
        system.step(f)
    return f, system


def inside(box, size) -> bool:
    x0, y0, x1, y1 = box
    return 0 <= x0 < x1 <= size[0] and 0 <= y0 < y1 <= size[1]


@pytest.mark.parametrize("size", [(640, 480), (1920, 1080), (320, 240)])
def test_labels_stay_inside_the_frame_for_people_at_its_edges(size):
    w, h = size
    k = h / 480
    people = [
        PersonObservation(frontal_face(-0.6), skeleton(4, 10 * k, k)),  # at the left edge, the head at the top
        PersonObservation(None, skeleton(w - 4, 0.45 * h, k)),  # at the right edge, no face
        PersonObservation(frontal_face(0.1), skeleton(w / 2, h - 20, k)),  # at the bottom
    ]
    f, system = run(people, size)
    events = [{"type": "gesture", "t": f.t_s, "person": 0, "label": "wave_right" * 8}]  # a line wider than the frame
    texts: list = []
    img = draw_frame(f, system, events, texts)
    assert img.shape == (h, w, 3) and img.dtype == np.uint8
    assert texts, "no labels drawn"
    outside = [(t, b) for t, b in texts if not inside(b, size)]
    assert not outside, outside
    headers = [t for t, _ in texts if t.startswith("id ")]
    # every person's id and state, whole (not cut at the edge)
    assert sorted(t.split()[1] for t in headers) == sorted(str(p) for p in system.people)
    assert all(t.split()[2] in {"unknown", "disengaged", "engaging", "engaged", "disengaging"} for t in headers)


def test_labels_of_people_side_by_side_do_not_overlap():
    people = [PersonObservation(frontal_face(x), skeleton(120 + 130 * i, 120)) for i, x in enumerate((-0.4, 0, 0.4))]
    f, system = run(people)
    texts: list = []
    draw_frame(f, system, [], texts)
    headers = [b for t, b in texts if t.startswith("id ")]
    assert len(headers) == 3
    for i, a in enumerate(headers):
        for b in headers[i + 1 :]:
            assert min(a[2], b[2]) <= max(a[0], b[0]) or min(a[3], b[3]) <= max(a[1], b[1]), (a, b)


def test_the_log_drops_events_older_than_its_window():
    f, system = run([PersonObservation(frontal_face(), skeleton(320, 150))])
    old = {"type": "gesture", "t": f.t_s - LOG_WINDOW_S - 0.5, "person": 0, "label": "bow"}
    new = {"type": "gesture", "t": f.t_s - 0.5, "person": 0, "label": "wave_left"}
    texts: list = []
    draw_frame(f, system, [old, new], texts)
    joined = "\n".join(t for t, _ in texts)
    assert "label=wave_left" in joined
    assert "label=bow" not in joined


def test_a_person_without_a_face_gets_the_reason():
    f, system = run([PersonObservation(None, skeleton(320, 150))])
    texts: list = []
    draw_frame(f, system, [], texts)
    labels = [t for t, _ in texts]
    assert "no face found" in labels  # gaze and head
    assert labels.count("no face found") == 2


def test_the_reasons_for_a_missing_face():
    f = Frame(0.0, (640, 480), (), face_channel=True)
    assert face_missing_reason(f, skeleton(320, 150), 32.0) == "no face found"
    assert face_missing_reason(f, skeleton(320, 150, scale=0.3), 32.0) == "face too small"
    back = skeleton(320, 150)
    back[[Joint.NOSE, Joint.R_EYE, Joint.L_EYE]] = 0  # the ears only: seen from behind
    assert face_missing_reason(f, back, 32.0) == "back turned"
    assert face_missing_reason(f, skeleton(320, 150, head=False), 32.0) == "no head seen"
    assert face_missing_reason(Frame(0.0, (640, 480), (), face_channel=False), skeleton(320, 150), 32.0) == (
        "source: no faces"
    )


def test_a_face_without_a_body_and_no_image():
    """A face alone (its head joints only, as the front end gives a face without a body) on a source without
    images: a blank canvas of the frame's size, and why posture is missing."""
    head = skeleton(400, 200)
    head[[k for k in range(25) if k not in (Joint.NOSE, Joint.R_EYE, Joint.L_EYE, Joint.R_EAR, Joint.L_EAR)]] = 0
    system = InteractionSystem()
    f = None
    for i in range(30):
        f = Frame(i / FPS, (800, 600), (PersonObservation(frontal_face(), head),), index=i, face_channel=True)
        system.step(f)
    texts: list = []
    img = draw_frame(f, system, [], texts)
    assert img.shape == (600, 800, 3) and img.dtype == np.uint8
    assert not img[0, -1].any()  # a blank canvas
    assert "no shoulders seen" in [t for t, _ in texts]
    assert all(inside(b, (800, 600)) for _, b in texts)
