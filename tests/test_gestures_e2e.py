"""End to end on the real thesis recordings (potential-intent gate open).

Every recording yields exactly one gesture per repetition with the right
label, on the recording and on its mirror image. hi_r4's one swing happens
during the raise, so its label sequence is a handshake's; the hand-height rule
(GestureConfig.wave_hand_above_shoulder_bw) makes it the wave it is.
"""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import read_thesis_recording
from hri_intent.gestures import GestureConfig, GestureDetector
from hri_intent.training.segment_annotation import mirror_joints

WAVES = [f"hi_rigth_gesture/hi_r{i}.csv" for i in range(1, 6)]
HANDSHAKES = [f"handshake_rigth_gesture/handshake_r{i}.csv" for i in range(1, 5)]
BOW = "bow_gesture/bow.csv"


def detect(t, joints, settings=None):
    return GestureDetector(settings=settings).feed_recording(t, joints)


@pytest.fixture(scope="module")
def runs(thesis_dir):
    out = {}
    for rel in [*WAVES, *HANDSHAKES, BOW]:
        rec = read_thesis_recording(thesis_dir / rel)
        out[rel] = {
            "rec": rec,
            "right": detect(rec.time_s, rec.joints),
            "mirror": detect(rec.time_s, mirror_joints(rec.joints)),
        }
    return out


@pytest.mark.parametrize("rel", HANDSHAKES)
def test_handshakes_right_and_mirrored_left(runs, rel):
    r = runs[rel]
    assert [e.label for e in r["right"]] == ["handshake_right"]
    assert [e.label for e in r["mirror"]] == ["handshake_left"]


def test_bow_recording_holds_its_bows(runs):
    # "about thirty": the head's height over the shoulders drops and comes
    # back 27 times (a slow one at 13-16 s, a shallow one at 57-61 s); the
    # unfiltered detector split four of them into two events each.
    for side in ("right", "mirror"):
        events = runs[BOW][side]
        assert {e.label for e in events} == {"bow"}
        assert 26 <= len(events) <= 28
        starts = np.array([e.start_s for e in events])
        assert np.all(np.diff(starts) > 2.0)  # one event per bow, not fragments


@pytest.mark.parametrize("rel", WAVES)
def test_waves_right_and_mirrored_left(runs, rel):
    assert [e.label for e in runs[rel]["right"]] == ["wave_right"]
    assert [e.label for e in runs[rel]["mirror"]] == ["wave_left"]


def test_hand_height_rule_is_what_fixes_the_fast_wave(runs):
    # At 30 FPS hi_r4's swing falls inside the raise: its labels are a
    # handshake's, and only the hand rising above the shoulder tells the wave.
    rec = runs[WAVES[3]]["rec"]
    t, j = resample(rec.time_s, rec.joints, 30)
    on, off = detect(t, j), detect(t, j, GestureConfig(wave_hand_above_shoulder_bw=float("inf")))
    assert [e.label for e in off] == ["handshake_right"]
    assert [(e.label, e.rule) for e in on] == [("wave_right", "hand_above_shoulder")]
    assert on[0].score == pytest.approx(off[0].score)  # the score stays the bank's evidence
    # the rule never makes a real handshake a wave (their hands stay below the shoulder)
    for rel in HANDSHAKES:
        assert all(e.rule != "hand_above_shoulder" for e in runs[rel]["right"] + runs[rel]["mirror"])


def test_held_out_recordings(thesis_dir, tables):
    # The default segment classifier is trained on segments of these very
    # recordings; refit it without each wave / handshake recording (and its
    # mirror) and detect on the held-out one.
    import copy
    import json

    from sklearn.neighbors import KNeighborsClassifier

    from hri_intent.bundle import default_bundle_path
    from hri_intent.training.export import classifier_to_json

    raw = json.loads(default_bundle_path().read_text())
    chosen = raw["models"]["gestures"]["segment_classifier_geometric"]["chosen"]
    assert chosen["model"] == "knn"
    src = np.array([str(s).replace(" (mirrored)", "") for s in tables["segment_geometric_source"]])
    X, y = tables["segment_geometric_angles_deg"], tables["segment_geometric_label"]
    wrong = []
    for rel in [*WAVES, *HANDSHAKES]:
        keep = src != rel
        assert (~keep).sum() >= 2
        b = copy.deepcopy(raw)
        b["models"]["gestures"]["segment_classifier_geometric"]["classifier"] = classifier_to_json(
            KNeighborsClassifier(chosen["k"]).fit(X[keep], y[keep])
        )
        from hri_intent.bundle import validate_bundle

        det = GestureDetector(validate_bundle(b))
        rec = read_thesis_recording(thesis_dir / rel)
        kind = "wave" if "hi_r" in rel else "handshake"
        got = (
            [e.label for e in det.feed_recording(rec.time_s, rec.joints, person=0)],
            [e.label for e in det.feed_recording(rec.time_s, mirror_joints(rec.joints), person=1)],
        )
        if got != ([f"{kind}_right"], [f"{kind}_left"]):
            wrong.append((rel, got))
    assert not wrong


