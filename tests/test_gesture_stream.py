"""The gesture pipeline's mechanics: streaming, bounds, bad input, the HMM bank."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import read_thesis_recording
from hri_intent.gestures import GestureConfig, GestureDetector

from .test_segment_angles import body


@pytest.fixture(scope="module")
def det():
    return GestureDetector()


def still(n, t0=0.0, dt=0.1):
    return np.arange(n) * dt + t0, np.stack([body()] * n)


def test_canonical_label_sequences_pick_their_gesture(det):
    assert det.classify_labels([1]) == "handshake_right"
    assert det.classify_labels([2, 0]) == "handshake_left"
    assert det.classify_labels([1, 4, 5, 4, 0]) == "wave_right"
    assert det.classify_labels([2, 6, 7, 6, 0, 0]) == "wave_left"
    assert det.classify_labels([9, 10]) == "bow"
    assert det.classify_labels([8, 0]) == "pray"
    assert det.classify_labels([0, 0]) is None  # the no-gesture model wins
    assert det.classify_labels([]) is None


def test_a_still_person_gives_nothing(det):
    t, j = still(200)
    assert det.feed_recording(t, j, person=7) == []


def test_bad_frames_are_skipped_not_fatal(det):
    t, j = still(60)
    j[10] = np.nan  # NaN coordinates: joints count as missing
    j[20] = 0  # no person detected in the frame
    t[30] = t[29]  # repeated timestamp
    t[40] = t[10]  # backwards
    stream = det._stream(99)
    out = det.feed_recording(t, j, person=99)
    assert out == []
    assert stream.skipped_frames == 2


def test_memory_is_bounded_for_endless_movement():
    d = GestureDetector(settings=GestureConfig(max_gesture_s=3.0, max_frames=64))
    n = 2000
    t = np.arange(n) * 0.1
    j = np.stack([body(r_wrist=(270 + 60 * np.sin(k), 330 - 80 * abs(np.cos(k)))) for k in range(n)])
    d.feed_recording(t, j)  # cut every 3 s at 10 FPS: at most ~31 frames
    assert 0 < d._stream(0).peak_buffered_frames <= 32


def test_shape_errors(det):
    with pytest.raises(ValueError, match="25, 3"):
        det.feed(0, 0.0, np.zeros((18, 3)))
    with pytest.raises(ValueError, match="matching t"):
        det.feed_recording(np.zeros(3), np.zeros((4, 25, 3)))


def test_bow_recording_yields_only_bows(det, thesis_dir):
    r = read_thesis_recording(thesis_dir / "bow_gesture" / "bow.csv")
    events = GestureDetector().feed_recording(r.time_s, r.joints)
    assert events, "no gesture found in the bow recording"
    assert {e.label for e in events} == {"bow"}
    assert all(e.start_s < e.end_s for e in events)
