"""Greetings as a real camera sees them (the stream's greeting cues): a small
fast wave beside the head with the elbow low or out of view, answered early
and once; a handshake held out, never a wave; joined hands held from the
first frame, a prayer; a still photo with sensor noise, no gesture."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent.gestures import GestureDetector

from . import synthetic_body as sb


def _events(motion, seconds, fps=30.0, jitter_px=1.0, seed=0):
    t, j = sb.render(motion, seconds, fps=fps, jitter_px=jitter_px, seed=seed)
    det = GestureDetector()
    return [(float(x), e) for x, frame in zip(t, j) for e in det.feed(0, x, frame)] + [
        (float(t[-1]), e) for e in det.flush(0)
    ]


@pytest.mark.parametrize("elbow_in_view", [True, False])
@pytest.mark.parametrize("fps", [15.0, 30.0])
def test_a_small_wave_beside_the_head_is_answered_within_two_seconds_and_once(fps, elbow_in_view):
    wave = sb.natural_wave_right(start=1.0, seconds=10.0, elbow_in_view=elbow_in_view)
    events = _events(wave, 13.0, fps=fps)
    assert [e.label for _, e in events] == ["wave_right"]
    at, e = events[0]
    assert at - 1.0 <= 2.0  # within 2 s of the wave's start, though it goes on for 10 s
    assert e.start_s == pytest.approx(1.0, abs=0.4)


def test_a_wave_after_a_pause_is_answered_again():
    first, second = sb.natural_wave_right(start=1.0, seconds=3.0), sb.natural_wave_right(start=7.0, seconds=3.0)

    def both(t):
        return second(t) if t >= 6.0 else first(t)

    assert [e.label for _, e in _events(both, 12.0)] == ["wave_right", "wave_right"]


@pytest.mark.parametrize("seed", range(5))
def test_a_handshake_held_out_with_jitter_is_never_a_wave(seed):
    labels = [e.label for _, e in _events(sb.handshake_right(start=1.0, hold_s=2.0), 6.0, jitter_px=3.0, seed=seed)]
    assert labels == ["handshake_right"]


def test_hands_joined_at_the_chest_from_the_first_frame_are_a_prayer():
    chest_r, chest_l = np.array([315.0, sb.SY + 0.5 * sb.W]), np.array([325.0, sb.SY + 0.5 * sb.W])
    el_r, el_l = sb.RS + (0.05 * sb.W, 0.75 * sb.W), sb.LS + (-0.05 * sb.W, 0.75 * sb.W)

    def held(_t):
        return sb.pose(r_elbow=el_r, r_wrist=chest_r, l_elbow=el_l, l_wrist=chest_l)

    events = _events(held, 3.0)
    assert [e.label for _, e in events] == ["pray"]
    assert events[0][0] <= 1.0 and events[0][1].rule == "hands_joined"


def test_a_still_photo_with_sensor_noise_makes_no_gesture():
    """20 s at 30 FPS of skimage's astronaut in a 640x480 frame with +-3 grey levels of noise, alone and four
    times side by side: MediaPipe's guessed arms jitter, and the jitter is no greeting; still people keep
    their ids (one each for the 20 s) and are engaged once."""
    cv2 = pytest.importorskip("cv2")
    pytest.importorskip("mediapipe")
    from skimage import data

    from hri_intent.config import VisionConfig
    from hri_intent.live.robot import RecordingRobot
    from hri_intent.live.system import InteractionSystem
    from hri_intent.vision.front_end import MediaPipeFrontEnd

    astronaut = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    one = np.full((480, 640, 3), 90, np.uint8)
    one[:, 80:560] = cv2.resize(astronaut, (480, 480), interpolation=cv2.INTER_AREA)
    four = np.full((480, 640, 3), 90, np.uint8)
    four[320:] = cv2.resize(cv2.hconcat([astronaut] * 4), (640, 160), interpolation=cv2.INTER_AREA)
    rng = np.random.default_rng(0)
    for image, faces in ((one, 2), (four, 4)):
        system = InteractionSystem(robot=RecordingRobot())
        events = []
        with MediaPipeFrontEnd(VisionConfig(max_faces=faces)) as fe:
            for i in range(600):
                noisy = np.clip(image.astype(np.int16) + rng.integers(-3, 4, image.shape), 0, 255).astype(np.uint8)
                events += system.step(fe.process(noisy, i / 30.0, i))
        events += system.finish()
        gestures = [e for e in events if e["type"] == "gesture"]
        assert gestures == [], (faces, gestures)
        ids = [e["person"] for e in events if e["type"] == "person_appeared"]
        engagements = [e["person"] for e in events if e["type"] == "intent_changed" and e["intent"]]
        assert len(ids) == len(set(ids)) == (1 if image is one else 4), ids
        assert engagements and len(engagements) == len(set(engagements)), engagements  # the gate opened, once each


def test_a_hand_raised_beside_the_head_and_held_without_a_swing_is_a_wave_not_a_handshake():
    """The forearm upright, the elbow low: a "hi" (a wave whose fingers flap, which the pose model cannot
    see); a handshake's forearm points forward at the camera."""
    hello = sb.natural_wave_right(start=1.0, seconds=1.5, swing_bw=0.0)
    assert [e.label for _, e in _events(hello, 5.0)] == ["wave_right"]


@pytest.mark.parametrize("seed", range(3))
def test_a_handshake_made_while_the_other_hand_is_up_at_the_chest_is_no_handshake(seed):
    """Both hands up in front of the chest is a two-handed movement (signing, talking with the hands): the
    same right-arm movement that is a handshake with the left arm hanging is none with the left hand held up."""
    shake = sb.handshake_right(start=1.0, hold_s=2.0)
    l_elbow, l_wrist = sb.LS + (-0.05 * sb.W, 0.8 * sb.W), sb.LS + (-0.35 * sb.W, 0.5 * sb.W)

    def with_left_hand_up(t):
        j = shake(t)
        j[6, :2], j[7, :2] = l_elbow, l_wrist
        return j

    assert [e.label for _, e in _events(with_left_hand_up, 6.0, jitter_px=1.0, seed=seed)] == []
