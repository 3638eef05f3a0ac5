"""The default detector's gesture structure checks (GestureClassifier::
check_structure) and the 15 s cap: each everyday movement below is taken
for a gesture by the HMM bank and the hand-height rule alone (the detector
built without model names, i.e. without the checks) and rejected by exactly
one structural rule; the real greetings pass them (tests/test_gestures_e2e.py,
and here on synthetic greetings). Synthetic motion from hri_intent.evaluation.synth with
tuning seeds (below 2000, never the evaluation's)."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import _core
from hri_intent.evaluation import synth
from hri_intent.gestures import GestureDetector

from . import synthetic_body as sb


@pytest.fixture(scope="module")
def det():
    return GestureDetector()


@pytest.fixture(scope="module")
def unchecked(det):
    """The same detector with the structure checks off (no model names given to the core)."""
    from hri_intent.bundle import load_bundle

    g = load_bundle(None)["gestures"]
    models = [g["hmm"][n] for n in det.names]
    rules = [
        (det.names.index(f"handshake_{s}"), det.names.index(f"wave_{s}"), arm)
        for arm, s in enumerate(("right", "left"))
    ]
    d = GestureDetector()
    d.classifier = _core.GestureClassifier(
        g["segment_classifier"]["geometric"], models, len(det.names) - 1, 11, d.settings.core(), rules
    )
    return d


def labels(detector, seq, flush=True):
    """The labels reported over a sequence; flush=False leaves out a movement
    cut by the sequence's end (a scene may end mid-activity)."""
    detector._streams.clear()
    out = []
    for k in range(len(seq.time_s)):
        out += [e.label for e in detector.feed(0, float(seq.time_s[k]), seq.joints[k])]
    return out + ([e.label for e in detector.flush(0)] if flush else [])


def scene(name, seed, seconds=40.0, **kw):
    return synth.scene(name, seconds, capture=synth.Capture(jitter_px=3.0, seed=seed), **kw)


@pytest.mark.parametrize("name", ["scratch_head", "drink", "phone"])
def test_a_hand_at_the_face_is_no_wave(det, unchecked, name):
    seq = scene(name, 11)
    assert labels(unchecked, seq, False).count("wave_right") >= 3  # the bank + hand height: a raised hand is a wave
    assert labels(det, seq, False) == []


def test_an_arm_stretched_sideways_is_no_handshake(det, unchecked):
    seq = scene("point", 12)
    assert labels(unchecked, seq, False).count("handshake_right") >= 3
    assert labels(det, seq, False) == []


def test_a_handshake_held_out_forward_passes_and_sideways_does_not(det, unchecked):
    # Hand-built: the same hold with the wrist 0.35 (forward, foreshortened) or
    # 1.3 shoulder widths (the arm stretched out sideways) from its shoulder.
    t, j = sb.render(sb.handshake_right(start=1.0, hold_s=2.0), 5, 10)
    assert det.classifier.classify(t, j)["model"] == det.names.index("handshake_right")
    side = j.copy()
    out = (t > 1.6) & (t < 3.8)
    side[out, 4, :2] = sb.RS + (-1.28 * sb.W, -0.1 * sb.W)  # wrist out to the side at shoulder height
    side[out, 3, :2] = sb.RS + (-0.65 * sb.W, -0.05 * sb.W)
    assert unchecked.classifier.classify(t, side)["model"] == det.names.index("handshake_right")
    assert det.classifier.classify(t, side)["model"] == -1


def test_crossed_arms_are_no_prayer(det, unchecked):
    seq = scene("cross_arms", 13)
    assert labels(unchecked, seq, False).count("pray") >= 3  # both wrists rise to the chest: the pray segment
    assert labels(det, seq, False) == []


def test_hands_joined_at_the_chest_are_a_prayer_and_crossed_are_not(det, unchecked):
    t, j = sb.render(sb.pray(start=1.0, hold_s=1.5), 5, 10, jitter_px=3.0, seed=3)
    seq = synth.Sequence("pray", t, j, j)
    assert labels(det, seq) == ["pray"]
    crossed = j.copy()
    # the wrists cross over as they come up: at the chest the right one is 0.6 widths right of the left one
    up = np.clip((sb.SY + 1.35 * sb.W - j[:, 4, 1]) / (0.7 * sb.W), 0, 1)
    crossed[:, 4, 0] += 0.35 * sb.W * up
    crossed[:, 7, 0] -= 0.35 * sb.W * up
    assert labels(unchecked, synth.Sequence("crossed", t, crossed, crossed)) == ["pray"]
    assert labels(det, synth.Sequence("crossed", t, crossed, crossed)) == []


