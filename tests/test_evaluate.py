"""hri-intent evaluate: perturbations, repetition finder, matching, leave-one-recording-out folds, CLI."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

from hri_intent import read_thesis_recording
from hri_intent.body25 import present
from hri_intent.cli import main
from hri_intent.evaluation import perturb, synth
from hri_intent.evaluation.folds import BLOCKS, FoldTrainer, _block_segments
from hri_intent.evaluation.gestures import evaluate_recordings
from hri_intent.evaluation.labels import load_labelled
from hri_intent.evaluation.matching import Event, match_events, score_matches
from hri_intent.evaluation.repetitions import locate_repetitions
from hri_intent.evaluation.synthetic_sets import (
    synthetic_held_out,
    synthetic_long_waves,
    synthetic_negatives,
    synthetic_recordings,
)
from hri_intent.evaluation.tables import summarise_gestures
from hri_intent.training.segment_annotation import mirror_joints

WAVE, HANDSHAKE, BOW = "hi_rigth_gesture/hi_r1.csv", "handshake_rigth_gesture/handshake_r1.csv", "bow_gesture/bow.csv"


# ------------------------------------------------------------------ perturbations


def test_perturbation_specs():
    p = perturb.parse_perturbation("fps=30,jitter=3,missing=0.1,mirror,crop=hips")
    assert (p.fps, p.jitter_px, p.missing, p.mirror, p.crop_hips) == (30.0, 3.0, 0.1, True, True)
    assert p.name == "fps=30,jitter=3,missing=0.1,mirror,crop=hips"
    assert perturb.parse_perturbation("none").name == "none"
    for bad, msg in (
        ("jitter=-1", "bad perturbation"),
        ("missing=2", "bad perturbation"),
        ("fps=0", "bad perturbation"),
        ("blur=3", "unknown perturbation"),
        ("crop=knees", "unknown perturbation"),
        ("fps=x", "bad perturbation"),
    ):
        with pytest.raises(ValueError, match=msg):
            perturb.parse_perturbation(bad)


def test_resampling_against_scipy(thesis_dir):
    from scipy.interpolate import interp1d

    rec = read_thesis_recording(thesis_dir / WAVE)
    t, j = perturb.resample(rec.time_s, rec.joints, 30.0)
    assert np.allclose(np.diff(t), 1 / 30)
    ok = present(rec.joints)
    for k in (0, 1, 4):
        both = present(j)[:, k]
        ref = interp1d(rec.time_s, rec.joints[:, k, :2], axis=0)(t[both])
        np.testing.assert_allclose(j[both, k, :2], ref, atol=1e-9)
    # a new frame next to a missing original entry is missing, never a blend with (0, 0)
    gap = np.where(~ok[:, 4])[0]
    assert len(gap)
    near = np.abs(t[:, None] - rec.time_s[gap][None, :]).min(axis=1) < 0.1 - 1e-9
    assert not present(j)[near, 4].any()


def test_mirror_crop_drop_jitter(thesis_dir):
    j = read_thesis_recording(thesis_dir / BOW).joints
    np.testing.assert_array_equal(perturb.mirror(perturb.mirror(j)), j)
    # the annotation's mirror, written independently but for the left/right pairs (body25.LEFT_RIGHT)
    np.testing.assert_array_equal(perturb.mirror(j), mirror_joints(j))
    c = perturb.crop_hips(j)
    ok = present(j)
    neck = np.median(j[ok[:, 1], 1, 1])
    sw = np.median(np.hypot(*(j[ok[:, 2] & ok[:, 5], 2, :2] - j[ok[:, 2] & ok[:, 5], 5, :2]).T))
    below = ok & (j[..., 1] > neck + 0.9 * sw)
    assert below[:, 8].mean() > 0.95  # the mid-hip is below the line (bow.csv: 242 px under the neck, 175 px shoulders)
    np.testing.assert_array_equal(present(c), ok & ~below)
    rng = np.random.default_rng(0)
    d = perturb.drop_joints(j, 0.1, rng)
    lost = ok & ~present(d)
    assert lost.sum() / ok.sum() == pytest.approx(0.1, abs=0.01)
    n = perturb.jitter(j, 2.0, rng)
    diff = (n - j)[ok][:, :2]
    assert diff.std() == pytest.approx(2.0, rel=0.03)
    assert np.array_equal(present(n), ok)
    assert np.array_equal(n[..., 2], j[..., 2])  # confidences untouched


# ------------------------------------------------------------------ repetitions and matching


def test_repetitions_located_on_the_thesis_recordings(thesis_dir):
    for rel in (
        "hi_rigth_gesture/hi_r2.csv",
        "hi_rigth_gesture/hi_r4.csv",
        HANDSHAKE,
        "handshake_rigth_gesture/handshake_r3.csv",
    ):
        rec = read_thesis_recording(thesis_dir / rel)
        label = "wave_right" if "hi_r" in rel else "handshake_right"
        reps = locate_repetitions(rec.time_s, rec.joints, label)
        assert len(reps) == 1, rel
        assert 1.0 < reps[0].start_s and reps[0].end_s - reps[0].start_s > 2.0
        assert reps[0].start_s <= reps[0].recognisable_s <= reps[0].end_s
    rec = read_thesis_recording(thesis_dir / BOW)
    reps = locate_repetitions(rec.time_s, rec.joints, "bow")
    # 27 bows, counted by eye on the nose trajectory (repetitions.png of the README's command)
    assert len(reps) == 27
    dur = np.array([r.end_s - r.start_s for r in reps])
    assert dur.min() > 1.5 and dur.max() < 4.0
    assert np.all(np.diff([r.start_s for r in reps]) > 4.0)


@pytest.mark.parametrize("label", synth.GESTURES)
def test_repetitions_located_on_synthetic_gestures_match_the_script(label):
    seq = synth.gesture(label, 4, capture=synth.Capture(jitter_px=2.0, missing=0.05, seed=7))
    found = locate_repetitions(seq.time_s, seq.joints, label)
    assert len(found) == len(seq.repetitions)
    for f, r in zip(found, seq.repetitions):
        # the finder starts where the departure passes 0.12 shoulder widths,
        # a few tenths of a second into a minimum-jerk move
        assert 0 <= f.start_s - r.start_s < 0.6 and abs(f.end_s - r.end_s) < 0.6, (f, r)
        assert abs(f.recognisable_s - r.recognisable_s) < 0.3, (f, r)


def test_matching_worked_example():
    reps = [
        synth.Repetition("bow", 0.0, 2.0, 1.0),
        synth.Repetition("bow", 3.0, 5.0, 4.0),
        synth.Repetition("bow", 8.0, 9.0, 8.5),
    ]
    events = [
        Event("bow", 0.5, 1.5, 2.5, 1.0),
        Event("wave_right", 1.8, 3.5, 4.0, 1.0),
        Event("bow", 3.6, 4.9, 5.5, 1.0),
        Event("bow", 6.0, 7.0, 7.5, 1.0),
    ]
    pairs = match_events(reps, events)
    # event 1 overlaps rep 0 by 0.2 s and rep 1 by 0.5 s, but rep 1's best is event 2 (1.3 s): event 1 stays unmatched
    assert sorted(pairs, key=str) == sorted([(0, 0), (1, 2), (2, None), (None, 1), (None, 3)], key=str)
    s = summarise_gestures([{"matches": score_matches(reps, events)}])
    bow = s["per_gesture"]["bow"]
    assert (bow["repetitions"], bow["events"], bow["right"]) == (3, 3, 2)
    assert bow["recall"] == pytest.approx(2 / 3) and bow["precision"] == pytest.approx(2 / 3)
    assert s["per_gesture"]["wave_right"]["precision"] == 0.0
    assert bow["latency_end_s_median"] == pytest.approx(0.5)  # 2.5 - 2.0 and 5.5 - 5.0
    assert bow["latency_recognisable_s_median"] == pytest.approx(1.5)
    c = s["confusion"]
    assert c["counts"][c["rows"].index("none")][c["columns"].index("wave_right")] == 1
    assert c["counts"][c["rows"].index("bow")][c["columns"].index("missed")] == 1


# ------------------------------------------------------------------ leave-one-recording-out


@pytest.fixture(scope="module")
def trainer():
    from hri_intent.bundle import default_bundle_path
    from hri_intent.io.feature_tables import bundled_feature_tables_path, load_feature_tables

    return FoldTrainer(
        json.loads(default_bundle_path().read_text()), load_feature_tables(bundled_feature_tables_path())
    )


def _rows(gestures):
    c = gestures["segment_classifier_geometric"]["classifier"]
    return np.asarray(c["X"]), np.asarray(c["labels"])


def test_a_held_out_recording_is_not_in_its_classifier(thesis_dir, trainer):
    (rec,) = load_labelled([thesis_dir / WAVE])
    (fold,) = trainer.folds(rec, loro=True)
    X_all, _ = _rows(trainer.g)
    X, _ = _rows(fold.gestures)
    own = trainer.X[trainer.src == rec.key]
    assert len(own) >= 2 and len(own) % 2 == 0  # hi_r1's segments and their mirror images
    assert len(X) == len(X_all) - len(own)
    # every segment of the held-out recording has an exact twin in the shipped
    # classifier (k = 1: it would be recognised from memory) and none in the fold's
    dist = lambda A, B: np.min(np.linalg.norm(A[:, None] - B[None], axis=2), axis=1)  # noqa: E731
    assert np.all(dist(own, X_all) == 0)
    assert np.all(dist(own, X) > 0)


def test_the_bow_recording_is_held_out_in_blocks(thesis_dir, trainer):
    (rec,) = load_labelled([thesis_dir / BOW])
    folds = trainer.folds(rec, loro=True)
    assert len(folds) == BLOCKS
    spans = [f.frames for f in folds]
    assert spans[0][0] == 0 and spans[-1][1] == len(rec.time_s)
    assert all(a[1] == b[0] for a, b in zip(spans, spans[1:]))
    others = trainer.X[trainer.src != rec.key]
    for f in folds:
        X, y = _rows(f.gestures)
        assert {9, 10} <= set(y.tolist())  # trunk segments from the other blocks
        a, b = f.frames
        held_X, _ = _block_segments(rec.time_s[a:b], rec.joints[a:b])
        assert len(X) < len(others) + (trainer.src == rec.key).sum() and len(held_X) > 10
        d = np.min(np.linalg.norm(held_X[:, None] - X[None], axis=2), axis=1)
        assert np.all(d > 0)
        # each block starts and ends in a rest: no repetition is cut
        for r in rec.repetitions:
            assert not (rec.time_s[a] < r.end_s and r.start_s < rec.time_s[b - 1]) or (
                rec.time_s[a] <= r.start_s and r.end_s <= rec.time_s[b - 1]
            )


# ------------------------------------------------------------------ end to end


def test_evaluate_cli_on_two_recordings(thesis_dir, tmp_path, capsys):
    pytest.importorskip("matplotlib")
    report, plots = tmp_path / "r.json", tmp_path / "plots"
    assert (
        main(
            [
                "evaluate",
                str(thesis_dir / WAVE),
                str(thesis_dir / HANDSHAKE),
                "--perturb",
                "none",
                "--perturb",
                "mirror",
                "--report",
                str(report),
                "--plots",
                str(plots),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "| wave_right | 1 |" in out and "leave-one-recording-out" in out
    r = json.loads(report.read_text())
    assert r["leave_one_recording_out"]
    none, mirrored = r["perturbations"]["none"]["per_gesture"], r["perturbations"]["mirror"]["per_gesture"]
    for g in ("wave_right", "handshake_right"):
        assert (none[g]["recall"], none[g]["precision"]) == (1.0, 1.0), g
        assert mirrored[g]["repetitions"] == 0
    for g in ("wave_left", "handshake_left"):
        assert (mirrored[g]["recall"], mirrored[g]["precision"]) == (1.0, 1.0), g
    assert [f["tested"] for f in r["perturbations"]["none"]["folds"]] == [WAVE, HANDSHAKE]
    assert [f["held_out"] for f in r["perturbations"]["none"]["folds"]] == [
        f"{WAVE} and its mirror image",
        f"{HANDSHAKE} and its mirror image",
    ]
    for name in ("repetitions.png", "confusion_none.png", "timeline_mirror.png"):
        assert (plots / name).read_bytes()[:4] == b"\x89PNG"


def test_annotation_file(thesis_dir, tmp_path, capsys):
    ann = tmp_path / "ann.json"
    ann.write_text(
        json.dumps(
            {
                "recordings": [
                    {"path": str(thesis_dir / HANDSHAKE), "label": "handshake_right", "repetitions": [[3.0, 6.3, 3.5]]}
                ]
            }
        )
    )
    report = tmp_path / "r.json"
    assert main(["evaluate", "--annotations", str(ann), "--report", str(report)]) == 0
    r = json.loads(report.read_text())
    assert r["recordings"][0]["repetitions"] == [[3.0, 6.3]] and not r["recordings"][0]["repetitions_located"]
    m = r["perturbations"]["none"]["per_gesture"]["handshake_right"]
    assert m["recall"] == 1.0
    assert m["latency_recognisable_s_median"] - m["latency_end_s_median"] == pytest.approx(6.3 - 3.5)
    ann.write_text(
        json.dumps(
            {
                "recordings": [
                    {"path": str(thesis_dir / HANDSHAKE), "label": "handshake_right", "repetitions": [[3.0, 6.3, 7.0]]}
                ]
            }
        )
    )
    assert main(["evaluate", "--annotations", str(ann)]) == 2
    assert "recognisable_s between them" in capsys.readouterr().err
    ann.write_text(json.dumps({"recordings": [{"path": "x.csv", "label": "salute"}]}))
    assert main(["evaluate", "--annotations", str(ann)]) == 2
    assert "label 'salute'" in capsys.readouterr().err


def test_detector_settings_from_a_configuration_file(thesis_dir, tmp_path, capsys):
    cfg, report = tmp_path / "c.toml", tmp_path / "r.json"
    cfg.write_text("[gestures]\nstill_end_s = 2.0\n")
    assert main(["evaluate", str(thesis_dir / HANDSHAKE), "--config", str(cfg), "--report", str(report)]) == 0
    r = json.loads(report.read_text())
    assert r["settings"]["still_end_s"] == 2.0 and r["mode"] == "default" and r["leave_one_recording_out"]
    assert main(["evaluate", str(thesis_dir / HANDSHAKE), "--config", str(cfg), "--thesis"]) == 2
    assert "give one" in capsys.readouterr().err
    cfg.write_text("[gestures]\nstill_end = 2.0\n")
    assert main(["evaluate", str(thesis_dir / HANDSHAKE), "--config", str(cfg)]) == 2
    err = capsys.readouterr().err
    assert "unknown keys in [gestures]" in err and len(err.strip().splitlines()) == 1
    assert main(["evaluate", str(thesis_dir / HANDSHAKE), "--thesis", "--report", str(report)]) == 0
    r = json.loads(report.read_text())
    assert (
        r["mode"] == "thesis"
        and not r["leave_one_recording_out"]
        and r["settings"]["wave_hand_above_shoulder_bw"] == "inf"
    )


def test_bad_input_is_one_line(thesis_dir, tmp_path, capsys, monkeypatch):
    for argv, msg in (
        (["evaluate"], "give recordings"),
        (["evaluate", str(tmp_path / "nope")], "no such file"),
        (["evaluate", str(thesis_dir / WAVE), "--perturb", "blur=2"], "unknown perturbation"),
        (["evaluate", str(tmp_path)], "no labelled recordings"),
        (["evaluate", str(thesis_dir / WAVE), "--model", str(tmp_path / "none.json")], "model bundle not found"),
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert msg in err and len(err.strip().splitlines()) == 1, err
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # as if the plots extra were not installed
    assert main(["evaluate", str(thesis_dir / WAVE), "--plots", str(tmp_path / "p")]) == 2
    err = capsys.readouterr().err
    assert "hri_intent[plots]" in err and len(err.strip().splitlines()) == 1


def test_synthetic_scenes():
    neg = synthetic_negatives(("stand", "turn"), minutes=0.5, jitter_px=0.0, seeds=(0,))
    for _name, r in neg.items():
        assert r["minutes"] == pytest.approx(0.5, abs=0.01)
        assert r["per_minute"] == pytest.approx(r["false_gestures"] / r["minutes"])
    assert neg["stand"]["false_gestures"] == 0  # a noise-free still person never gestures
    held = synthetic_held_out(("bow",), repetitions=3, jitter_px=0.0, crop_hips=False, seeds=(0,))
    assert held["per_gesture"]["bow"]["repetitions"] == 3
    long = synthetic_long_waves(repetitions=1, cycles=3, jitter_px=0.0, seeds=(0,))
    assert long["per_gesture"]["wave_right"]["repetitions"] == long["per_gesture"]["wave_left"]["repetitions"] == 1
    recs = synthetic_recordings(("wave_left", "bow"), repetitions=2, seeds=(0,))
    r = evaluate_recordings(recs, [perturb.parse_perturbation("mirror")])
    assert [f["held_out"] for f in r["perturbations"]["mirror"]["folds"]] == ["nothing (not in the training set)"] * 2
    per = r["perturbations"]["mirror"]["per_gesture"]
    assert (
        per["wave_right"]["repetitions"] == 2
        and per["bow"]["repetitions"] == 2
        and per["wave_left"]["repetitions"] == 0
    )
