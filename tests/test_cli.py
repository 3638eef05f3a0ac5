from __future__ import annotations

import subprocess
import sys

import pytest

from hri_intent.cli import main


def _phase_rates(out):
    rates = {}
    for line in out.splitlines():
        if "%" in line and not line.startswith("frames"):
            name = line[:36].strip()
            rates[name] = float(line.split("%")[0].split()[-1]) / 100
    return rates


def test_demo_runs_and_decides_the_clear_phases(capsys):
    assert main(["intent-demo", "--frames", "40"]) == 0
    rates = _phase_rates(capsys.readouterr().out)
    assert rates["facing the robot, looking at it"] >= 0.9
    assert rates["back, looking at the robot again"] >= 0.9
    assert rates["turned sideways, not looking"] <= 0.1
    # Square shoulders while looking away sits near the fused threshold: the
    # thesis reports the same weakness (Sec. 5.5, scores around 0.4).
    assert "looking away, body still facing" in rates


def test_demo_thesis_mode():
    assert main(["intent-demo", "--mode", "thesis", "--frames", "20"]) == 0


@pytest.mark.parametrize("module", ["hri_intent", "hri_intent.cli"])
def test_module_entry_points(module):
    r = subprocess.run([sys.executable, "-m", module, "info"], capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    assert "gaze.threshold_m=0.37" in r.stdout


def test_errors_are_reported_not_raised(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    assert main(["info", "--model", str(bad)]) == 2
    assert "bundle.format" in capsys.readouterr().err
    assert main(["intent-demo", "--config", str(tmp_path / "missing.toml")]) == 2


def test_info_lists_every_model_rounded(capsys):
    import re

    assert main(["info"]) == 0
    out = capsys.readouterr().out
    for name in (
        "head_pose.thesis_euler",
        "head_pose.face_direction",
        "posture.shoulder_width_px",
        "posture.shoulder_width_ratio",
        "gaze.threshold_m=0.370",
        "intent.threshold=0.450",
        "gestures.segment_classifier (published",
        "gestures.segment_classifier_geometric (geometric",
        *(
            f"gestures.hmm.{g}: discrete HMM, 11 states"
            for g in ("handshake_right", "handshake_left", "wave_right", "wave_left", "bow", "pray", "none")
        ),
    ):
        assert name in out, name
    assert "head_pose.thesis_euler: SVC (RBF) C=1 gamma=10" in out and "accuracy 0.876" in out
    assert not re.search(r"\d\.\d{4,}", out)  # 3 decimals at most
