"""Every way a user can get a command wrong ends in one line on stderr and an
exit status, never a traceback: missing extras (simulated by blocking their
imports), bad files, bad flags, impossible outputs."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from hri_intent.cli import main

DEMO_CSV = str(Path(__file__).resolve().parents[1] / "python" / "hri_intent" / "data" / "demo_recording.csv")
HAS_CV2 = importlib.util.find_spec("cv2") is not None
HAS_VISION = HAS_CV2 and importlib.util.find_spec("mediapipe") is not None


def block(monkeypatch, *modules):
    """Make ``import m`` fail as if the extra were not installed."""
    for m in modules:
        for name in [n for n in sys.modules if n == m or n.startswith(m + ".")]:
            monkeypatch.delitem(sys.modules, name)
        monkeypatch.setitem(sys.modules, m, None)


def one_line_error(capsys, code, rc, *needles):
    assert code == rc
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err
    last = err.splitlines()[-1]
    assert last.startswith("hri-intent: error:"), err
    for n in needles:
        assert n in last, last
    return last


# ------------------------------------------------------------------ missing extras


def test_train_without_the_train_extra(monkeypatch, tmp_path, capsys):
    block(monkeypatch, "sklearn")
    code = main(["train", "--out", str(tmp_path / "b.json")])
    one_line_error(capsys, code, 2, 'pip install "hri_intent[train]"', "scikit-learn")
    assert not (tmp_path / "b.json").exists()


def test_train_without_the_train_extra_in_a_fresh_interpreter(tmp_path):
    # An import hook in a new process: nothing of sklearn / hmmlearn was ever loaded.
    code = (
        "import sys, importlib.abc\n"
        "class Block(importlib.abc.MetaPathFinder):\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name.split('.')[0] in ('sklearn', 'hmmlearn'):\n"
        "            raise ModuleNotFoundError(f'No module named {name!r}', name=name)\n"
        "sys.meta_path.insert(0, Block())\n"
        "from hri_intent.cli import main\n"
        f"sys.exit(main(['train', '--out', {str(tmp_path / 'b.json')!r}]))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    assert 'pip install "hri_intent[train]"' in r.stderr


def test_train_plots_without_matplotlib_fails_before_training(monkeypatch, tmp_path, capsys):
    block(monkeypatch, "matplotlib")
    code = main(["train", "--out", str(tmp_path / "b.json"), "--plots", str(tmp_path / "figs")])
    one_line_error(capsys, code, 2, 'pip install "hri_intent[plots]"', "matplotlib")
    assert not (tmp_path / "b.json").exists()


@pytest.mark.parametrize("source", ["0", "clip.mp4", "photos"])
def test_vision_sources_without_the_vision_extra(monkeypatch, tmp_path, capsys, source):
    block(monkeypatch, "cv2", "mediapipe")
    if source == "clip.mp4":
        (tmp_path / source).write_bytes(b"\x00" * 64)
    if source == "photos":
        (tmp_path / source).mkdir()
        (tmp_path / source / "a.png").write_bytes(b"\x89PNG")
    spec = source if source == "0" else str(tmp_path / source)
    code = main(["run", "--source", spec, "--no-progress"])
    one_line_error(capsys, code, 2, 'pip install "hri_intent[vision]"')


def test_save_video_without_opencv(monkeypatch, tmp_path, capsys):
    block(monkeypatch, "cv2")
    code = main(["run", "--source", DEMO_CSV, "--save-video", str(tmp_path / "out.mp4"), "--no-progress"])
    one_line_error(capsys, code, 2, 'pip install "hri_intent[vision]"', "--save-video")
    assert capsys.readouterr().out == ""


# ------------------------------------------------------------------ outputs checked at the start


@pytest.mark.skipif(not HAS_CV2, reason="needs OpenCV to get past the extra check")
def test_save_video_into_a_missing_folder_fails_at_the_start(tmp_path, capsys):
    events = tmp_path / "events.jsonl"
    code = main(
        [
            "run",
            "--source",
            DEMO_CSV,
            "--events",
            str(events),
            "--no-progress",
            "--save-video",
            str(tmp_path / "no" / "such" / "out.mp4"),
        ]
    )
    one_line_error(capsys, code, 2, "does not exist")
    assert not events.exists()  # no frame was processed


@pytest.mark.skipif(not HAS_CV2, reason="needs OpenCV to get past the extra check")
def test_show_without_a_display(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    code = main(["run", "--source", DEMO_CSV, "--show", "--no-progress"])
    one_line_error(capsys, code, 2, "--show needs a display")


def test_a_folder_of_unreadable_images_is_an_error(tmp_path, capsys):
    if not HAS_VISION:
        if os.environ.get("HRI_INTENT_REQUIRE_VISION") == "1":
            pytest.fail("the vision extra is required (HRI_INTENT_REQUIRE_VISION=1)")
        pytest.skip("needs the vision extra")
    for name in ("a.png", "b.jpg"):
        (tmp_path / name).write_bytes(b"not an image")
    code = main(["run", "--source", str(tmp_path), "--no-progress", "--max-faces", "1", "--workers", "1"])
    one_line_error(capsys, code, 2, "none of its 2 image files is a readable image")


@pytest.mark.parametrize("flag", ["--out", "--report"])
def test_train_outputs_in_a_missing_folder_fail_before_training(tmp_path, capsys, flag):
    missing = str(tmp_path / "no" / "x.json")
    argv = ["train", "--out", missing if flag == "--out" else str(tmp_path / "b.json")]
    if flag == "--report":
        argv += ["--report", missing]
    one_line_error(capsys, main(argv), 2, flag, "does not exist")


# ------------------------------------------------------------------ bad files


def test_a_bundle_of_deeply_nested_brackets(tmp_path, capsys):
    p = tmp_path / "deep.json"
    p.write_text("[" * 100_000 + "]" * 100_000)
    one_line_error(capsys, main(["info", "--model", str(p)]), 2, "deep.json", "nested 100000 levels")


def test_a_bundle_that_is_too_large(tmp_path, capsys, monkeypatch):
    import hri_intent.bundle as bundle

    monkeypatch.setattr(bundle, "MAX_BUNDLE_BYTES", 1000)
    p = tmp_path / "big.json"
    p.write_text("[" + "0," * 1000 + "0]")
    one_line_error(capsys, main(["info", "--model", str(p)]), 2, "exceeds the bundle size limit")


def test_a_configuration_of_deeply_nested_arrays(tmp_path, capsys):
    p = tmp_path / "deep.toml"
    p.write_text("a = " + "[" * 100_000 + "]" * 100_000 + "\n")
    one_line_error(capsys, main(["intent-demo", "--config", str(p)]), 2, "deep.toml", "nested too deeply")


def test_gestures_on_a_video_says_what_it_reads(tmp_path, capsys):
    p = tmp_path / "clip.mp4"
    p.write_bytes(bytes(range(256)) * 4)  # not UTF-8
    one_line_error(
        capsys, main(["gestures", str(p)]), 2, "thesis CSV recording or an OpenPose", "hri-intent run --source"
    )


# ------------------------------------------------------------------ bad flags


@pytest.mark.parametrize(
    ("argv", "command"),
    [
        (["train", "--out", "b.json", "--bogus"], "train"),
        (["run", "--source", "x.csv", "--frobnicate", "3"], "run"),
        (["demo", "--mode", "nonsense"], "demo"),
        (["info", "extra"], "info"),
        (["gestures"], "gestures"),
    ],
)
def test_a_bad_flag_prints_the_subcommands_usage(capsys, argv, command):
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(f"usage: hri-intent {command} "), err
    assert f"hri-intent {command}: error:" in err


# ------------------------------------------------------------------ logging


def test_quiet_and_verbose(capsys):
    assert main(["demo", "--no-progress", "--robot", "none"]) == 0
    normal = capsys.readouterr()
    assert "demo: the whole system" in normal.err and "frames in" in normal.err
    assert main(["-q", "demo", "--no-progress", "--robot", "none"]) == 0
    quiet = capsys.readouterr()
    assert quiet.err == "" and quiet.out == normal.out  # events on stdout either way


@pytest.mark.parametrize("verbose", [False, True])
def test_native_log_lines_silenced_unless_verbose(verbose):
    # MediaPipe / TensorFlow Lite read these when they load: set before the import
    # (here the import then fails, which does not matter for the order).
    code = (
        "import logging, os, sys\n"
        "sys.modules['mediapipe'] = None\n"
        f"logging.getLogger('hri_intent').setLevel(logging.{'DEBUG' if verbose else 'INFO'})\n"
        "from hri_intent.vision.front_end import VisionUnavailable, _mediapipe\n"
        "try:\n    _mediapipe()\nexcept VisionUnavailable:\n    pass\n"
        "print(os.environ.get('GLOG_minloglevel'), os.environ.get('TF_CPP_MIN_LOG_LEVEL'))\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("GLOG_minloglevel", "TF_CPP_MIN_LOG_LEVEL")}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    assert r.stdout.split() == (["None", "None"] if verbose else ["2", "3"])


def test_mediapipe_log_lines_only_with_verbose(tmp_path):
    if not HAS_VISION:
        if os.environ.get("HRI_INTENT_REQUIRE_VISION") == "1":
            pytest.fail("the vision extra is required (HRI_INTENT_REQUIRE_VISION=1)")
        pytest.skip("needs the vision extra")
    import cv2
    from skimage.data import astronaut

    photo = tmp_path / "astronaut.png"
    cv2.imwrite(str(photo), astronaut()[:, :, ::-1])
    env = {k: v for k, v in os.environ.items() if k not in ("GLOG_minloglevel", "TF_CPP_MIN_LOG_LEVEL")}

    def stderr(*flags):
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "hri_intent",
                *flags,
                "run",
                "--source",
                str(photo),
                "--no-progress",
                "--robot",
                "none",
            ],
            capture_output=True,
            text=True,
            check=True,
            env=env,
        )
        assert '"person_appeared"' in r.stdout
        return r.stderr.splitlines()

    quiet = stderr()
    # our summary (the still plays 3 s at 30 FPS), nothing of MediaPipe's
    assert len(quiet) == 1 and quiet[0].startswith("90 frames in"), quiet
    verbose = stderr("-v")
    assert any("inference_feedback_manager" in line or "TensorFlow Lite" in line for line in verbose), verbose
