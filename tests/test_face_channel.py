"""Potential intent needs a face turned to the camera where the source looks
for faces; a body seen from the back or in profile is not facing (synthetic
landmarks)."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import _core
from hri_intent.config import FusionConfig, IntentConfig
from hri_intent.detector import PotentialIntentDetector
from hri_intent.live.system import InteractionSystem, SystemConfig
from hri_intent.observations import FaceObservation, Frame, PersonObservation


def skeleton(cx=320.0, cy=200.0, shoulder_px=110.0, back=False, face_joints=True):
    """A standing body, BODY_25 px. Facing the camera the subject's right
    shoulder (joint 2) is on the image's left; from the back it is on the right
    and the nose / eyes are hidden while the ears show."""
    j = np.zeros((25, 3))
    s = -1.0 if back else 1.0
    j[1] = (cx, cy, 0.9)
    j[2] = (cx - s * shoulder_px / 2, cy, 0.9)
    j[5] = (cx + s * shoulder_px / 2, cy, 0.9)
    j[8] = (cx, cy + 160, 0.9)
    j[9], j[12] = (cx - s * 40, cy + 160, 0.9), (cx + s * 40, cy + 160, 0.9)
    j[17], j[18] = (cx - s * 18, cy - 55, 0.8), (cx + s * 18, cy - 55, 0.8)
    if face_joints and not back:
        j[0] = (cx, cy - 50, 0.9)
        j[15], j[16] = (cx - 12, cy - 60, 0.9), (cx + 12, cy - 60, 0.9)
    return j


def face(yaw_deg=0.0, at=(0.0, 0.0, 1.2)):
    """A face at `at` (m) turned by yaw about the vertical axis from facing
    the camera; eyes on the camera when frontal."""
    p = np.asarray(at, float)
    R = np.asarray(_core.look_at_alignment(p)) @ np.asarray(_core.rot_y(np.radians(yaw_deg)))
    g = -p / np.linalg.norm(p)  # toward the camera
    return FaceObservation(p, R, g, g) if yaw_deg == 0 else FaceObservation(p, R)


def test_back_view_and_its_sign():
    front, back = skeleton(), skeleton(back=True)
    assert _core.seen_from_back(front) == 0.0 and _core.seen_from_back(back) == 1.0
    assert _core.shoulder_width_ratio(front) > 0 > _core.shoulder_width_ratio(back)
    assert abs(_core.shoulder_width_ratio(back)) == pytest.approx(_core.shoulder_width_ratio(front))
    # ears but neither nose nor eyes: the back of a head, whatever the shoulder order says
    j = skeleton(face_joints=False)
    assert _core.seen_from_back(j) == 1.0
    # the thesis feature is unsigned (thesis mode reproduces the thesis)
    assert _core.shoulder_width_px(back) == pytest.approx(_core.shoulder_width_px(front))


def test_posture_scores_a_back_and_a_profile_as_not_facing():
    det = PotentialIntentDetector()
    front, back, profile = (
        det.score([PersonObservation(joints=j)])[0].posture
        for j in (skeleton(), skeleton(back=True), skeleton(shoulder_px=15))
    )
    assert front > 0.8
    assert back < 0.2 and profile < 0.2


def _face_required() -> PotentialIntentDetector:
    return PotentialIntentDetector(config=IntentConfig(fusion=FusionConfig(missing="face_required")))


def test_a_body_without_a_face_is_no_intent_where_faces_are_seen():
    body = PersonObservation(joints=skeleton())
    renormalize = IntentConfig(fusion=FusionConfig(missing="renormalize"))  # stated: no face channel
    assert PotentialIntentDetector(config=renormalize).score([body])[0].potential_intent  # body-only fallback
    r = _face_required().score([body])[0]
    assert not r.potential_intent and r.gaze == 0 or np.isnan(r.gaze)
    assert not r.potential_intent and r.fused < 0.45


def test_posture_alone_never_gives_intent_and_a_frontal_face_does():
    det = _face_required()
    facing_body = skeleton()
    looking = det.score([PersonObservation(face=face(0.0), joints=facing_body)])[0]
    aside = det.score([PersonObservation(face=face(70.0), joints=facing_body)])[0]
    assert looking.potential_intent
    assert not aside.potential_intent  # body square to the camera, face turned away
    # a face without a body found (posture not measured) can still show intent
    assert det.score([PersonObservation(face=face(0.0))])[0].potential_intent


def _frames(person, face_channel, n=60, fps=30.0):
    return [Frame(i / fps, (640, 480), (person,), i, face_channel=face_channel) for i in range(n)]


@pytest.mark.parametrize("face_channel, engaged", [(False, True), (True, False)])
def test_system_uses_the_face_channel_of_its_source(face_channel, engaged):
    system = InteractionSystem(config=SystemConfig())
    events = [e for f in _frames(PersonObservation(joints=skeleton()), face_channel) for e in system.step(f)]
    got = any(e["type"] == "intent_changed" and e["intent"] for e in events)
    assert got is engaged


def test_back_turned_never_engaged_even_without_face_channel():
    system = InteractionSystem(config=SystemConfig())
    events = [e for f in _frames(PersonObservation(joints=skeleton(back=True)), False) for e in system.step(f)]
    assert not any(e["type"] == "intent_changed" and e["intent"] for e in events)


def test_a_face_is_never_paired_with_a_back():
    pytest.importorskip("cv2")
    from hri_intent.vision.front_end import face_in_head_region, pair_faces_and_bodies

    mesh = np.zeros((478, 2))
    mesh[:, 0] = np.linspace(300, 340, 478)
    mesh[:, 1] = 140.0
    mesh[1] = (320, 150)  # the nose tip, right at the body's head
    assert face_in_head_region(mesh, skeleton())
    assert not face_in_head_region(mesh, skeleton(back=True))  # someone else's face over a back (a hug)
    assert not face_in_head_region(mesh + 400, skeleton())  # a face far from the body
    people = pair_faces_and_bodies([mesh], [skeleton(back=True)], lambda pts: face(0.0))
    assert len(people) == 2 and people[0].face is not None and people[1].face is None
    assert people[0].joints[0, 0] == 320  # the face-only person's nose from the mesh


def _bent_head_eyes_on_camera(at=(-0.4, -0.39, 1.8), bend_deg=35.0):
    """COCO 328's boy: 1.9 m away, the face bent down past the camera, the eyes turned up onto it."""
    p = np.asarray(at, float)
    R = np.asarray(_core.look_at_alignment(p)) @ np.asarray(_core.rot_x(np.radians(bend_deg)))
    g = -p / np.linalg.norm(p)
    return FaceObservation(p, R, g, g)


