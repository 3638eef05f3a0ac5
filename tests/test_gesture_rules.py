"""The default detector's rules on synthetic motion (tests/synthetic_body.py):
noise opens no movement, reports come while a gesture lasts and once per
gesture, missing joints and the hips out of view are handled, pray is found."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import _core
from hri_intent.gestures import GestureDetector
from hri_intent.training.segment_annotation import mirror_joints

from . import synthetic_body as sb


@pytest.fixture(scope="module")
def det():
    return GestureDetector()


def stream_run(det, t, j, person=0):
    """(events with the time they were reported, frames with a movement open)."""
    s = det._stream(person)
    s.reset()
    out, open_frames = [], 0
    for k in range(len(t)):
        out += [(t[k], det.event_from_result(person, r)) for r in s.feed(float(t[k]), j[k])]
        open_frames += s.recording
    out += [(t[-1], det.event_from_result(person, r)) for r in s.flush()]
    return out, open_frames


@pytest.mark.parametrize("fps", [10, 30])
@pytest.mark.parametrize("jitter", [3.0, 5.0])
def test_a_jittered_still_person_never_opens_a_movement(det, fps, jitter):
    t, j = sb.render(sb.still, 60, fps, jitter_px=jitter, seed=int(jitter * fps))
    events, open_frames = stream_run(det, t, j)
    assert events == [] and open_frames == 0


def test_a_still_person_with_missing_joints_and_glitches_gives_nothing(det):
    t, j = sb.render(sb.still, 60, 30, jitter_px=3.0, missing=0.1, seed=2)
    j[::47, 4, :2] += 216  # one-frame landmark jumps (a pose estimator on a still image)
    assert stream_run(det, t, j)[0] == []


@pytest.mark.parametrize("fps", [10, 30])
def test_a_continuing_wave_is_reported_once_and_early(det, fps):
    wave = sb.wave_right(start=1.0, swings=40, lower=False)  # waving for 16 s without a rest
    t, j = sb.render(wave, 20, fps, jitter_px=3.0, seed=fps)
    events, _ = stream_run(det, t, j)
    assert [e.label for _, e in events] == ["wave_right"]
    at, e = events[0]
    assert at - wave.second_swing_s <= 2.0  # within 2 s of the second swing
    assert e.start_s == pytest.approx(1.0, abs=0.35)  # where the movement began
    assert e.end_s == pytest.approx(at)  # the last frame the decision used


def test_waves_after_a_rest_are_reported_again(det):
    w1, w2 = sb.wave_right(start=1.0, swings=6), sb.wave_right(start=9.0, swings=6)
    t, j = sb.render(lambda x: w1(x) if x < 8.0 else w2(x), 16, 10, jitter_px=3.0)
    events, _ = stream_run(det, t, j)
    assert [e.label for _, e in events] == ["wave_right", "wave_right"]
    assert all(at <= w.end_s + 1.5 for (at, _), w in zip(events, (w1, w2)))


def test_a_mirrored_wave_is_the_left_wave(det):
    t, j = sb.render(sb.wave_right(swings=6), 8, 30, jitter_px=3.0)
    assert [e.label for _, e in stream_run(det, t, mirror_joints(j))[0]] == ["wave_left"]


def test_a_handshake_is_reported_while_the_hand_is_held_out(det):
    hs = sb.handshake_right(start=1.0, hold_s=3.0)
    t, j = sb.render(hs, 8, 30, jitter_px=3.0)
    events, _ = stream_run(det, t, j)
    assert [e.label for _, e in events] == ["handshake_right"]
    assert events[0][0] < 1.0 + 0.7 + 3.0  # before the hand is lowered


@pytest.mark.parametrize("hips", [True, False])
def test_bow_with_and_without_the_hips(det, hips):
    b = sb.bow(start=1.0, hips=hips)
    t, j = sb.render(b, 6, 10, jitter_px=3.0)
    events, _ = stream_run(det, t, j)
    assert [e.label for _, e in events] == ["bow"]
    assert events[0][0] <= b.end_s + 1.5


@pytest.mark.parametrize(
    "fps, mirrored, hips", [(10, False, True), (30, False, True), (10, True, True), (10, False, False)]
)
def test_pray_is_one_event(det, fps, mirrored, hips):
    p = sb.pray(start=1.0, hold_s=1.5)
    t, j = sb.render(lambda x: sb.pose(hips=hips) if x < 1.0 else p(x), 7, fps, jitter_px=3.0)
    if not hips:
        j[:, 8:15] = 0
    if mirrored:
        j = mirror_joints(j)
    events, _ = stream_run(det, t, j)
    assert [e.label for _, e in events] == ["pray"]  # hands up is the prayer; hands down is nothing
    assert events[0][0] <= p.end_s + 1.5


def test_waves_with_missing_joints(det):
    t, j = sb.render(sb.wave_right(swings=6), 8, 10, jitter_px=3.0, missing=0.1, seed=5)
    assert [e.label for _, e in stream_run(det, t, j)[0]] == ["wave_right"]


def test_a_raised_hand_whose_wrist_drops_out_keeps_the_waves_pause_open(det):
    # A wave, then the hand held up still (a pause); the wrist is missing in
    # every third frame. A dropped wrist is held at its filtered position (up
    # to max_gap_s), so the arm stays raised and the pause gets
    # still_end_raised_s (2 s), not still_end_s (1 s): the movement is still
    # open 1.8 s into the pause, and the wave is one event.
    wave = sb.wave_right(start=1.0, swings=4, lower=False)
    swings_end = wave.end_s - 0.8  # the forearm is back in the middle: the hand stops there
    t, j = sb.render(lambda x: wave(min(x, swings_end)), swings_end + 1.9, 10, jitter_px=1.0, seed=3)
    j[::3, 4] = 0
    s = det._stream(0)
    s.reset()
    events = []
    for k in range(len(t)):
        events += s.feed(float(t[k]), j[k])
        if t[k] > swings_end + 0.5:  # the last frames (from 0.5 s into the pause): still open
            assert s.recording, t[k]
    assert [det.names[e["model"]] for e in events] == ["wave_right"]


def test_a_segment_without_its_joints_is_unknown_not_zero(det):
    # The right wrist is not seen until the raise is nearly done: the raise's
    # segment has too little valid data to be labelled (-1, not 0, which the
    # HMMs would read as "lower an arm"); with the wrist seen it is a raise (1).
    t, j = sb.render(sb.wave_right(start=0.5, swings=2), 4, 10)
    first = [s["label"] for s in det.classifier.classify(t, j)["segments"] if s["parts"] == _core.PART_RIGHT_ARM][0]
    j[t < 1.25, 4] = 0
    r = det.classifier.classify(t, j)
    labels = [s["label"] for s in r["segments"] if s["parts"] == _core.PART_RIGHT_ARM]
    assert first == 1 and labels[0] == -1
    # the bank skips it: the other segments' labels decide
    assert det.classify_labels([-1, *labels[1:]]) == det.classify_labels(labels[1:])


@pytest.mark.parametrize("fps", [10, 30])
def test_walking_and_turning_with_arm_swing_gives_at_most_one_false_gesture_in_two_minutes(det, fps):
    walk = sb.walking(speed_bw_per_s=1.0, swing_deg=20.0, freq_hz=1.0, turn_every_s=6.0)
    t, j = sb.render(walk, 120, fps, jitter_px=3.0, seed=fps)
    assert len(stream_run(det, t, j)[0]) <= 1


# ---------------------------------------------------------------- the lower body out of view


@pytest.mark.parametrize("label", ["pray", "handshake_right", "handshake_left", "bow"])
def test_gestures_of_a_close_person_whose_hands_hang_out_of_view(det, label):
    # crop_hips: every joint lower than neck + 0.9 shoulder widths is missing,
    # so the hanging wrists are never seen: a prayer's hands appear at the
    # chest. Each repetition is found once, with its label.
    from hri_intent.evaluation import synth
    from hri_intent.evaluation.matching import match_events, run_detector

    seq = synth.gesture(label, 4, capture=synth.Capture(jitter_px=3.0, crop_hips=True, seed=77))
    assert not (seq.joints[:, [4, 7, 8], 0] != 0).all(axis=1).any()  # never both wrists and the hip in one frame
    events = run_detector(GestureDetector(), seq.time_s, seq.joints)
    pairs = match_events(seq.repetitions, events)
    assert [e.label for e in events] == [label] * 4
    assert all(i is not None and j is not None for i, j in pairs)


def _fed(det, frames):
    s = det._stream(0)
    s.reset()
    for k, j in enumerate(frames):
        s.feed(k / 10.0, j)
    return np.array(s.last_filtered)


def test_a_wrist_out_of_view_hangs_below_its_elbow_only_when_the_lower_body_is_out_of_view(det):
    close = sb.pose(hips=False)
    close[[4, 7]] = 0  # both wrists below the image's edge
    f = _fed(det, [close] * 10)
    for wrist, elbow in ((4, 3), (7, 6)):
        assert f[wrist, 2] > 0 and f[wrist, 0] == pytest.approx(f[elbow, 0])  # straight below the elbow
        assert f[wrist, 1] - f[elbow, 1] == pytest.approx(0.96 * 0.7 * sb.W, rel=0.05)  # a forearm's length
    # the hips in view: a missing wrist is occluded, not out of view
    full = sb.pose(hips=True)
    full[[4, 7]] = 0
    assert (_fed(det, [full] * 10)[[4, 7], 2] == 0).all()
    # a wrist last seen at the ear (a phone call) did not leave the view downwards
    phone = sb.pose(hips=False, r_wrist=sb.RS + (10, -0.5 * sb.W))
    lost = phone.copy()
    lost[4] = 0
    assert _fed(det, [phone] * 5 + [lost] * 10)[4, 2] == 0


def test_a_turn_with_the_hands_out_of_view_gives_no_bow(det):
    # The wrists hang out of view and follow the elbows while the body turns:
    # their segments have nearly zero angles, nearest the trunk's in angle
    # space; an arm segment never takes a trunk label (a bow).
    from hri_intent.evaluation import synth
    from hri_intent.evaluation.matching import run_detector

    seq = synth.scene("turn", 120, capture=synth.Capture(jitter_px=3.0, crop_hips=True, seed=2030))
    assert run_detector(GestureDetector(), seq.time_s, seq.joints) == []


def _still_image_seen_by_a_camera(jitter_px, seed, seconds=60.0):
    """A standing person as MediaPipe reports a still image at 30 FPS: white
    jitter on every joint, the arm joints' visibility flickering around the
    front end's 0.5 threshold (missing in 30 % of the frames, confidence 0.5-0.6
    otherwise) and about every 2 s one joint jumping 200 px for one or two frames."""
    from hri_intent.evaluation import synth

    seq = synth.scene("stand", seconds, capture=synth.Capture(fps=30, jitter_px=jitter_px, seed=seed))
    j = seq.joints.copy()
    rng = np.random.default_rng(seed)
    n = len(j)
    for a in (3, 4, 6, 7):
        gone = rng.random(n) < 0.3
        j[gone, a] = 0
        j[~gone, a, 2] = rng.uniform(0.5, 0.6, (~gone).sum())
    for k in rng.choice(n - 2, n // 60, replace=False):
        joint, d = rng.integers(0, 8), rng.normal(size=2)
        for kk in range(k, k + rng.integers(1, 3)):
            if j[kk, joint, 0] != 0:
                j[kk, joint, :2] += 200 * d / np.linalg.norm(d)
    return seq.time_s, j


@pytest.mark.parametrize("jitter_px", [8.0, 12.6])
@pytest.mark.parametrize("seed", [100, 101, 102])
def test_a_still_image_seen_by_a_camera_gives_no_gesture(jitter_px, seed):
    # 12.6 px: the wrist "moves" a median 3.7 shoulder widths / s, as MediaPipe's
    # landmarks on the still COCO image did (README, live footage). The gate's
    # floor (3 x the RMS speed measured while nothing moves) and jumps followed
    # only once confirmed for 0.1 s keep it shut; before: 3-4 false gestures in 6 minutes.
    t, j = _still_image_seen_by_a_camera(jitter_px, seed)
    ok = (j[1:, 4, 0] != 0) & (j[:-1, 4, 0] != 0)
    width = np.median(np.hypot(*(j[:, 2, :2] - j[:, 5, :2]).T))
    wrist_speed = np.median(np.hypot(*np.diff(j[:, 4, :2], axis=0).T)[ok]) / width * 30
    assert wrist_speed > (3.3 if jitter_px > 10 else 2.0)
    assert GestureDetector().feed_recording(t, j) == []


def test_an_arm_carried_along_is_no_arm_segment(det):
    # The hanging right wrist comes 0.4 shoulder widths nearer its shoulder
    # and turns 3 degrees out in 0.4 s, then back (the arms foreshortened by
    # a bow towards the camera): segments, but turning less than a forearm
    # swing (15 degrees) or a raise (30) of Table 5.1, so of unknown kind
    # whatever the classifier's nearest label; turned 12 degrees out (phi 39)
    # it is a swing again.
    def carried(deg):
        def f(t):
            u = sb._smooth((t - 1.0) / 0.4) - sb._smooth((t - 2.0) / 0.4)
            a = np.radians(deg) * u
            return sb.pose(r_wrist=sb.RS + (1.35 - 0.4 * u) * sb.W * np.array([-np.sin(a), np.cos(a)]))

        return f

    for deg, unknown in ((3.0, True), (12.0, False)):
        t, j = sb.render(carried(deg), 3.5, 30)
        segs = [s for s in det.classifier.classify(t, j)["segments"] if s["parts"] == _core.PART_RIGHT_ARM]
        assert len(segs) == 2 and all((s["label"] == -1) == unknown for s in segs), (deg, segs)


@pytest.mark.parametrize("seed", [2, 3])
def test_a_slow_bow_opens_as_early_under_noise(seed):
    # The head drops over 2 s after 4 s of standing with 10 px jitter (the
    # gate's noise floor well above the trunk gate). The slow-bow opening
    # (the head's height over 1 s) scales the floor to its span, so the bow
    # opens a movement when it does without noise, not only once the head
    # moves fast enough to pass the floor.
    b = sb.bow(start=4.0, down_s=2.0, hold_s=0.5, up_s=2.0)

    def opened(jitter):
        t, j = sb.render(b, 10, 30, jitter_px=jitter, seed=seed)
        s = GestureDetector()._stream(0)
        for k in range(len(t)):
            s.feed(float(t[k]), j[k])
            if s.recording:
                return t[k]
        return None

    clean, noisy = opened(0.0), opened(10.0)
    assert clean is not None and noisy is not None and abs(noisy - clean) <= 0.15, (clean, noisy)


def test_a_reset_stream_starts_afresh(det):
    # The filter, the noise estimate and the movement state all restart: the
    # same recording fed again after reset() (its clock back at 0) gives the
    # same events as a new stream.
    t, j = _still_image_seen_by_a_camera(8.0, 7, seconds=10.0)
    wave = sb.wave_right(start=1.0, swings=6)
    tw, jw = sb.render(wave, 10, 30, jitter_px=3.0, seed=4)
    t, j = np.r_[t, tw + 10.0 + 1 / 30], np.r_[j, jw]
    fresh = _core.GestureStream(det.classifier)
    first = fresh.feed_many(t, j) + fresh.flush()
    fresh.reset()
    again = fresh.feed_many(t, j) + fresh.flush()
    assert [r["model"] for r in first] == [det.names.index("wave_right")]
    assert again == first
