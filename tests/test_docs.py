"""The user documents: the README's size, commands and examples, its links, the docs' pages in the
site's nav, and the JSON event schema against the demo's events."""

from __future__ import annotations

import json
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from hri_intent.live import events

from .package_run import ENV, demo_lines

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
SCHEMA = json.loads((ROOT / "docs" / "schema" / "events.schema.json").read_text(encoding="utf-8"))


def python_blocks(text: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", text, re.S)


def test_the_readme_is_short_and_has_no_history_of_the_work():
    assert len(README.splitlines()) <= 300
    assert not re.search(r"\b(issue|session|round) \d+", README, re.I)
    assert not re.search(r"\b20\d\d-\d\d-\d\d\b", README)  # no dated before / after
    assert not re.search(r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*\d)[0-9a-f]{7,40}\b", README)  # no commit hashes


def test_the_docs_have_no_history_of_the_work():
    for page in (ROOT / "docs").glob("*.md"):
        text = page.read_text(encoding="utf-8")
        assert not re.search(r"\bissue \d+", text, re.I), page.name  # "session 12" is a thesis recording
        assert not re.search(r"\b20\d\d-\d\d-\d\d\b", text), page.name


def test_the_readme_keeps_the_two_commands():
    assert "python3 -m venv .venv && .venv/bin/pip install . && .venv/bin/hri-intent demo" in README
    assert "\nbash tools/run_tests.sh\n" in README
    assert "--source 0" in README and "--still-s" in README and "webcam" in README


def test_the_readme_s_sample_output_is_the_demo_s():
    sample = re.search(r"`demo` prints one JSON event per line.*?```\n(.*?)```", README, re.S)
    assert sample is not None
    shown = sample.group(1).splitlines()
    assert shown == demo_lines()[: len(shown)]


def test_the_readme_s_relative_links_exist():
    links = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", README)
    local = [link for link in links if not re.match(r"[a-z]+:", link)]
    assert "docs/index.md" in local
    missing = [link for link in local if not (ROOT / link).exists()]
    assert missing == []


@pytest.mark.parametrize("index", range(len(python_blocks(README))))
def test_the_readme_s_python_examples_run(index):
    code = python_blocks(README)[index]
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT, env=ENV)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip()


def test_the_event_schema_page_s_example_validates_a_file_of_events(tmp_path):
    (code,) = python_blocks((ROOT / "docs" / "events.md").read_text(encoding="utf-8"))
    shutil.copytree(ROOT / "docs" / "schema", tmp_path / "docs" / "schema")
    (tmp_path / "events.jsonl").write_text("\n".join(demo_lines()) + "\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60, cwd=tmp_path, env=ENV)
    (tmp_path / "events.jsonl").write_text('{"type": "gesture", "t": 1.0, "person": 0, "label": "jump"}\n')
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, cwd=tmp_path, env=ENV
    )
    assert proc.returncode != 0 and "ValidationError" in proc.stderr


def test_every_page_of_docs_is_in_the_site_s_nav():
    nav = re.findall(r"^\s+- [^:]+: (\S+\.md)$", (ROOT / "mkdocs.yml").read_text(encoding="utf-8"), re.M)
    assert sorted(nav) == sorted(p.name for p in (ROOT / "docs").glob("*.md"))


def test_the_event_schema_is_a_valid_schema_with_one_entry_per_event_class():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    in_schema = {entry["properties"]["type"]["const"] for entry in SCHEMA["oneOf"]}
    kinds = {
        cls.type for cls in vars(events).values() if isinstance(cls, type) and cls in events.Event.__subclasses__()
    }
    assert in_schema == kinds


def test_the_demo_s_events_follow_the_schema():
    validator = jsonschema.Draft202012Validator(SCHEMA)
    lines = demo_lines()
    assert {json.loads(line)["type"] for line in lines} == {
        "person_appeared",
        "intent_changed",
        "gesture",
        "robot_action",
        "person_left",
    }
    for line in lines:
        validator.validate(json.loads(line))


@pytest.mark.parametrize(
    "event",
    [
        {
            "type": "gesture",
            "t": 1.0,
            "person": 0,
            "label": "jump",
            "score": 0.9,
            "start_s": 0,
            "end_s": 1,
            "rule": None,
        },
        {"type": "person_appeared", "t": 1.0, "person": 0, "extra": 1},
        {"type": "intent_changed", "t": 1.0, "person": 0, "intent": True, "score": 0.8},
        {"type": "robot_action", "t": 1.0, "person": None, "action": "say", "args": "Hi"},
        {"type": "teleport", "t": 1.0, "person": 0},
    ],
)
def test_the_schema_refuses_events_that_are_not_of_it(event):
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(event, SCHEMA)


def readme_commands() -> list[str]:
    """The README's ``hri-intent`` command lines (comments cut), but those that need a display or ROS 2's
    robot side (tests/test_ros2.py runs those)."""
    lines = []
    for block in re.findall(r"```bash\n(.*?)```", README, re.S):
        for line in block.splitlines():
            line = line.split("  #")[0].split(" # ")[0].strip()
            if re.match(r"^(\.venv/bin/)?hri-intent ", line) and "--show" not in line and "ros2" not in line:
                lines.append(line)
    return lines


@pytest.fixture(scope="module")
def readme_inputs(tmp_path_factory):
    """What the README's commands read: a short video for the webcam and the clip, a photo, a folder of
    images (skimage's astronaut)."""
    cv2 = pytest.importorskip("cv2")
    pytest.importorskip("mediapipe")
    from skimage import data

    d = tmp_path_factory.mktemp("readme")
    frame = cv2.resize(cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR), (480, 480))
    canvas = np.full((480, 640, 3), 90, np.uint8)
    canvas[:, 80:560] = frame
    video = cv2.VideoWriter(str(d / "clip.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 10, (640, 480))
    for _ in range(15):
        video.write(canvas)
    video.release()
    cv2.imwrite(str(d / "photo.jpg"), canvas)
    (d / "frames").mkdir()
    for i in range(3):
        cv2.imwrite(str(d / "frames" / f"{i:03d}.png"), canvas)
    return d


def test_the_readme_s_commands_run(readme_inputs, tmp_path):
    """Each command as written, one after another in one folder (the configuration file one writes, the next
    reads), on stand-in inputs: the webcam and clip.mp4 are a 1.5 s video, photo.jpg and frames/ the
    astronaut; the robot is quiet."""
    commands = readme_commands()
    assert len(commands) >= 5
    stand_in = {"0": "clip.avi", "clip.mp4": "clip.avi", "photo.jpg": "photo.jpg", "frames/": "frames"}
    for command in commands:
        args = shlex.split(command.split(" > ")[0])[1:]
        args = [str(readme_inputs / stand_in[a]) if i and args[i - 1] == "--source" else a for i, a in enumerate(args)]
        if args[0] == "run":
            args += ["--robot", "none", "--no-progress"]
        proc = subprocess.run(
            [sys.executable, "-m", "hri_intent", *args],
            capture_output=True,
            text=True,
            timeout=300,
            cwd=tmp_path,
            env=ENV,
        )
        assert proc.returncode == 0, (command, proc.stderr)
        if " > " in command:  # the shell's redirection
            (tmp_path / command.split(" > ")[1].strip()).write_text(proc.stdout, encoding="utf-8")
