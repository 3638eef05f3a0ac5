"""The eyes decide when they can be read: synthetic eyes (the eyeball model of ``eye_gaze`` turned by a
known angle) on a frontal head above a frontal body."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_intent import _core
from hri_intent.config import GazeConfig, IntentConfig
from hri_intent.detector import PotentialIntentDetector
from hri_intent.observations import FaceObservation, PersonObservation
from hri_intent.vision.calibration import camera_matrix
from hri_intent.vision.config import VisionConfig
from hri_intent.vision.geometry import EYE_CENTRE_MM, EYE_RADIUS_MM, EYE_SPAN_MM, eye_gaze

from .test_face_channel import skeleton

K = camera_matrix((640, 480), 60.0)
EYE_MIDPOINTS_MM = {"right": np.array([-30.0, 1.0, 5.0]), "left": np.array([30.0, 1.0, 5.0])}


def _yaw(deg: float) -> np.ndarray:
    return np.asarray(_core.rot_y(math.radians(deg)))


def seen_face(gaze_deg: float, distance_m: float = 1.5, head_yaw_deg: float = 0.0) -> FaceObservation:
    """A head ``distance_m`` in front of the camera turned by ``head_yaw_deg``, its eyes looking
    ``gaze_deg`` horizontally off the line to the camera, as the front end reads it: each eye's
    landmarks projected (px) and read by ``eye_gaze`` behind the front end's width gate."""
    t_mm = np.array([0.0, 0.0, distance_m * 1000.0])
    R = _yaw(head_yaw_deg)
    look = _yaw(gaze_deg) @ (-t_mm / np.linalg.norm(t_mm))
    gaze = {}
    for side, mid in EYE_MIDPOINTS_MM.items():
        m = t_mm + R @ mid
        span = R @ EYE_SPAN_MM[side]
        iris = m + R @ EYE_CENTRE_MM + EYE_RADIUS_MM * look
        points = (m - span / 2, m + span / 2, m + R @ [0, -4.5, 0], m + R @ [0, 4.5, 0], iris)
        px = [(K @ q)[:2] / (K @ q)[2] for q in points]
        gaze[side] = eye_gaze(*px, R, K, side, VisionConfig().eye_min_width_px)
    ok = all(np.all(np.isfinite(v)) for v in gaze.values())
    return FaceObservation(t_mm / 1000.0, R, gaze["left"] if ok else None, gaze["right"] if ok else None)


# the eyes at any distance, as the live system reads the camera front end's (Frame.eyes_checked: the
# front end gives eye vectors only for eyes it could measure)
FRONT_END = IntentConfig(gaze=GazeConfig(eye_max_distance_m=math.inf))


def _score(face: FaceObservation, config: IntentConfig = FRONT_END):
    return PotentialIntentDetector(config=config).score([PersonObservation(face=face, joints=skeleton())])[0]


def test_the_synthetic_eyes_read_their_angle():
    face = seen_face(20.0)
    angle = math.degrees(_core.eye_off_camera_rad(face.head_position_m, face.gaze_left, face.gaze_right))
    assert angle == pytest.approx(20.0, abs=0.5)
    assert _core.eye_off_camera_rad(np.array([0, 0, 1.0]), np.array([0, 0, -1.0]), np.array([0, 0, -1.0])) == 0.0


@pytest.mark.parametrize("gaze_deg", [-30.0, -24.0, 23.0, 25.0, 30.0])
def test_eyes_aside_outweigh_a_frontal_head_and_posture(gaze_deg):
    r = _score(seen_face(gaze_deg))
    assert r.head > 0.8 and r.posture > 0.8  # the head and the body face the camera
    assert not r.potential_intent and r.fused < PotentialIntentDetector().intent_threshold


@pytest.mark.parametrize("gaze_deg", [0.0, 5.0, -5.0, 10.0])
def test_eyes_on_the_camera_give_intent(gaze_deg):
    assert _score(seen_face(gaze_deg)).potential_intent


@pytest.mark.parametrize("head_yaw_deg", [-15.0, 15.0])
def test_eyes_turned_back_from_a_turned_head_onto_the_camera_give_intent(head_yaw_deg):
    # the angle is the eyes' own from the line to the camera, not their turn in the head
    assert _score(seen_face(0.0, head_yaw_deg=head_yaw_deg)).potential_intent
    assert not _score(seen_face(25.0, head_yaw_deg=head_yaw_deg)).potential_intent


def test_the_veto_grows_with_the_angle():
    fused = [_score(seen_face(a)).fused for a in (21.0, 25.0, 30.0, 45.0)]
    assert fused == sorted(fused, reverse=True) and fused[0] > fused[-1]


def test_eyes_narrower_than_the_gate_leave_the_head_rule():
    far = seen_face(30.0, distance_m=3.5)  # eyes about 5 px wide: not read, at any distance
    assert far.gaze_left is None
    r = _score(far)
    assert r.potential_intent  # the head's direction, as without eyes
    head_only = FaceObservation(far.head_position_m, far.head_rotation)
    assert r.fused == pytest.approx(_score(head_only).fused)


def test_thesis_mode_and_an_infinite_angle_have_no_veto():
    aside = seen_face(30.0)
    assert _score(aside, IntentConfig.thesis()).fused == pytest.approx(
        _score(FaceObservation(aside.head_position_m, aside.head_rotation), IntentConfig.thesis()).fused
    )
    no_veto = IntentConfig(gaze=GazeConfig(eye_max_distance_m=math.inf, eye_aside_deg=math.inf))
    assert _score(seen_face(23.0), no_veto).potential_intent and not _score(seen_face(23.0)).potential_intent


def test_eye_contact_score():
    aside, width = math.radians(20.0), math.radians(3.4)
    assert _core.eye_contact_score(aside, aside, width) == pytest.approx(0.5)
    assert _core.eye_contact_score(0.0, aside, width) > 0.9 > 0.1 > _core.eye_contact_score(2 * aside, aside, width)
    assert _core.eye_contact_score(1.0, math.inf, width) == 1.0
    assert math.isnan(_core.eye_contact_score(math.nan, aside, width))
    with pytest.raises(ValueError):
        _core.eye_contact_score(0.1, 0.0, width)