def test_standing_up_and_sitting_down_are_no_bow(det, unchecked):
    seq = scene("sit_down", 14, seconds=60.0)
    # leaning forward to stand up drops the head over the shoulders
    assert labels(unchecked, seq, False).count("bow") >= 3
    assert labels(det, seq, False) == []


@pytest.mark.parametrize("seed", [10, 12, 13])
def test_standing_up_from_a_chair_is_no_bow(det, seed):
    # Leaning forward to stand up drops the head, then the neck rises far above
    # where the movement began (a bow starts upright: kBowNeckRiseBw); these
    # seeds each gave 2-4 bows before that check.
    assert "bow" not in labels(det, scene("sit_down", seed, seconds=60.0), False)


def test_a_bow_passes_and_the_same_bow_while_the_body_rises_does_not(det, unchecked):
    t, j = sb.render(sb.bow(start=1.0), 5, 10)
    assert det.classifier.classify(t, j)["model"] == det.names.index("bow")
    rising = j.copy()
    # the body rises 1.2 widths
    rising[..., 1] -= (np.clip(t - 1.0, 0, 2.0) * 0.6 * sb.W)[:, None] * (rising[..., 2] > 0)
    assert unchecked.classifier.classify(t, rising)["model"] == det.names.index("bow")
    assert det.classifier.classify(t, rising)["model"] == -1


def test_a_bow_while_turning_away_is_no_bow(det, unchecked):
    t, j = sb.render(sb.bow(start=1.0), 5, 10)
    turned = j.copy()
    narrow = 1.0 - 0.6 * np.clip((t - 1.0) / 1.5, 0, 1)  # the shoulders narrow to 0.4 of their width (a turn)
    for side in (2, 3, 4, 5, 6, 7):
        turned[:, side, 0] = 320 + (j[:, side, 0] - 320) * narrow
    assert unchecked.classifier.classify(t, turned)["model"] == det.names.index("bow")
    assert det.classifier.classify(t, turned)["model"] == -1


@pytest.mark.parametrize("label", ["wave_right", "wave_left", "handshake_right", "handshake_left", "bow", "pray"])
def test_synthetic_greetings_pass_the_checks(det, label):
    seq = synth.gesture(label, 4, capture=synth.Capture(jitter_px=3.0, seed=21))
    assert labels(det, seq) == [label] * 4


def test_never_resting_motion_makes_no_event_at_the_cap(det):
    # Bent forward and bobbing without pause (+-0.15 shoulder widths at 0.6 Hz)
    # for 38 s: the movement's first 15 s are a bow to the bank, but nothing is
    # held still and the trunk never comes back up (no early report), and a
    # movement that never rests is cut at max_gesture_s without a decision.
    def bob(x):
        down = sb._smooth((x - 1.0) / 1.0)
        return sb.pose(
            head_drop=0.45 * down + 0.15 * np.sin(2 * np.pi * 0.6 * max(x - 2.0, 0.0)), shoulder_drop=0.1 * down
        )

    t, j = sb.render(bob, 40, 10, jitter_px=1.0)
    first = (t > 0.5) & (t < 15.5)
    assert det.classifier.classify(t[first], j[first])["model"] == det.names.index("bow")
    s = det._stream(7)
    s.reset()
    events, open_frames = [], 0
    for k in range(len(t)):
        events += s.feed(float(t[k]), j[k])
        open_frames += s.recording
    assert open_frames > 0.9 * len(t)  # the movement was open throughout: cut at the cap, twice
    assert events == []


def raised_hand(start=1.0, hold_s=1.5):
    """The right hand raised 0.8 widths above the shoulder (as hi_r3, hi_r4: no swings), held, lowered."""
    up_elbow, up_wrist = sb.RS + (-0.6 * sb.W, 0.05 * sb.W), sb.RS + (-0.55 * sb.W, -0.8 * sb.W)

    def f(x):
        s = x - start
        w = sb._smooth(s / 0.8) if s < 0.8 + hold_s else 1.0 - sb._smooth((s - 0.8 - hold_s) / 0.8)
        return sb.pose(
            r_elbow=sb._lerp(sb.HANG["r_elbow"], up_elbow, w), r_wrist=sb._lerp(sb.HANG["r_wrist"], up_wrist, w)
        )

    f.down_s = start + 0.8 + hold_s + 0.8
    return f