def _frontal_head_eyes_aside(at=(0.2, -0.1, 2.0), eyes_deg=35.0):
    """A face square to the camera 2 m away whose eyes look 35 degrees to the side."""
    p = np.asarray(at, float)
    R = np.asarray(_core.look_at_alignment(p))
    g = R @ np.asarray(_core.rot_y(np.radians(eyes_deg))) @ [0.0, 0.0, -1.0]
    return FaceObservation(p, R, g, g)


@pytest.mark.parametrize(
    "face, eyes_checked, engaged",
    [("bent", False, False), ("bent", True, True), ("aside", False, True), ("aside", True, False)],
)
def test_eyes_the_source_checked_count_at_any_distance(face, eyes_checked, engaged):
    # OpenFace's eye vectors count only nearer than gaze.eye_max_distance_m (1 m); the camera
    # front end's (eyes_checked) at any distance: a head bent down with the eyes on the robot
    # looks at it, a frontal head with the eyes turned aside does not
    obs = _bent_head_eyes_on_camera() if face == "bent" else _frontal_head_eyes_aside()
    person = PersonObservation(face=obs, joints=skeleton())
    frames = [Frame(i / 30, (640, 480), (person,), i, face_channel=True, eyes_checked=eyes_checked) for i in range(60)]
    system = InteractionSystem(config=SystemConfig())
    events = [e for f in frames for e in system.step(f)]
    assert any(e["type"] == "intent_changed" and e["intent"] for e in events) is engaged
    assert system.intent.config.gaze.eye_max_distance_m == (np.inf if eyes_checked else 1.0)


def test_a_distance_limit_the_user_set_stays_on_every_source():
    from hri_intent.config import GazeConfig

    cfg = SystemConfig(
        intent=IntentConfig(gaze=GazeConfig(eye_max_distance_m=0.5), fusion=FusionConfig(missing="zero"))
    )
    system = InteractionSystem(config=cfg)
    person = PersonObservation(face=_bent_head_eyes_on_camera(), joints=skeleton())
    system.step(Frame(0.0, (640, 480), (person,), 0, face_channel=True, eyes_checked=True))
    assert system.intent.config.gaze.eye_max_distance_m == 0.5 and system.intent.config.fusion.missing == "zero"


@pytest.mark.parametrize("hold_s, engaged_by_s", [(0.3, 1.2), (0.0, None)])
def test_a_face_that_drops_out_every_other_frame_is_held(hold_s, engaged_by_s):
    # a small face the mesh finds in every other frame: held 0.3 s, the person is engaged after
    # about the 1 s of evidence; without the hold, half the frames count against intent
    seen = PersonObservation(face=face(0.0), joints=skeleton())
    missed = PersonObservation(joints=skeleton())
    frames = [Frame(i / 30, (640, 480), (seen if i % 2 == 0 else missed,), i, face_channel=True) for i in range(60)]
    system = InteractionSystem(config=SystemConfig(face_hold_s=hold_s))
    engaged = [e["t"] for f in frames for e in system.step(f) if e["type"] == "intent_changed" and e["intent"]]
    if engaged_by_s is None:
        assert engaged == []
    else:
        assert engaged and engaged[0] <= engaged_by_s
    assert system.people[0].face is None  # the last frame's own observation: no face measured


def test_a_held_face_ends_after_face_hold_s():
    seen = PersonObservation(face=face(0.0), joints=skeleton())
    missed = PersonObservation(joints=skeleton())
    system = InteractionSystem(config=SystemConfig())
    for i in range(45):  # 1.5 s seen: engaged
        system.step(Frame(i / 30, (640, 480), (seen,), i, face_channel=True))
    assert system.people[0].engaged
    scores = []
    for i in range(45, 60):  # then the face is gone (turned away): held 0.3 s, then no face
        system.step(Frame(i / 30, (640, 480), (missed,), i, face_channel=True))
        scores.append(system.people[0].intent.potential_intent)
    assert scores[:8] == [True] * 8 and not any(scores[9:])  # frame 9 is 0.3 s + 1e-16 after: past the hold
