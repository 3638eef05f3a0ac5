"""Configuration values a deployment mistypes: each is one ConfigError line naming the file, the section and
the key (rc 2), never a crash of the core (a frame buffer of two billion frames), a traceback, a message of
300 digits, or a value that silently turns a stage off (a log-likelihood floor no gesture can reach)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hri_intent.cli import main
from hri_intent.config import ConfigError, load_system_config

DEMO = Path(__file__).resolve().parents[2] / "python" / "hri_intent" / "data" / "demo_recording.csv"

ABSURD = [
    ("[gestures]\nmax_frames = 2000000000\n", "gestures.max_frames must be an integer in 8..16384"),
    ("[gestures]\nwave_swings = 1000000000\n", "gestures.wave_swings must be an integer in 1..1000"),
    ("[gestures]\nwindow_frames = 100000000\n", "gestures.window_frames must be an integer in 1..1000"),
    ("[gestures]\nmin_loglik_per_symbol = 0.5\n", "gestures.min_loglik_per_symbol must be a number in [-1000000, 0]"),
    ("[gestures]\nmin_loglik_per_symbol = -1e300\n", "gestures.min_loglik_per_symbol"),
    ("[gestures]\nsplit_penalty = 1e300\n", "gestures.split_penalty must be a number in [0, 1000000] or inf"),
    ("[gestures]\nreject_margin = 1e300\n", "gestures.reject_margin must be a number in [0, 1000000]"),
    ("[gestures]\nwindow_s = 1e300\n", "gestures.window_s must be a number in [0, 3600]"),
    ("[gestures]\nspeed_span_s = 1e300\n", "gestures.speed_span_s must be a number in (0, 3600]"),
    ("[gestures]\nmax_gesture_s = 1e300\n", "gestures.max_gesture_s must be a number in (0.7, 3600]"),
    ("[gestures]\nfilter_min_cutoff_hz = 1e300\n", "gestures.filter_min_cutoff_hz must be a number in (0, 1000]"),
    ("[gestures]\ngate_bw_per_s = 1e300\n", "gestures.gate_bw_per_s must be a number in [0, 1000]"),
    ("[gestures]\nmin_move_bw = 1e300\n", "gestures.min_move_bw must be a number in [0, 100]"),
    ("[gestures]\ngate_px = 1e300\n", "gestures.gate_px must be a number in [0, 1000000]"),
    ("[gestures]\nwave_hand_above_shoulder_bw = -1e300\n", "gestures.wave_hand_above_shoulder_bw must be"),
    ("[system]\nperson_unseen_s = 1e300\n", "system.person_unseen_s must be a number of seconds in (0, 86400]"),
    ("[intent.fusion]\nw_gaze = 1e308\nw_head = 1e308\n", "intent.fusion.w_gaze must be a number in [0, 1000000]"),
    ("[gestures]\nhold_s = " + "9" * 400 + "\n", "gestures.hold_s must be a number in [0, 3600], got 999"),
    ("[gestures]\nhold_s = " + "9" * 5000 + "\n", "not valid TOML: a number too long to convert"),
]


@pytest.mark.parametrize(("text", "message"), ABSURD, ids=[t.split("\n")[1][:40] for t, _ in ABSURD])
def test_an_absurd_value_is_one_error_line_naming_the_key(tmp_path, text, message):
    f = tmp_path / "c.toml"
    f.write_text(text)
    with pytest.raises(ConfigError) as e:
        load_system_config(f)
    assert str(e.value).startswith(f"{f}: ") and message in str(e.value), str(e.value)
    assert "\n" not in str(e.value) and len(str(e.value)) < 200 + len(str(f))


def test_a_bound_of_300_digits_is_written_as_a_number(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text("[gestures]\nstill_end_s = 1e300\n")
    with pytest.raises(ConfigError) as e:
        load_system_config(f)
    assert "gestures.still_end_s must be a number in (0, 3600], got 1e+300" in str(e.value)


def test_a_frame_buffer_too_big_for_memory_is_rc_2_not_a_crash(tmp_path, capsys):
    f = tmp_path / "c.toml"
    f.write_text("[gestures]\nmax_frames = 100000000\n")
    assert main(["run", "--source", str(DEMO), "--config", str(f), "--robot", "none", "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"hri-intent: error: {f}: gestures.max_frames must be an integer in 8..16384, got 100000000"