def reports(det, t, j):
    s = det._stream(3)
    s.reset()
    out = [(float(t[k]), det.names[r["model"]]) for k in range(len(t)) for r in s.feed(float(t[k]), j[k])]
    return out + [(float(t[-1]), det.names[r["model"]]) for r in s.flush()]


@pytest.mark.parametrize("fps", [10, 30])
def test_a_raised_hand_is_reported_once_it_is_down_again(det, fps):
    hand = raised_hand()
    t, j = sb.render(hand, 8, fps, jitter_px=3.0, seed=fps)
    out = reports(det, t, j)
    assert [lab for _, lab in out] == ["wave_right"]
    # as the hand comes down, not still_end_s (1 s) after the movement ends
    assert hand.down_s - 0.8 < out[0][0] <= hand.down_s + 0.3


def test_a_wrist_not_seen_is_not_a_hand_at_rest(det):
    hand = raised_hand(hold_s=1.5)  # held from 1.8 to 3.3 s
    t, j = sb.render(hand, 8, 10, jitter_px=3.0, seed=4)
    j[(t > 2.25) & (t < 2.45), 4] = 0  # the raised wrist not seen for two frames
    out = reports(det, t, j)
    assert [lab for _, lab in out] == ["wave_right"] and out[0][0] > hand.down_s - 0.8


def test_a_bow_is_reported_once_it_is_back_up(det):
    b = sb.bow(start=1.0, hold_s=0.0)
    t, j = sb.render(b, 6, 10, jitter_px=3.0, seed=8)
    out = reports(det, t, j)
    assert [lab for _, lab in out] == ["bow"] and out[0][0] <= b.end_s + 0.3


def test_a_bundle_says_whether_its_sequences_were_collapsed():
    import copy

    from hri_intent.bundle import BundleError, load_bundle, validate_bundle

    b = load_bundle(None)
    assert b["gestures"]["collapse_repeats"] is None  # the shipped bundle: as its end symbol says (collapsed)
    collapsed = GestureDetector(b).classifier
    kept = GestureDetector({**b, "gestures": {**b["gestures"], "collapse_repeats": False}}).classifier
    assert collapsed.classify_labels([1, 1])["log_likelihoods"] == collapsed.classify_labels([1])["log_likelihoods"]
    assert kept.classify_labels([1, 1])["log_likelihoods"] != kept.classify_labels([1])["log_likelihoods"]
    raw = copy.deepcopy(b["raw"])
    raw["models"]["gestures"]["collapse_repeats"] = "yes"
    with pytest.raises(BundleError, match="collapse_repeats"):
        validate_bundle(raw)


def test_a_hand_lowered_out_of_the_image_is_down(det):
    # A person close to the camera: everything lower than 0.9 shoulder widths
    # below the shoulders is out of view, so the lowered wrist disappears.
    hand = raised_hand()
    t, j = sb.render(hand, 8, 10, jitter_px=3.0, seed=6)
    j[j[..., 1] > sb.SY + 0.9 * sb.W] = 0
    out = reports(det, t, j)
    assert [lab for _, lab in out] == ["wave_right"] and out[0][0] <= hand.down_s + 0.3


def test_a_bow_whose_neck_is_mostly_unseen_is_no_bow(det, unchecked):
    # The neck (and so where the shoulders are going) lost in 40 % of the
    # frames: the body may be leaving the image, not bowing.
    t, j = sb.render(sb.bow(start=1.0), 5, 10)
    assert det.classifier.classify(t, j)["model"] == det.names.index("bow")
    lost = j.copy()
    lost[np.arange(len(t)) % 5 < 2, 1] = 0
    assert unchecked.classifier.classify(t, lost)["model"] == det.names.index("bow")
    assert det.classifier.classify(t, lost)["model"] == -1
    some = j.copy()
    some[np.arange(len(t)) % 5 == 0, 1] = 0  # lost in 20 %: still a bow
    assert det.classifier.classify(t, some)["model"] == det.names.index("bow")
