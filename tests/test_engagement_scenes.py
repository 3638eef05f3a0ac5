"""A person engaged must have looked at the camera on the frames that count: the engagement restarts
when the face is lost and at a scene cut, and nothing of a track crosses a cut (synthetic frames)."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import _core
from hri_intent.config import EngagementConfig
from hri_intent.live.engagement import Engagement
from hri_intent.live.system import InteractionSystem, SystemConfig
from hri_intent.observations import Frame, PersonObservation
from hri_intent.vision.scene import scene_signature

from .test_face_channel import face, skeleton

FPS = 30.0
LOOKING = PersonObservation(face=face(0.0), joints=skeleton())
FACE_LOST = PersonObservation(joints=skeleton())  # the same body, its face not found


def _run(segments, system=None, image_of=None):
    """Step (person, seconds) segments at FPS; returns the system and its events as dicts, each with
    the segment it came in."""
    system = system or InteractionSystem(config=SystemConfig())
    events, i = [], 0
    for k, (person, seconds) in enumerate(segments):
        for _ in range(round(seconds * FPS)):
            image = None if image_of is None else image_of(k)
            frame = Frame(
                i / FPS, (640, 480), (person,), i, image, scene=None if image is None else scene_signature(image)
            )
            events += [{**e.to_dict(), "segment": k} for e in system.step(frame)]
            i += 1
    return system, events


def _engaged(events):
    return [e for e in events if e["type"] == "intent_changed" and e["intent"]]


def test_glances_do_not_add_up_across_a_lost_face():
    # 0.6 s of looking (0.9 s with the face held face_hold_s after it), the face lost for 0.6 s, 0.7 s of
    # looking: each look is shorter than the 1 s engagement needs (before, the first one's evidence
    # carried over and the second engaged)
    _, events = _run([(LOOKING, 0.6), (FACE_LOST, 0.6), (LOOKING, 0.7)])
    assert _engaged(events) == []
    # one unbroken second engages
    _, events = _run([(LOOKING, 0.6), (FACE_LOST, 0.6), (LOOKING, 1.2)])
    assert [e["segment"] for e in _engaged(events)] == [2]


def test_a_face_missed_for_less_than_the_hold_does_not_restart():
    hold = SystemConfig().face_hold_s
    _, events = _run([(LOOKING, 0.7), (FACE_LOST, hold - 0.1), (LOOKING, 0.4)])
    assert len(_engaged(events)) == 1


def test_an_engaged_person_keeps_the_hysteresis_when_the_face_is_lost():
    _, events = _run([(LOOKING, 1.5), (FACE_LOST, 0.6), (LOOKING, 0.5)])
    changes = [(e["intent"], e["segment"]) for e in events if e["type"] == "intent_changed"]
    assert changes == [(True, 0)]  # 0.6 s without a face is less than disengage_after_s


def test_no_face_channel_keeps_the_body_only_rule():
    # a source without faces (the thesis CSV, OpenPose alone): posture engages, nothing restarts
    system = InteractionSystem(config=SystemConfig())
    events = []
    for i in range(45):
        events += [e.to_dict() for e in system.step(Frame(i / FPS, (640, 480), (FACE_LOST,), i, face_channel=False))]
    assert len(_engaged(events)) == 1


def test_engagement_restart_keeps_an_engaged_person():
    params = EngagementConfig().core()
    e = _core.Engagement()
    for k in range(20):
        e.update(params, k / FPS, True)
    assert 0 < e.level < 1
    e.restart()
    assert e.level == 0.0
    py = Engagement()
    for k in range(40):
        py.update(k / FPS, True)
    assert py.engaged
    py.restart()
    assert py.engaged and py.level == 1.0


def _shot(k):
    """Two shots of a film: the same framing, another grey (a cut between them)."""
    return np.full((480, 640, 3), 60 if k % 2 == 0 else 200, np.uint8)


def test_looking_across_a_scene_cut_starts_again():
    # 0.7 s in one shot, 0.7 s in the next: the same place in the picture, but a cut between, so a
    # new id whose evidence starts from nothing
    system, events = _run([(LOOKING, 0.7), (LOOKING, 0.7)], image_of=_shot)
    assert _engaged(events) == []
    appeared = [e["person"] for e in events if e["type"] == "person_appeared"]
    assert len(appeared) == 2 and system.tracker.scene_cuts == 1
    _, events = _run([(LOOKING, 0.7), (LOOKING, 1.2)], image_of=_shot)
    assert [(e["person"], e["segment"]) for e in _engaged(events)] == [(1, 1)]


def test_a_held_face_does_not_cross_a_cut():
    # the face seen up to the cut is not held onto the body after it: the new id has no face, no intent
    system, _ = _run([(LOOKING, 0.5), (FACE_LOST, 0.1)], image_of=_shot)
    (st,) = system.people.values()
    assert st.pid == 1 and st.face is None and st.last_face is None
    assert not st.intent.potential_intent


def test_a_source_signature_cuts_without_the_image():
    system = InteractionSystem(config=SystemConfig())
    for i in range(20):
        sig = scene_signature(_shot(i // 10))
        system.step(Frame(i / FPS, (640, 480), (LOOKING,), i, scene=sig))
    assert system.tracker.scene_cuts == 1 and sorted(system.people) == [1]


@pytest.mark.parametrize("gap_frames", [0, 3])
def test_the_engagement_timer_is_frame_rate_free_after_a_restart(gap_frames):
    # after the restart the 1 s counts from the first frame with the face again, whatever frames came
    _, events = _run([(LOOKING, 0.5), (FACE_LOST, 0.4 + gap_frames / FPS), (LOOKING, 1.1)])
    (e,) = _engaged(events)
    t_back = round((0.9 + gap_frames / FPS) * FPS) / FPS
    assert e["t"] - t_back == pytest.approx(1.0, abs=1.5 / FPS)
