"""Model bundles: round trip, validation, no code at load."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest

from hri_intent import BundleError, PotentialIntentDetector, load_bundle, save_bundle
from hri_intent.bundle import default_bundle_path, validate_bundle


@pytest.fixture(scope="module")
def raw():
    return json.loads(default_bundle_path().read_text())


def test_shipped_bundle_loads_and_is_versioned(raw):
    b = load_bundle()
    assert raw["format"] == "hri_intent-bundle" and raw["version"] == 1
    assert set(b["head_pose"]) == {"thesis_euler", "face_direction"}
    assert set(b["posture"]) == {"shoulder_width_px", "shoulder_width_ratio"}
    assert b["gaze_threshold_m"] == pytest.approx(0.37) and b["intent_threshold"] == pytest.approx(0.45)
    assert "fusion" in raw["config"]
    assert b["raw"] == raw and b["raw"] is b["raw"]  # the file's JSON as Python objects, made once when asked for


def test_round_trip_is_exact(raw, tmp_path):
    p = tmp_path / "b.json"
    save_bundle(raw, p)
    assert json.loads(p.read_text())["models"] == raw["models"]
    a = PotentialIntentDetector(p)
    b = PotentialIntentDetector()
    X = np.random.default_rng(0).uniform(-3, 3, (50, 3))
    d = np.linspace(0, 1, 50)
    w = np.linspace(0, 2, 50)
    np.testing.assert_array_equal(a.score_features(X, d, w)["fused"], b.score_features(X, d, w)["fused"])


def mutate(raw, path, value):
    bad = copy.deepcopy(raw)
    node = bad
    for key in path[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return bad


CASES = [
    (("version",), 2, "version"),
    (("version",), KeyError, "version"),
    (("format",), "pickle", "format"),
    (("models",), KeyError, "models"),
    (("models", "gaze", "threshold_m"), 1.5, "threshold_m"),
    (("models", "gaze", "threshold_m"), "0.37", "threshold_m"),
    (("models", "intent"), KeyError, "intent"),
    (("models", "head_pose", "thesis_euler", "classifier", "type"), "mlp", "type"),
    (("models", "head_pose", "thesis_euler", "classifier", "gamma"), -1.0, "gamma"),
    (("models", "head_pose", "thesis_euler", "classifier", "intercept"), [float("nan")], "intercept"),
    (("models", "head_pose", "thesis_euler", "classifier", "n_support"), [1, 1], "n_support"),
    (("models", "head_pose", "thesis_euler", "classifier", "support_vectors"), [[0.0, 1.0]], "dual_coef|support"),
    (("models", "posture", "shoulder_width_px", "classifier", "k"), 0, "k: expected an integer in 1..64|k must be"),
    (("models", "posture", "shoulder_width_px", "classifier", "labels"), [0, 1], "labels"),
    (("models", "posture", "shoulder_width_px", "classifier", "X"), [[1.0, 2.0]], "X|labels|features"),
]


@pytest.mark.parametrize(("path", "value", "match"), CASES)
def test_bad_bundles_are_rejected_clearly(raw, tmp_path, path, value, match):
    bad = mutate(raw, path, value)
    with pytest.raises(BundleError, match=match):
        validate_bundle(bad)
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(bad))
    with pytest.raises(BundleError, match=str(p.name)):
        load_bundle(p)


def test_unreadable_files(tmp_path):
    with pytest.raises(BundleError, match="not found"):
        load_bundle(tmp_path / "nope.json")
    p = tmp_path / "trunc.json"
    p.write_text(default_bundle_path().read_text()[:1000])
    with pytest.raises(BundleError, match="not valid JSON"):
        load_bundle(p)
    p.write_bytes(b"\x80\x04\x95pickle")  # a pickle is not JSON: never unpickled
    with pytest.raises(BundleError, match="not valid JSON"):
        load_bundle(p)


def test_detector_rejects_a_bundle_without_the_configured_model(raw):
    from hri_intent import IntentConfig

    only = mutate(raw, ("models", "head_pose", "face_direction"), KeyError)
    b = validate_bundle(only)
    with pytest.raises(BundleError, match="face_direction"):
        PotentialIntentDetector(b, IntentConfig())
    PotentialIntentDetector(b, IntentConfig.thesis())  # the thesis mode still works


def test_no_pickle_in_the_package():
    import pathlib

    import hri_intent

    src = pathlib.Path(hri_intent.__file__).parent
    for f in src.rglob("*.py"):
        text = f.read_text()
        assert "import pickle" not in text and "allow_pickle=True" not in text, f


@pytest.mark.parametrize(
    ("path", "value", "match"),
    [
        (("models", "gestures", "hmm", "bow", "transmat"), [[1.0]], "transmat|rows"),
        (("models", "gestures", "hmm", "bow", "startprob"), [0.5] * 11, "sums to"),
        (("models", "gestures", "hmm", "pray"), KeyError, "pray"),
        (("models", "gestures", "hmm", "none", "type"), "gaussian", "categorical_hmm"),
        (("models", "gestures", "segment_classifier", "classifier", "X"), [[1.0, 2.0]], "labels|features"),
        # found by fuzz/fuzz_bundle.py: these raised TypeError (a huge integer; a non-string name)
        (("models", "gestures", "segment_classifier", "classifier", "labels"), [2**40] * 3, "32-bit"),
        (("models", "head_pose", "thesis_euler", "classifier", "n_support"), [418, 2**63], "32-bit"),
        (("models", "head_pose", "thesis_euler", "classifier", "intercept"), [[]], "flat list"),
        (("models", "gestures", "no_gesture"), [1], "no_gesture"),
        (("models", "gestures", "no_gesture"), "bow", "no_gesture"),
        (("models", "gestures", "labels"), ["bow", "bow"], "distinct"),
        (("models", "gestures", "labels"), ["salute"], "distinct gesture names"),
    ],
)
def test_bad_gesture_sections(raw, path, value, match):
    with pytest.raises(BundleError, match=match):
        validate_bundle(mutate(raw, path, value))
