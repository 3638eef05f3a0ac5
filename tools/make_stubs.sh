#!/usr/bin/env bash
# Regenerate python/hri_intent/_core.pyi (the typed view of the compiled core for
# editors and mypy) from the installed module: run after changing bindings/.
# Needs pybind11-stubgen (the test extra has it); tests/test_typing.py checks
# that the stub names every public member of the module.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-$PWD/.venv/bin/python}
out=$(mktemp -d)
(cd "$out" && "$PY" -m pybind11_stubgen hri_intent._core -o "$out" --numpy-array-use-type-var \
  --enum-class-locations "MissingPolicy:hri_intent._core" --enum-class-locations "Alignment:hri_intent._core" \
  --ignore-invalid-expressions ".*" --ignore-unresolved-names "numpy.bool" 2>&1 | grep -v "^pybind11_stubgen - \[WARNING\]" || true)
# numpy < 2 (the vision extra pins it) names the boolean scalar numpy.bool_
sed "s/numpy\.bool\]/numpy.bool_]/g" "$out/hri_intent/_core.pyi" > python/hri_intent/_core.pyi
rm -rf "$out"
echo "wrote python/hri_intent/_core.pyi"
