from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from hri_intent import (
    ConfigError,
    EngagementConfig,
    IntentConfig,
    SystemConfig,
    VisionConfig,
    _core,
    load_config,
    load_system_config,
)
from hri_intent.cli import main
from hri_intent.cli.run import system_config_from_args
from hri_intent.config_reference import reference_table
from hri_intent.gestures import GestureConfig

ROOT = Path(__file__).resolve().parents[1]


def test_defaults_and_thesis_mode():
    d = IntentConfig()
    assert (d.fusion.w_gaze, d.fusion.w_posture, d.fusion.w_head) == (0.47, 0.38, 0.15)
    assert d.head_pose.representation == "face_direction" and d.posture.feature == "shoulder_width_ratio"
    t = IntentConfig.thesis()
    assert t.head_pose.representation == "thesis_euler" and t.head_pose.alignment == "published"
    assert t.posture.feature == "shoulder_width_px" and t.gaze.use_eye_gaze is False


def test_load_toml(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text(
        '[intent]\nmode = "thesis"\n[intent.fusion]\nthreshold = 0.5\nmissing = "zero"\n'
        "[intent.gaze]\neye_max_distance_m = 0.8\n"
    )
    c = load_config(f)
    assert c.mode == "thesis" and c.head_pose.representation == "thesis_euler"
    assert c.fusion.threshold == 0.5 and c.fusion.missing == "zero" and c.gaze.eye_max_distance_m == 0.8
    assert IntentConfig.from_dict(c.to_dict()) == c


def test_old_intent_layout_still_reads_with_a_deprecation_warning(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text('mode = "thesis"\n[fusion]\nthreshold = 0.5\nmissing = "zero"\n[gaze]\neye_max_distance_m = 0.8\n')
    with pytest.deprecated_call(match=r"under \[intent\]"):
        c = load_config(f)
    assert c.mode == "thesis" and c.fusion.threshold == 0.5 and c.gaze.eye_max_distance_m == 0.8


def test_every_section(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text(
        '[intent]\nmode = "default"\n[engagement]\nengage_after_s = 0.8\n[gestures]\nstill_end_s = 1.5\n'
        '[behaviour]\ntouch_timeout_s = 4.0\ngreeting = "Hello"\n[system]\ngate = "open"\nmax_skeletons = 4\n'
        "[vision]\nmax_faces = 3\nfov_deg = 70.0\n"
    )
    c = load_system_config(f)
    assert c.engagement.engage_after_s == 0.8 and c.gestures.still_end_s == 1.5
    assert c.behaviour.touch_timeout_s == 4.0 and c.behaviour.greeting == "Hello"
    assert c.gate == "open" and c.max_skeletons == 4 and c.vision == VisionConfig(max_faces=3, fov_deg=70.0)
    assert c.engagement.disengage_after_s == EngagementConfig().disengage_after_s  # missing keys keep the defaults


@pytest.mark.parametrize(
    ("section", "old", "new", "value"),
    [("system", "max_people", "max_skeletons", 5), ("vision", "max_people", "max_faces", 3)],
)
def test_renamed_keys_keep_working_with_a_deprecation_warning(tmp_path, section, old, new, value):
    f = tmp_path / "c.toml"
    f.write_text(f"[{section}]\n{old} = {value}\n")
    with pytest.deprecated_call(match=f"{old} is deprecated: use {new}"):
        c = load_system_config(f)
    assert getattr(c if section == "system" else c.vision, new) == value


def test_renamed_field_and_flag_keep_working_with_a_deprecation_warning():
    with pytest.deprecated_call(match="max_skeletons"):
        c = SystemConfig(max_people=3)
    assert c.max_skeletons == 3
    import argparse

    from hri_intent.cli import run

    p = argparse.ArgumentParser()
    run._add_run_arguments(p)
    with pytest.deprecated_call(match="--max-faces"):
        args = p.parse_args(["--max-people", "3"])
    assert system_config_from_args(args).vision.max_faces == 3


def test_flags_override_the_file(tmp_path):
    import argparse

    from hri_intent.cli import run

    f = tmp_path / "c.toml"
    f.write_text("[engagement]\nengage_after_s = 0.8\ndisengage_after_s = 2.0\n[vision]\nworkers = 1\n")
    p = argparse.ArgumentParser()
    run._add_run_arguments(p)
    c = system_config_from_args(p.parse_args(["--config", str(f), "--engage-after", "0.3", "--gate", "open"]))
    assert c.engagement.engage_after_s == 0.3 and c.engagement.disengage_after_s == 2.0  # flag wins, file stays
    assert c.gate == "open" and c.vision.workers == 1
    assert system_config_from_args(p.parse_args([])) == SystemConfig()


def test_the_lighter_front_end_from_the_file_and_the_flags(tmp_path):
    import argparse

    from hri_intent.cli import run

    f = tmp_path / "c.toml"
    f.write_text("[vision]\nrefine_landmarks = false\npose_every = 2\n")
    light = VisionConfig(refine_landmarks=False, pose_every=2)
    assert load_system_config(f).vision == light
    # default: iris on, a body every 2nd frame
    assert VisionConfig() == VisionConfig(refine_landmarks=True, pose_every=2)
    p = argparse.ArgumentParser()
    run._add_run_arguments(p)
    assert system_config_from_args(p.parse_args(["--no-refine-landmarks", "--pose-every", "2"])).vision == light
    # a flag overrides the file's key, a flag not given keeps it
    c = system_config_from_args(p.parse_args(["--config", str(f), "--refine-landmarks", "--pose-every", "3"]))
    assert c.vision == VisionConfig(refine_landmarks=True, pose_every=3)
    c = system_config_from_args(p.parse_args(["--config", str(f)]))
    assert c.vision == light
    with pytest.raises(ConfigError, match="vision.pose_every must be an integer in 1..4, got 5"):
        system_config_from_args(p.parse_args(["--pose-every", "5"]))


def test_the_people_finding_options_from_the_file_and_the_flags(tmp_path):
    import argparse

    from hri_intent.cli import run

    f = tmp_path / "c.toml"
    f.write_text("[vision]\nface_tiles = false\npose_min_confidence = 0.5\n")
    assert load_system_config(f).vision == VisionConfig(face_tiles=False, pose_min_confidence=0.5)
    assert (VisionConfig().face_tiles, VisionConfig().pose_min_confidence) == (True, 0.3)
    with pytest.deprecated_call(match="pass the VisionConfig itself"):
        opts = VisionConfig(face_tiles=False, pose_min_confidence=0.5).front_end_options()
    assert (opts["face_tiles"], opts["pose_min_confidence"]) == (False, 0.5)
    p = argparse.ArgumentParser()
    run._add_run_arguments(p)
    assert system_config_from_args(p.parse_args(["--config", str(f), "--face-tiles"])).vision.face_tiles is True
    assert system_config_from_args(p.parse_args(["--config", str(f)])).vision.face_tiles is False
    assert system_config_from_args(p.parse_args(["--no-face-tiles"])).vision.face_tiles is False


def test_evaluate_footage_reads_every_section_of_its_config_and_flags_override(tmp_path):
    import argparse

    from hri_intent.cli import evaluate_footage
    from hri_intent.cli.run import system_config_from_args

    p = evaluate_footage.add_parser(argparse.ArgumentParser().add_subparsers())["evaluate-footage"]
    assert system_config_from_args(p.parse_args(["m.json"])) == SystemConfig()  # no file, no flag: the defaults
    f = tmp_path / "c.toml"
    f.write_text("[gestures]\nwave_min_swing_bw = 0.07\n[vision]\nmax_faces = 3\n[engagement]\nengage_after_s = 0.5\n")
    cfg = system_config_from_args(p.parse_args(["m.json", "--config", str(f)]))
    assert (cfg.gestures.wave_min_swing_bw, cfg.vision.max_faces, cfg.engagement.engage_after_s) == (0.07, 3, 0.5)
    cfg = system_config_from_args(
        p.parse_args(["m.json", "--config", str(f), "--max-faces", "2", "--engage-after", "1"])
    )
    assert (cfg.vision.max_faces, cfg.engagement.engage_after_s, cfg.gestures.wave_min_swing_bw) == (2, 1.0, 0.07)


def test_bad_light_flags_are_one_line_errors(tmp_path, capsys):
    assert main(["run", "--source", str(tmp_path / "none.csv"), "--robot", "none", "--pose-every", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert "vision.pose_every must be an integer in 1..4, got 0" in err and len(err.splitlines()) == 1
    m = tmp_path / "m.json"
    m.write_text('{"items": []}')
    assert main(["evaluate-footage", str(m), "--pose-every", "9"]) == 2
    err = capsys.readouterr().err.strip()
    assert "vision.pose_every must be an integer in 1..4, got 9" in err and len(err.splitlines()) == 1


def test_run_reads_the_file(tmp_path, capsys):
    f = tmp_path / "c.toml"
    f.write_text("[system]\ngate = 'sometimes'\n")
    assert main(["demo", "--config", str(f), "--robot", "none"]) == 2
    assert "system.gate" in capsys.readouterr().err


# A bad file or value: one ConfigError line, "file: ...", naming the section and the key (one or more bad values
# per section and [intent] sub-table).
@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[intent.fusion]\nw_gaze = -0.1\n", "w_gaze"),
        ("[intent.fusion]\nthreshold = 3\n", "threshold"),
        ("[intent.head_pose]\nrepresentation = 'quaternion'\n", "representation"),
        ("[intent.posture]\ncolour = 1\n", "unknown keys"),
        ("[nonsense]\n", "unknown sections"),
        ("[intent]\nmode = 'fast'\n", "mode"),
        ("[engagement]\nengage_after_s = -1\n", "engage_after_s"),
        ("[gestures]\nspeed = 3\n", "unknown keys in [gestures]"),
        ("[system]\nmax_skeletons = 0\n", "max_skeletons"),
        ("[system]\nfast = true\n", "[system] holds only"),
        ("[vision]\nfov_deg = 200\n", "fov_deg"),
        ("[vision]\nrefine_landmarks = 'no'\n", "vision.refine_landmarks must be true or false"),
        ("[vision]\npose_every = 0\n", "vision.pose_every must be an integer in 1..4"),
        ("[vision]\npose_every = 1.5\n", "vision.pose_every"),
        ("[vision]\npose_every = true\n", "vision.pose_every"),
        ("[vision]\neye_min_width_px = -2\n", "vision.eye_min_width_px must be a number of pixels"),
        ("[vision]\neye_min_width_px = 'wide'\n", "vision.eye_min_width_px"),
        ("[vision]\nface_min_size_px = -1\n", "vision.face_min_size_px must be a number of pixels"),
        ("[vision]\nface_min_size_px = false\n", "vision.face_min_size_px"),
        ("[vision]\nmirror_mesh = 1\n", "vision.mirror_mesh must be true or false"),
        ("[vision]\npose_min_confidence = 1.0\n", "vision.pose_min_confidence must be a number in (0, 1)"),
        ("[vision]\npose_min_confidence = true\n", "vision.pose_min_confidence"),
        ("[vision]\nface_tiles = 'yes'\n", "vision.face_tiles must be true or false"),
        ("[intent.gaze]\neye_max_distance_m = nan\n", "gaze.eye_max_distance_m"),
        ("[fusion\n", "TOML"),
        ("[intent]\nmode = 3\n", "intent.mode must be one of ('default', 'thesis'), got 3"),
        ("[intent.head_pose]\nalignment = 'sideways'\n", "intent.head_pose.alignment must be one of"),
        ("[intent.gaze]\nuse_eye_gaze = 'yes'\n", "intent.gaze.use_eye_gaze must be true or false, got 'yes'"),
        (
            "[intent.gaze]\neye_max_distance_m = -1\n",
            "intent.gaze.eye_max_distance_m must be a number of metres >= 0 or inf",
        ),
        (
            "[intent.posture]\nmin_joint_confidence = 'high'\n",
            "intent.posture.min_joint_confidence must be a number in [0, 1]",
        ),
        ("[intent.fusion]\nw_head = true\n", "intent.fusion.w_head must be a number in [0, 1000000], got True"),
        ("[intent.fusion]\nthreshold = '0.5'\n", "intent.fusion.threshold must be a number in [0, 1]"),
        (
            "[engagement]\nmax_gap_s = 'half'\n",
            "engagement.max_gap_s must be a number of seconds in (0, 1000000), got 'half'",
        ),
        ("[gestures]\nfilter_beta = -1\n", "gestures.filter_beta must be a number in [0, 1000], got -1"),
        (
            "[gestures]\nfilter_min_cutoff_hz = inf\n",
            "gestures.filter_min_cutoff_hz must be a number in (0, 1000], got inf",
        ),
        ("[gestures]\nspeed_span_s = 0\n", "gestures.speed_span_s must be a number in (0, 3600], got 0"),
        ("[gestures]\nstill_end_s = '1'\n", "gestures.still_end_s must be a number in (0, 3600], got '1'"),
        ("[gestures]\nfilter_full_confidence = 1.5\n", "gestures.filter_full_confidence must be a number in (0, 1]"),
        ("[gestures]\ngate_close_fraction = 0\n", "gestures.gate_close_fraction must be a number in (0, 1]"),
        (
            "[gestures]\nmax_gesture_s = 0.5\n",
            "gestures.max_gesture_s must be a number in (0.7, 3600] (more than still_end_s)",
        ),
        ("[gestures]\nwave_swings = 2.0\n", "gestures.wave_swings must be an integer in 1..1000, got 2.0"),
        ("[gestures]\nmax_frames = 4\n", "gestures.max_frames must be an integer in 8..16384, got 4"),
        ("[gestures]\nwindow_frames = true\n", "gestures.window_frames must be an integer in 1..1000, got True"),
        ("[gestures]\nmax_frames = 99999999999\n", "gestures.max_frames must be an integer in 8..16384"),
        (
            "[gestures]\nwindow = 'gauss'\n",
            "gestures.window must be one of ('flat', 'hanning', 'hamming', 'bartlett', 'blackman'), got 'gauss'",
        ),
        ("[gestures]\nangles = 1\n", "gestures.angles must be one of ('geometric', 'published'), got 1"),
        ("[gestures]\nthesis_compatible = 1\n", "gestures.thesis_compatible must be true or false, got 1"),
        ("[gestures]\nignore_lowering = 'no'\n", "gestures.ignore_lowering must be true or false"),
        (
            "[gestures]\nmin_loglik_per_symbol = nan\n",
            "gestures.min_loglik_per_symbol must be a number in [-1000000, 0], got nan",
        ),
        ("[gestures]\nsplit_penalty = -1\n", "gestures.split_penalty must be a number in [0, 1000000] or inf, got -1"),
        (
            "[gestures]\nwave_hand_above_shoulder_bw = nan\n",
            "gestures.wave_hand_above_shoulder_bw must be a number in [-100, 100] or inf",
        ),
        ("[gestures]\nhold_s = -0.5\n", "gestures.hold_s must be a number in [0, 3600], got -0.5"),
        ("[behaviour]\nshake_s = -1\n", "behaviour.shake_s must be a number of seconds in [0, 1000000), got -1"),
        ("[behaviour]\ngreeting = 5\n", "behaviour.greeting must be a string, got 5"),
        (
            "[system]\nperson_unseen_s = inf\n",
            "system.person_unseen_s must be a number of seconds in (0, 86400], got inf",
        ),
        ("[system]\nmax_skeletons = true\n", "system.max_skeletons must be an integer in 1..256, got True"),
        ("[system]\ngate = 1\n", "system.gate must be one of ('intent', 'open'), got 1"),
        ("[vision]\npose_every = 9\n", "vision.pose_every must be an integer in 1..4, got 9"),
        ("[vision]\nmax_faces = 9\n", "vision.max_faces must be an integer in 1..8, got 9"),
        ("[vision]\nworkers = 16\n", "vision.workers must be an integer in 1..8, got 16"),
        ("[vision]\ncamera_calib = 3\n", "vision.camera_calib must be a file name (a string) or absent, got 3"),
        ("[vision]\nfov_deg = 'wide'\n", "vision.fov_deg must be a number of degrees in (0, 180), got 'wide'"),
        ("[vision]\nbody_every = -3\n", "vision.body_every must be an integer in 0..300 frames (0: no body detector)"),
    ],
)
def test_bad_toml(tmp_path, text, message):
    f = tmp_path / "c.toml"
    f.write_text(text)
    with pytest.raises(ConfigError) as e:
        load_system_config(f)
    assert str(e.value).startswith(f"{f}: ") and message in str(e.value), str(e.value)
    assert len(str(e.value).splitlines()) == 1


def test_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_config(tmp_path / "nope.toml")


def test_python_and_core_defaults_are_one_set():
    """The core's structs have the same defaults as the Python dataclasses that fill them."""
    f, cf = IntentConfig().fusion, _core.FusionConfig()
    assert (cf.w_gaze, cf.w_posture, cf.w_head) == (f.w_gaze, f.w_posture, f.w_head)
    # the one deliberate difference: the core's struct keeps the thesis's "renormalize"; the Python API,
    # which every caller goes through, defaults to the safe rule (posture alone gives no intent)
    assert (cf.missing.name, f.missing) == ("renormalize", "face_required")
    e, ce = EngagementConfig(), _core.EngagementParams()
    assert dataclasses.astuple(e) == (ce.engage_after_s, ce.disengage_after_s, ce.max_gap_s)
    s, cp = SystemConfig(), _core.PipelineConfig()
    assert (cp.gate_open, cp.person_unseen_s, cp.max_people) == (s.gate == "open", s.person_unseen_s, s.max_skeletons)


def test_the_system_section_reaches_the_core_pipeline():
    """SystemConfig.core() is the one place max_skeletons becomes the core's max_people."""
    s = SystemConfig(gate="open", person_unseen_s=2.5, max_skeletons=5, engagement=EngagementConfig(engage_after_s=0.4))
    cp = s.core()
    assert (cp.gate_open, cp.person_unseen_s, cp.max_people, cp.engagement.engage_after_s) == (True, 2.5, 5, 0.4)


def test_the_docs_reference_table_is_generated_from_the_code():
    page = (ROOT / "docs" / "configuration.md").read_text(encoding="utf-8")
    m = re.search(r"<!-- config-reference:start -->\n(.*?)<!-- config-reference:end -->", page, re.S)
    assert m is not None
    assert m.group(1) == reference_table(), (
        "docs/configuration.md's table is stale: python -m hri_intent.config_reference"
    )


def test_the_gesture_section_has_the_core_fields():
    """[gestures] is the core's GestureConfig, field for field (its defaults are read from the core), but the
    thesis frame period, fixed by the thesis's 10 FPS, and the keys the live system applies to the core's
    answers (the hand shape); core() reads back what was set."""
    core = {name for name, v in vars(_core.GestureConfig).items() if isinstance(v, property)}
    assert {f.name for f in dataclasses.fields(GestureConfig)} == (core - {"thesis_dt_s"}) | {
        "wave_min_open_hand_fraction"
    }
    c = GestureConfig.thesis().core()
    assert (c.angles, c.window, c.still_end_s, c.thesis_compatible) == ("published", "bartlett", 2.0, True)


def test_old_names_keep_working_with_a_deprecation_warning():
    import hri_intent
    from hri_intent import gestures

    for module in (hri_intent, gestures):
        with pytest.deprecated_call(match="GestureSettings is deprecated: use GestureConfig"):
            assert module.GestureSettings is GestureConfig
    with pytest.raises(AttributeError):
        gestures.GestureSetting  # noqa: B018  (only the old names are aliases)


def test_the_demo_names_the_bad_gesture_key(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text("[gestures]\nfilter_beta = -1\n")
    assert main(["-q", "demo", "--config", str(f), "--robot", "none"]) == 2
    err = capsys.readouterr().err.strip()
    assert (
        err.endswith(f"{f}: gestures.filter_beta must be a number in [0, 1000], got -1") and len(err.splitlines()) == 1
    )


def test_the_number_check_words_its_bounds():
    from hri_intent._config_base import number

    number("k", 3, 1, 4, integer=True)
    number("k", float("inf"), 0, inf=True)
    for value, kwargs, message in [
        (
            0.5,
            {"lo": 0, "hi": 1, "lo_open": True, "hi_open": True, "integer": True},
            "k must be an integer in 0..1, got 0.5",
        ),
        (1, {"lo": 0, "hi": 1, "hi_open": True}, "k must be a number in [0, 1), got 1"),
        (-1, {"hi": -2, "unit": "px"}, "k must be a number of px <= -2, got -1"),
        (float("-inf"), {"inf": True}, "k must be a finite number or inf, got -inf"),
        (None, {"lo": 0, "note": "seconds"}, "k must be a number >= 0 (seconds), got None"),
    ]:
        with pytest.raises(ConfigError, match=re.escape(message)):
            number("k", value, **kwargs)
