"""The Python API's defaults and hooks: posture alone gives no potential intent unless the source says it
has no face channel; the demo is unchanged; the robot hooks; configurable answers; stills; the full
default TOML; MediaPipe's native log lines kept off stderr (synthetic input only)."""

from __future__ import annotations

import importlib.util
import json
import logging
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

import hri_intent
from hri_intent import PotentialIntentDetector
from hri_intent.cli import main
from hri_intent.cli.config_cmd import config_toml
from hri_intent.config import (
    BehaviourConfig,
    ConfigError,
    FusionConfig,
    IntentConfig,
    SystemConfig,
    load_system_config,
)
from hri_intent.io.sources import openpose_frames, thesis_csv_frames
from hri_intent.live.robot import Behaviour, ConsoleRobot, RecordingRobot
from hri_intent.live.system import InteractionSystem
from hri_intent.observations import Frame, PersonObservation

from .test_face_channel import skeleton

ROOT = Path(__file__).resolve().parents[1]
DEMO = ROOT / "python" / "hri_intent" / "data" / "demo_recording.csv"
HAS_VISION = all(importlib.util.find_spec(m) is not None for m in ("cv2", "mediapipe", "skimage"))
needs_vision = pytest.mark.skipif(not HAS_VISION, reason="needs the vision extra and scikit-image")


def _engaged(events) -> list[int]:
    return [e["person"] for e in events if e["type"] == "intent_changed" and e["intent"]]


# ------------------------------------------------------------ safe by default


def test_posture_alone_gives_no_intent_by_default():
    r = PotentialIntentDetector().score([PersonObservation(face=None, joints=skeleton())])[0]
    assert r.posture > 0.9  # the body faces the camera squarely
    assert not r.potential_intent and not r.fused >= 0.45


def test_posture_alone_gives_intent_when_the_caller_says_there_is_no_face_channel():
    renormalize = IntentConfig(fusion=FusionConfig(missing="renormalize"))
    r = PotentialIntentDetector(config=renormalize).score([PersonObservation(joints=skeleton())])[0]
    assert r.potential_intent and r.fused == pytest.approx(r.posture)


def _frames(n=60, **kw):
    return [Frame(i / 30, (640, 480), (PersonObservation(joints=skeleton()),), i, **kw) for i in range(n)]


def test_a_frame_looks_for_faces_unless_it_says_otherwise():
    assert Frame(0.0, (640, 480), ()).face_channel is True
    with InteractionSystem(robot=RecordingRobot()) as s:
        assert _engaged(list(s.run(_frames()))) == []  # the default frame: a faceless body is not facing
    with InteractionSystem(robot=RecordingRobot()) as s:
        assert _engaged(list(s.run(_frames(face_channel=False)))) == [0]  # a face-less source: posture


def test_an_explicit_rule_stays_whatever_the_source():
    cfg = SystemConfig(intent=IntentConfig(fusion=FusionConfig(missing="zero")))
    with InteractionSystem(config=cfg, robot=RecordingRobot()) as s:
        assert _engaged(list(s.run(_frames(face_channel=False)))) == []
        assert s.intent.config.fusion.missing == "zero"


def test_the_faceless_readers_say_so(tmp_path):
    assert all(not f.face_channel for f in thesis_csv_frames(DEMO))
    d = tmp_path / "op"
    d.mkdir()
    person = {"pose_keypoints_2d": skeleton().ravel().tolist()}
    (d / "a_000000000000_keypoints.json").write_text(json.dumps({"people": [person]}))
    assert [f.face_channel for f in openpose_frames(d)] == [False]


