"""The potential-intent detector on synthetic people and bad input."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import (
    FaceObservation,
    IntentConfig,
    PersonObservation,
    PotentialIntentDetector,
    _core,
    face_from_openface,
)

from .test_posture import skeleton


@pytest.fixture(scope="module")
def det():
    return PotentialIntentDetector()


def facing(p, yaw=0.0):
    p = np.asarray(p, float)
    return FaceObservation(p, _core.look_at_alignment(p) @ _core.rot_y(yaw))


def test_engaged_person_vs_turned_away(det):
    # 1 m away, facing the camera with square shoulders (ratio 100/150 px ~ the thesis's
    # interaction postures) vs head turned 70 deg and body sideways.
    ok, away = det.score(
        [
            PersonObservation(facing([0.05, -0.1, 1.0]), skeleton()),
            PersonObservation(facing([0.05, -0.1, 1.0], yaw=1.2), skeleton(turn=1.2)),
        ]
    )
    assert ok.potential_intent and ok.fused > 0.6 and ok.measured == {"gaze", "head", "posture"}
    assert not away.potential_intent and away.fused < 0.3
    assert away.gaze == pytest.approx(0.0)


def test_several_people_are_scored_independently(det):
    people = [PersonObservation(facing([x, 0, 1.5]), skeleton(dx=x * 100)) for x in (-0.6, 0.0, 0.6)]
    people.append(PersonObservation(facing([0.2, 0, 1.5], yaw=2.0), skeleton(turn=1.3)))
    res = det.score(people)
    assert [r.potential_intent for r in res] == [True, True, True, False]
    batch_one = [det.score([p])[0].fused for p in people]
    np.testing.assert_allclose([r.fused for r in res], batch_one)


def test_missing_face_is_scored_from_the_body():
    renormalize = PotentialIntentDetector(config=IntentConfig.from_dict({"fusion": {"missing": "renormalize"}}))
    (r,) = renormalize.score([PersonObservation(None, skeleton())])
    assert r.measured == {"posture"} and np.isnan(r.gaze) and np.isnan(r.head)
    assert r.fused == pytest.approx(r.posture)  # renormalised
    zero = PotentialIntentDetector(config=IntentConfig.from_dict({"fusion": {"missing": "zero"}}))
    (z,) = zero.score([PersonObservation(None, skeleton())])
    assert z.fused == pytest.approx(0.38 * z.posture) and not z.potential_intent


def test_nothing_measured_and_broken_geometry(det):
    r1, r2, r3 = det.score(
        [
            PersonObservation(None, None),
            PersonObservation(FaceObservation(np.array([0, 0, -1.0]), np.eye(3)), np.zeros((25, 3))),
            PersonObservation(FaceObservation(np.array([np.nan, 0, 1.0]), np.eye(3)), skeleton()),
        ]
    )
    assert np.isnan(r1.fused) and not r1.potential_intent and r1.measured == frozenset()
    assert np.isnan(r2.fused) and not r2.potential_intent
    assert r3.measured == {"posture"}


def test_thesis_mode_scores_openface_rows(det):
    thesis = PotentialIntentDetector(config=IntentConfig.thesis())
    # A face 1 m away looking at the camera, shoulders 180 px apart (the thesis's
    # interaction class at 1 m): potential intent; turned 60 deg with 90 px: none.
    j = skeleton()
    j[2, 0], j[5, 0] = 230, 410
    face = face_from_openface([0, 0, 1000], [0, 0, 0])
    (r,) = thesis.score([PersonObservation(face, j)])
    assert r.potential_intent
    j2 = j.copy()
    j2[2, 0], j2[5, 0] = 275, 365
    (r2,) = thesis.score([PersonObservation(face_from_openface([0, 0, 1000], [0, 1.0, 0]), j2)])
    assert not r2.potential_intent


def test_bad_arrays(det):
    with pytest.raises(ValueError, match="25, 3"):
        det.score([PersonObservation(None, np.zeros((18, 3)))])
    with pytest.raises(ValueError, match="head_features"):
        det.score_features(np.zeros((2, 2)), np.zeros(2), np.zeros(2))
    with pytest.raises(ValueError, match="gaze_distance_m"):
        det.score_features(np.zeros((2, 3)), np.zeros(3), np.zeros(2))
    with pytest.raises(ValueError, match="head_rotation"):
        _core.PeopleBatch(
            face_present=np.ones(1, bool),
            head_position_m=np.zeros((1, 3)),
            head_rotation=np.zeros((1, 3)),
            gaze_left=np.zeros((1, 3)),
            gaze_right=np.zeros((1, 3)),
            eyes_valid=np.zeros(1, bool),
            joints=np.zeros((1, 25, 3)),
            body_present=np.zeros(1, bool),
        )


def test_empty_frame(det):
    assert det.score([]) == []