def test_waves_never_the_other_arm(runs):
    # never the other arm's gesture
    for rel in WAVES:
        assert not any(e.label.endswith("_left") for e in runs[rel]["right"])
        assert not any(e.label.endswith("_right") for e in runs[rel]["mirror"])


def test_label_precision_over_all_recordings(runs):
    expected = {
        **{rel: ("wave_right", "wave_left") for rel in WAVES},
        **{rel: ("handshake_right", "handshake_left") for rel in HANDSHAKES},
        BOW: ("bow", "bow"),
    }
    right = total = 0
    for rel, (exp_r, exp_m) in expected.items():
        for side, exp in (("right", exp_r), ("mirror", exp_m)):
            for e in runs[rel][side]:
                total += 1
                right += e.label == exp
    assert right / total > 0.95, f"{right}/{total}"


@pytest.mark.parametrize("rel", [*WAVES, *HANDSHAKES, BOW])
def test_twice_the_image_size_gives_the_same_gestures(runs, rel):
    rec = runs[rel]["rec"]
    j = rec.joints.copy()
    j[..., :2] *= 2
    scaled = detect(rec.time_s, j)
    assert [(e.label, e.start_s, e.end_s) for e in scaled] == [
        (e.label, e.start_s, e.end_s) for e in runs[rel]["right"]
    ]


def resample(t, joints, fps):
    tn = np.arange(t[0], t[-1] + 1e-9, 1 / fps)
    present = ~((joints[..., 0] == 0) & (joints[..., 1] == 0))
    idx = np.clip(np.searchsorted(t, tn, side="right") - 1, 0, len(t) - 2)
    w = ((tn - t[idx]) / (t[idx + 1] - t[idx]))[:, None]
    out = np.zeros((len(tn), 25, 3))
    for j in range(25):
        ok = present[idx, j] & present[idx + 1, j]
        v = (1 - w) * joints[idx, j] + w * joints[idx + 1, j]
        out[ok, j] = v[ok]
    return tn, out


def test_thirty_fps_gives_the_same_gestures(runs):
    for rel in [*HANDSHAKES, *WAVES]:
        rec = runs[rel]["rec"]
        t, j = resample(rec.time_s, rec.joints, 30)
        assert [e.label for e in detect(t, j)] == [e.label for e in runs[rel]["right"]], rel
    rec = runs[BOW]["rec"]
    t, j = resample(rec.time_s, rec.joints, 30)
    bows = detect(t, j)
    assert {e.label for e in bows} == {"bow"} and abs(len(bows) - len(runs[BOW]["right"])) <= 1


def test_thesis_mode_runs_on_the_recordings(runs):
    rec = runs[BOW]["rec"]
    events = detect(rec.time_s, rec.joints, GestureConfig.thesis())
    assert all(
        e.label in {"bow", "handshake_right", "handshake_left", "wave_right", "wave_left", "pray"} for e in events
    )


def test_splitting_a_movement_recovers_bows_merged_by_a_long_stillness_rule(runs):
    # With a 4 s stillness rule bows done in a row merge into one movement
    # ("9 10 9 10"); the optional split over the HMM bank separates them.
    rec = runs[BOW]["rec"]
    merged = detect(rec.time_s, rec.joints, GestureConfig(still_end_s=4.0))
    split = detect(rec.time_s, rec.joints, GestureConfig(still_end_s=4.0, split_penalty=6.0))
    assert {e.label for e in merged} == {e.label for e in split} == {"bow"}
    assert len(merged) < 20 and len(split) > 25
    assert all(a.start_s < b.start_s for a, b in zip(split, split[1:]))