# The demo's events before the safe default (the thesis CSV reader states it has no face channel).
DEMO_EVENTS = [
    ("person_appeared", 0.0, 0, None),
    ("intent_changed", 2.4, 0, True),
    ("gesture", 6.7, 0, "wave_right"),
    ("robot_action", 6.7, 0, ("raise_arm", ["right"])),
    ("robot_action", 6.7, 0, ("say", ["Hi"])),
    ("robot_action", 8.7, 0, ("lower_arms", [])),
    ("person_left", 14.7, 0, None),
    ("person_appeared", 16.2, 1, None),
    ("intent_changed", 18.8, 1, True),
    ("gesture", 21.4, 1, "handshake_right"),
    ("robot_action", 21.4, 1, ("raise_arm", ["right"])),
    ("robot_action", 21.5, 1, ("shake", ["right"])),
    ("robot_action", 23.0, 1, ("lower_arms", [])),
    ("person_left", 26.7, 1, None),
    ("person_appeared", 28.2, 2, None),
    ("intent_changed", 29.2, 2, True),
    ("gesture", 32.4, 2, "wave_left"),
    ("robot_action", 32.4, 2, ("raise_arm", ["left"])),
    ("robot_action", 32.4, 2, ("say", ["Hi"])),
    ("robot_action", 34.4, 2, ("lower_arms", [])),
    ("person_left", 40.8, 2, None),
    ("person_appeared", 42.3, 3, None),
    ("intent_changed", 43.3, 3, True),
    ("gesture", 58.4, 3, "bow"),
    ("robot_action", 58.4, 3, ("raise_arm", ["both"])),
    ("robot_action", 58.4, 3, ("say", ["Hi"])),
    ("robot_action", 60.4, 3, ("lower_arms", [])),
    ("person_left", 66.3, 3, None),
]


def _key(e: dict):
    extra = {
        "intent_changed": lambda: e["intent"],
        "gesture": lambda: e["label"],
        "robot_action": lambda: (e["action"], e["args"]),
    }.get(e["type"], lambda: None)()
    return (e["type"], e["t"], e["person"], extra)


def test_the_demo_is_unchanged(tmp_path, capsys):
    out = tmp_path / "events.jsonl"
    assert main(["demo", "--events", str(out), "--no-progress", "--robot", "none"]) == 0
    assert [_key(json.loads(line)) for line in out.read_text().splitlines()] == DEMO_EVENTS


# ------------------------------------------------------------ hooks


def test_hooks_run_on_the_robots_thread_in_order():
    calls, threads = [], set()

    def record(kind):
        def hook(*args):
            threads.add(threading.current_thread().name)
            calls.append((kind, *args))

        return hook

    with InteractionSystem(
        robot=RecordingRobot(),
        on_engaged=record("engaged"),
        on_disengaged=record("disengaged"),
        on_gesture=record("gesture"),
    ) as s:
        events = list(s.run(thesis_csv_frames(DEMO)))
    assert threads == {"hri-intent robot"}
    engaged = [(c[1], c[2]) for c in calls if c[0] == "engaged"]
    assert engaged == [(e["person"], e["t"]) for e in events if e["type"] == "intent_changed" and e["intent"]]
    assert len(engaged) == 4
    # each engaged person of the demo leaves engaged: on_disengaged at their person_left
    assert [(c[1], c[2]) for c in calls if c[0] == "disengaged"] == [
        (e["person"], e["t"]) for e in events if e["type"] == "person_left"
    ]
    gestures = [c for c in calls if c[0] == "gesture"]
    assert [(p, label) for _, p, label, _ in gestures] == [
        (0, "wave_right"),
        (1, "handshake_right"),
        (2, "wave_left"),
        (3, "bow"),
    ]
    assert all(ev["type"] == "gesture" and ev["label"] == label for _, _, label, ev in gestures)


def test_a_hook_that_raises_is_logged_once_and_counted(caplog):
    def broken(person, t_s):
        raise RuntimeError("speech service down")

    robot = RecordingRobot()
    with caplog.at_level(logging.ERROR, logger="hri_intent"):
        with InteractionSystem(robot=robot, on_engaged=broken) as s:
            events = list(s.run(thesis_csv_frames(DEMO)))
    raised = [r for r in caplog.records if "on_engaged" in r.getMessage()]
    assert len(raised) == 1 and raised[0].exc_info is not None
    assert s.robot_thread.errors == 4  # one per engagement
    # the robot's answers are those of the demo: a hook does not void them
    assert [_key(e.to_dict()) for e in events] == DEMO_EVENTS
    assert len(robot.actions) == 12


