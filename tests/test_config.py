from __future__ import annotations

import pytest
from hri_intent import ConfigError, IntentConfig, load_config


def test_defaults_and_thesis_mode():
    d = IntentConfig()
    assert (d.fusion.w_gaze, d.fusion.w_posture, d.fusion.w_head) == (0.47, 0.38, 0.15)
    assert d.head_pose.representation == "face_direction" and d.posture.feature == "shoulder_width_ratio"
    t = IntentConfig.thesis()
    assert t.head_pose.representation == "thesis_euler" and t.head_pose.alignment == "published"
    assert t.posture.feature == "shoulder_width_px" and t.gaze.use_eye_gaze is False


def test_load_toml(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text('mode = "thesis"\n[fusion]\nthreshold = 0.5\nmissing = "zero"\n[gaze]\neye_max_distance_m = 0.8\n')
    c = load_config(f)
    assert c.mode == "thesis" and c.head_pose.representation == "thesis_euler"
    assert c.fusion.threshold == 0.5 and c.fusion.missing == "zero" and c.gaze.eye_max_distance_m == 0.8
    assert IntentConfig.from_dict(c.to_dict()) == c


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("[fusion]\nw_gaze = -0.1\n", "w_gaze"),
        ("[fusion]\nthreshold = 3\n", "threshold"),
        ("[head_pose]\nrepresentation = 'quaternion'\n", "representation"),
        ("[posture]\ncolour = 1\n", "unknown keys"),
        ("[nonsense]\n", "unknown configuration"),
        ("mode = 'fast'\n", "mode"),
        ("[fusion\n", "TOML"),
    ],
)
def test_bad_toml(tmp_path, text, match):
    f = tmp_path / "c.toml"
    f.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_config(f)


def test_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_config(tmp_path / "nope.toml")
