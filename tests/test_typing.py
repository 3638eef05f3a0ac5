"""The typed API: the stub of the compiled core and the README's Python examples under mypy --strict."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

import hri_intent
from hri_intent import _core

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = Path(hri_intent.__file__).resolve().parent


def test_the_package_ships_its_types():
    assert (PACKAGE / "py.typed").is_file()
    assert (PACKAGE / "_core.pyi").is_file()


def test_the_core_stub_names_every_public_member():
    tree = ast.parse((PACKAGE / "_core.pyi").read_text(encoding="utf-8"))
    declared = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    declared |= {
        t.id
        for n in tree.body
        if isinstance(n, (ast.Assign, ast.AnnAssign))
        for t in (n.targets if isinstance(n, ast.Assign) else [n.target])
        if isinstance(t, ast.Name)
    }
    public = {name for name in dir(_core) if not name.startswith("_")}
    assert public <= declared, f"stale _core.pyi (run tools/make_stubs.sh): {sorted(public - declared)}"


def test_readme_python_examples_pass_mypy_strict(tmp_path):
    pytest.importorskip("mypy")
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(encoding="utf-8"), re.S)
    assert len(blocks) >= 2
    files = []
    for i, code in enumerate(blocks):
        f = tmp_path / f"readme_example_{i}.py"
        f.write_text(code, encoding="utf-8")
        files.append(str(f))
    r = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", "--cache-dir", str(tmp_path / "cache"), *files],
        capture_output=True,
        text=True,
        check=False,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stdout + r.stderr