# ------------------------------------------------------------ answers


def test_the_default_answers_are_fig_4_6():
    c = BehaviourConfig()
    assert c.answer("wave_right") == [("raise_arm", "right"), ("say", "Hi"), ("wait", "hold_s"), ("lower_arms", "")]
    assert c.answer("pray") == [("show_image", "namaste.png"), ("wait", "hold_s")]
    assert c.answer("engaged") == []
    assert BehaviourConfig(greeting="Hello").answer("bow")[1] == ("say", "Hello")


def test_an_engaged_answer_greets_each_engaged_person(tmp_path):
    f = tmp_path / "reception.toml"
    f.write_text('[behaviour.answers]\nengaged = ["say Hello", "wait 0.5"]\n')
    cfg = load_system_config(f)
    assert cfg.behaviour.answers["wave_right"] == BehaviourConfig().answers["wave_right"]  # the others kept
    robot = RecordingRobot()
    with InteractionSystem(config=cfg, robot=robot) as s:
        events = list(s.run(thesis_csv_frames(DEMO)))
    says = [e for e in events if e["type"] == "robot_action" and e["action"] == "say"]
    engaged = [(e["person"], e["t"]) for e in events if e["type"] == "intent_changed" and e["intent"]]
    assert [(e["person"], e["t"]) for e in says if list(e["args"]) == ["Hello"]] == engaged
    assert robot.actions.count(("say", ("Hello",))) == 4
    assert [e["label"] for e in events if e["type"] == "gesture"] == [
        "wave_right",
        "handshake_right",
        "wave_left",
        "bow",
    ]


def test_a_configured_gesture_answer_is_carried_out():
    answers = {"handshake_right": ["raise_arm right", "wait_touch", "say Welcome", "wait 1", "lower_arms"]}
    robot = RecordingRobot(touch=False)
    b = Behaviour(robot, BehaviourConfig(answers=answers, touch_timeout_s=3.0))
    b.step(0.0, 0)
    b.step(0.1, 0, "handshake_right")
    b.step(0.5, 0)
    assert robot.actions == [("raise_arm", ("right",))] and b.phase == "await_touch"
    robot.touch = True
    b.step(0.6, 0)
    assert robot.actions[-1] == ("say", ("Welcome",)) and b.phase == "holding"
    b.step(1.5, 0)
    assert robot.actions[-1] == ("say", ("Welcome",))
    b.step(1.7, 0)
    assert robot.actions[-1] == ("lower_arms", ()) and b.state == "rest"


@pytest.mark.parametrize(
    "toml, message",
    [
        ('jump = ["say Hi"]', "behaviour.answers: unknown key 'jump'"),
        ('wave_right = ["dance"]', "behaviour.answers.wave_right[0]: unknown action 'dance'"),
        ('bow = ["raise_arm up"]', "behaviour.answers.bow[0]: raise_arm takes a side"),
        ('pray = ["wait soon"]', "behaviour.answers.pray[0]: wait takes seconds"),
        ('engaged = ["say"]', "behaviour.answers.engaged[0]: say needs its text"),
        ('engaged = "say Hi"', "behaviour.answers.engaged must be a list of action strings"),
        ("engaged = [3]", "behaviour.answers.engaged[0] must be an action string"),
    ],
)
def test_a_bad_answer_is_one_line_naming_its_key(tmp_path, toml, message):
    f = tmp_path / "c.toml"
    f.write_text(f"[behaviour.answers]\n{toml}\n")
    with pytest.raises(ConfigError) as e:
        load_system_config(f)
    assert str(e.value).startswith(f"{f}: ") and message in str(e.value), str(e.value)
    assert len(str(e.value).splitlines()) == 1


def test_the_console_robot_raises_both_arms():
    import io

    out = io.StringIO()
    ConsoleRobot(out).raise_arm("both")
    ConsoleRobot(out).raise_arm("left")
    assert out.getvalue().splitlines() == ["[robot] raise both arms", "[robot] raise left arm"]


