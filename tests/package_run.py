"""Running the package in a subprocess as the tests' own process imports it: the source tree in CI has no
built core, so a child finds the installed package through PYTHONPATH, not the working directory."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import hri_intent

ENV = {**os.environ, "PYTHONPATH": str(Path(hri_intent.__file__).parents[1])}


def demo_lines() -> list[str]:
    """The demo's JSON lines (stdout of ``python -m hri_intent demo --robot none``)."""
    proc = subprocess.run(
        [sys.executable, "-m", "hri_intent", "demo", "--robot", "none"],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
        env=ENV,
    )
    return proc.stdout.splitlines()
