"""Hand shape: fingers counted on worked hands (open, fist, the sign I-LOVE-YOU, turned and scaled), the
per-arm log, and the live system dropping a wave made with a closed hand while keeping one made with an open
hand or with hands never looked at."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent.config import SystemConfig
from hri_intent.gestures import GestureConfig
from hri_intent.hand_shape import (
    HandShapeLog,
    fingers_extended,
    is_open_hand,
    wave_made_with_open_hand,
)
from hri_intent.live.system import InteractionSystem
from hri_intent.observations import Frame, PersonObservation

from . import synthetic_body as sb

# Bone lengths of an adult hand (cm), wrist to the MCP joints, then each finger's phalanges.
_PALM = 9.0
_PHALANGES = (4.5, 2.5, 2.0)
_FINGER_ANGLES_DEG = (-12.0, -4.0, 4.0, 12.0)  # index .. little, fanned about the hand's axis


def _hand(extended=(True, True, True, True), scale_px=4.0, roll_deg=0.0, at=(300.0, 200.0)) -> np.ndarray:
    """21 keypoints of a hand pointing up (image y down): each finger straight, or curled into the palm
    (each phalanx turned 100 degrees further than the one before, the tip ending near the MCP)."""
    pts = np.zeros((21, 2))
    thumb_dir = np.array([-0.8, -0.6])
    for k in range(1, 5):
        pts[k] = k * 2.2 * thumb_dir
    for f, (angle, straight) in enumerate(zip(_FINGER_ANGLES_DEG, extended)):
        a = np.radians(angle)
        direction = np.array([np.sin(a), -np.cos(a)])
        mcp = _PALM * direction
        base = 5 + 4 * f
        pts[base] = mcp
        p, heading = mcp, np.arctan2(direction[1], direction[0])
        for i, length in enumerate(_PHALANGES):
            if not straight:
                heading += np.radians(100.0)  # curled: back toward the palm
            p = p + length * np.array([np.cos(heading), np.sin(heading)])
            pts[base + 1 + i] = p
    r = np.radians(roll_deg)
    rot = np.array([[np.cos(r), -np.sin(r)], [np.sin(r), np.cos(r)]])
    out = np.ones((21, 3))
    out[:, :2] = (pts * scale_px) @ rot.T + np.asarray(at)
    return out


@pytest.mark.parametrize("roll_deg", [0.0, 35.0, -60.0, 180.0])
@pytest.mark.parametrize("scale_px", [1.5, 4.0, 12.0])
def test_fingers_are_counted_whatever_the_hands_size_and_turn(roll_deg, scale_px):
    def count(ext):
        return fingers_extended(_hand(ext, scale_px, roll_deg))

    assert count((True, True, True, True)) == 4
    assert count((False, False, False, False)) == 0  # a fist
    assert count((True, False, False, True)) == 2  # I-LOVE-YOU (thumb, index and little finger)
    assert count((True, False, False, False)) == 1  # pointing


def test_an_open_hand_needs_three_straight_fingers_and_a_hand_with_points_missing_is_unknown():
    assert is_open_hand(_hand((True, True, True, False))) is True
    assert is_open_hand(_hand((True, True, False, False))) is False
    missing = _hand()
    missing[12] = 0.0
    assert is_open_hand(missing) is None
    assert is_open_hand(np.zeros((21, 3))) is None
    with pytest.raises(ValueError, match="21, 3"):
        fingers_extended(np.zeros((20, 3)))


def _hands(right=None, left=None) -> np.ndarray:
    return np.stack(
        [right if right is not None else np.zeros((21, 3)), left if left is not None else np.zeros((21, 3))]
    )


def test_the_log_counts_the_frames_of_a_span_per_arm_and_forgets_old_ones():
    log = HandShapeLog()
    for i in range(10):
        log.update(0.1 * i, _hands(right=_hand() if i % 2 else _hand((False,) * 4)))
    log.update(1.0, None)  # not looked at: nothing logged
    assert log.counts(0, 0.0, 0.95) == (10, 5)
    assert log.counts(1, 0.0, 0.95) == (0, 0)
    assert log.counts(0, 0.45, 0.95) == (5, 3)
    log.update(100.0, _hands(right=_hand()))
    assert log.counts(0, 0.0, 200.0) == (1, 1)


def test_a_wave_is_dropped_only_when_its_hand_was_seen_and_mostly_not_open():
    fist, open_ = _hand((False,) * 4), _hand()
    log = HandShapeLog()
    for i in range(20):
        log.update(0.1 * i, _hands(right=fist if i < 16 else open_))
    assert not wave_made_with_open_hand(log, 0, 0.0, 2.0, 0.34)  # 4 of 20 open
    assert wave_made_with_open_hand(log, 0, 1.55, 2.0, 0.34)  # its last frames: open
    assert wave_made_with_open_hand(log, 1, 0.0, 2.0, 0.34)  # the left hand was never seen
    assert wave_made_with_open_hand(log, 0, 0.0, 0.15, 0.34)  # 2 frames are no evidence
    assert wave_made_with_open_hand(log, 0, 0.0, 2.0, 0.0)  # the check off


def _frames(hand_of_wave, seconds=6.0, fps=30.0):
    """A natural right-hand wave beside a frontal face, the hands (or None) given by hand_of_wave(t)."""
    from hri_intent.observations import FaceObservation

    t, joints = sb.render(sb.natural_wave_right(start=1.5, seconds=3.0), seconds, fps=fps, jitter_px=1.0)
    face = FaceObservation(np.array([0.0, 0.0, 1.2]), np.eye(3))
    for x, j in zip(t, joints):
        hand = hand_of_wave(x)
        at = j[4, :2] + (0.0, -30.0)
        hands = None if hand is None else _hands(right=_hand(hand, at=at))
        yield Frame(float(x), (640, 480), (PersonObservation(face=face, joints=j, hands=hands),))


def _wave_events(hand_of_wave, **gestures):
    system = InteractionSystem(config=SystemConfig(gestures=GestureConfig(**gestures)))
    labels = [e.label for e in system.run(_frames(hand_of_wave)) if getattr(e, "type", "") == "gesture"]
    return labels, system.waves_without_open_hand


def test_the_live_system_answers_a_wave_made_with_an_open_hand_or_with_hands_not_looked_at():
    assert _wave_events(lambda t: (True,) * 4) == (["wave_right"], 0)
    assert _wave_events(lambda t: None) == (["wave_right"], 0)


def test_the_live_system_drops_the_same_swing_made_with_a_fist_unless_the_check_is_off():
    assert _wave_events(lambda t: (False,) * 4) == ([], 1)
    assert _wave_events(lambda t: (False,) * 4, wave_min_open_hand_fraction=0.0) == (["wave_right"], 0)


def test_only_raised_hands_are_looked_at_and_the_crop_lies_beyond_the_wrist_along_the_forearm():
    from hri_intent.vision.hands import hand_crop, raised_wrists

    rest = sb.pose()
    raised = sb.pose(r_elbow=sb.RS + (-0.3 * sb.W, 0.4 * sb.W), r_wrist=sb.RS + (-0.3 * sb.W, -0.5 * sb.W))
    assert raised_wrists(rest) == (False, False)
    assert raised_wrists(raised) == (True, False)
    x0, y0, x1, y1 = hand_crop(raised, 0, (640, 480))
    wrist = raised[4, :2]
    assert (y0 + y1) / 2 < wrist[1]  # above the wrist: the forearm points up
    assert x1 - x0 == pytest.approx(1.2 * sb.W, abs=2)
    no_wrist = raised.copy()
    no_wrist[4] = 0.0
    assert hand_crop(no_wrist, 0, (640, 480)) is None