# ------------------------------------------------------------ config


def test_the_default_toml_reads_back_to_the_defaults(tmp_path, capsys):
    assert main(["config", "--defaults"]) == 0
    text = capsys.readouterr().out
    f = tmp_path / "defaults.toml"
    f.write_text(text)
    assert load_system_config(f) == SystemConfig()
    for section in ("[intent]", "[intent.fusion]", "[engagement]", "[gestures]", "[behaviour]", "[behaviour.answers]"):
        assert f"\n{section}\n" in f"\n{text}"
    assert "\n[system]\n" in text and "\n[vision]\n" in text and 'missing = "face_required"' in text


def test_print_gives_the_effective_configuration(tmp_path, capsys):
    f = tmp_path / "mine.toml"
    f.write_text(
        '[intent]\nmode = "thesis"\n[intent.fusion]\nthreshold = 0.5\n[behaviour.answers]\nengaged = ["say Hello"]\n'
        '[system]\ngate = "open"\n[vision]\nmax_faces = 2\ncamera_calib = "calib.yaml"\n'
    )
    assert main(["config", "--config", str(f), "--print"]) == 0
    g = tmp_path / "effective.toml"
    g.write_text(capsys.readouterr().out)
    assert load_system_config(g) == load_system_config(f)
    assert 'representation = "thesis_euler"' in g.read_text()  # the mode's values, written out
    assert config_toml(load_system_config(f)) == g.read_text()


def test_config_needs_one_of_its_forms(capsys):
    assert main(["config"]) == 2
    assert "--defaults" in capsys.readouterr().err


# ------------------------------------------------------------ stills, native logs


@needs_vision
def test_a_still_photo_is_a_person_standing_there(tmp_path):
    import cv2
    from skimage.data import astronaut

    from hri_intent.io.sources import open_source
    from hri_intent.observations import SourceStats

    photo = tmp_path / "astronaut.png"
    cv2.imwrite(str(photo), astronaut()[:, :, ::-1])
    stats = SourceStats()
    with InteractionSystem(robot=RecordingRobot()) as s, open_source(photo, stats=stats) as frames:
        events = list(s.run(frames))
    assert stats.frames == stats.total_frames == 90  # 3 s at 30 FPS
    engaged = [e["t"] for e in events if e["type"] == "intent_changed" and e["intent"]]
    assert len(engaged) == 1 and engaged[0] < 3.0


def test_still_s_is_checked(tmp_path, capsys):
    assert main(["run", "--source", str(tmp_path / "a.png"), "--still-s", "0", "--robot", "none"]) == 2
    assert "--still-s must be" in capsys.readouterr().err


_FRONT_END_ON_ONE_IMAGE = """
import numpy as np
from skimage.data import astronaut
from hri_intent.vision import MediaPipeFrontEnd
fe = MediaPipeFrontEnd()
frame = fe.process(np.ascontiguousarray(astronaut()[:, :, ::-1]), 0.0, 0)
fe.close()
import sys
print("python's own line", file=sys.stderr)
print(len(frame.people))
"""


@needs_vision
@pytest.mark.parametrize("native_logs", [False, True])
def test_mediapipe_native_logs_off_stderr_unless_asked(native_logs):
    env = {k: v for k, v in os.environ.items() if k not in ("HRI_INTENT_NATIVE_LOGS", "GLOG_minloglevel")}
    package_parent = str(Path(hri_intent.__file__).resolve().parents[1])  # the hri_intent under test
    env["PYTHONPATH"] = os.pathsep.join([package_parent, env.get("PYTHONPATH", "")])
    if native_logs:
        env["HRI_INTENT_NATIVE_LOGS"] = "1"
    r = subprocess.run(
        [sys.executable, "-c", _FRONT_END_ON_ONE_IMAGE], capture_output=True, text=True, env=env, timeout=120
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["1"]
    native = [line for line in r.stderr.splitlines() if line.startswith(("W0000", "I0000"))]
    assert bool(native) is native_logs, r.stderr
    assert "python's own line" in r.stderr.splitlines()
