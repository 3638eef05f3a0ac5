"""The package layout: one direction of dependency, a runtime that never loads training or evaluation code."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import hri_intent

PACKAGE = Path(hri_intent.__file__).resolve().parent
# offline tooling: may import the runtime, which imports none of them
OFFLINE = ("hri_intent.training", "hri_intent.evaluation", "hri_intent.cli")
# hri_intent.synth, documented before it moved, is served on demand with a DeprecationWarning
DEPRECATED_ALIASES = {("hri_intent", "hri_intent.evaluation.synth")}


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _within(mod: str, *packages: str) -> bool:
    return any(mod == p or mod.startswith(p + ".") for p in packages)


def _import_graph() -> dict[str, set[str]]:
    """Module -> the package modules it imports (at module level or inside functions)."""
    files = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph: dict[str, set[str]] = {m: set() for m in files}
    for mod, path in files.items():
        package = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            targets: list[str] = []
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[: len(package.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                for alias in node.names:
                    targets.append(f"{target}.{alias.name}" if f"{target}.{alias.name}" in files else target)
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            # a module reaching its own ancestor package (``from .. import _core``) is not a circle
            graph[mod].update(t for t in targets if t in files and t != mod and not mod.startswith(t + "."))
    return graph


def test_no_import_circles():
    graph = _import_graph()
    state: dict[str, int] = {}  # 1 on the stack, 2 done
    circles = []

    def visit(m: str, stack: list[str]) -> None:
        state[m] = 1
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                circles.append(stack[stack.index(n) :] + [n])
            elif n not in state:
                visit(n, stack + [n])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    assert not circles, circles


def test_layers_point_one_way():
    """training / evaluation -> runtime -> core; live -> io / vision -> observations, body25; never back."""
    graph = _import_graph()
    below = {  # a layer may import only from these
        "hri_intent.observations": set(),
        "hri_intent.extras": set(),
        "hri_intent.body25": set(),
        "hri_intent.hand_shape": set(),  # the hand keypoints' layout and shape, like body25 for the body
        "hri_intent.io": {"hri_intent.observations", "hri_intent.vision", "hri_intent.body25"},
        "hri_intent.vision": {
            "hri_intent.observations",
            "hri_intent.extras",
            "hri_intent.body25",
            "hri_intent.hand_shape",
        },
    }
    for mod, deps in graph.items():
        for layer, allowed in below.items():
            if mod == layer or mod.startswith(layer + "."):
                for d in deps:
                    if d.startswith("hri_intent._") or d == "hri_intent" or d.startswith(layer):
                        continue
                    assert any(d == a or d.startswith(a + ".") for a in allowed), f"{mod} imports {d}"
        if not _within(mod, *OFFLINE):
            assert not any(_within(d, "hri_intent.training") for d in deps), f"runtime module {mod} imports training"
        if not mod.startswith(("hri_intent.cli", "hri_intent.__main__")):
            assert not any(d.startswith("hri_intent.cli") for d in deps), f"{mod} imports the CLI"


def test_the_runtime_never_imports_the_evaluation():
    """hri_intent.evaluation may import the runtime (it runs the detectors); the runtime never imports it."""
    graph = _import_graph()
    evaluation = {m for m in graph if _within(m, "hri_intent.evaluation")}
    # the package is seen, importing the runtime
    assert any(not _within(d, *OFFLINE) for m in evaluation for d in graph[m])
    for mod, deps in graph.items():
        if not _within(mod, *OFFLINE):
            for d in deps & evaluation:
                assert (mod, d) in DEPRECATED_ALIASES, f"runtime module {mod} imports {d}"


def test_runtime_loads_no_training_code():
    """A robot that only runs inference loads neither the training or
    evaluation modules nor scikit-learn, hmmlearn or scipy."""
    script = """
import sys
import numpy as np
import hri_intent
from hri_intent import InteractionSystem, PotentialIntentDetector, GestureDetector, open_source
from hri_intent.live.robot import RecordingRobot
det = PotentialIntentDetector()
j = np.zeros((25, 3)); j[[1, 2, 5, 8], :] = [[320, 200, .9], [250, 200, .9], [390, 200, .9], [320, 380, .9]]
det.score([hri_intent.PersonObservation(joints=j)])
system = InteractionSystem(robot=RecordingRobot())
demo = hri_intent.__file__.replace("__init__.py", "data/demo_recording.csv")
for frame in list(open_source(demo))[:200]:
    system.step(frame)
GestureDetector()
bad = sorted(m for m in sys.modules if m.split(".")[0] in ("sklearn", "hmmlearn", "scipy")
             or m.startswith(("hri_intent.training", "hri_intent.evaluation")))
print(",".join(bad))
"""
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "", f"loaded at run time: {r.stdout.strip()}"
