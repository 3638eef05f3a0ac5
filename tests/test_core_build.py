"""What the compiled core says about its own build."""

from __future__ import annotations

import importlib.metadata
import importlib.util
from pathlib import Path

import pytest

from hri_intent import _core


def test_core_version_is_the_package_version():
    # one place: pyproject.toml -> scikit-build-core -> the compile definition
    assert _core.__version__ == importlib.metadata.version("hri_intent")


def test_benchmarks_say_in_one_line_how_to_build_the_hooks(monkeypatch):
    """The wheel has no _bench_* hooks (HRI_INTENT_BENCH_HOOKS off); the benchmarks then stop with one line."""
    path = Path(__file__).resolve().parents[1] / "benchmarks" / "_timing.py"
    spec = importlib.util.spec_from_file_location("bench_timing", path)
    timing = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(timing)
    for hook in ("_bench_intent_person", "_bench_gesture_classify"):
        monkeypatch.delattr(_core, hook, raising=False)
    with pytest.raises(SystemExit) as e:
        timing.require_bench_hooks()
    msg = str(e.value)
    assert "\n" not in msg and "-Ccmake.define.HRI_INTENT_BENCH_HOOKS=ON" in msg and "_bench_intent_person" in msg
