#!/usr/bin/env bash
# Set up a virtual environment, build and install hri_intent with its test
# dependencies, run the C++ core tests (ctest) and the Python test suite.
# Exits non-zero on any failure, including "no tests collected".
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
"$PY" -m venv .venv
.venv/bin/python -m pip install --quiet --upgrade pip
# vision: the MediaPipe front end is tested too (HRI_INTENT_REQUIRE_VISION
# turns a missing extra into a failure instead of a skip).
.venv/bin/python -m pip install --quiet ".[test,vision]"
export HRI_INTENT_REQUIRE_VISION=1

# The core alone, without Python bindings.
build=$(mktemp -d)
.venv/bin/cmake -S . -B "$build" -G Ninja -DCMAKE_MAKE_PROGRAM="$PWD/.venv/bin/ninja" \
  -DHRI_INTENT_BUILD_PYTHON=OFF -DHRI_INTENT_BUILD_TESTS=ON -DPython_EXECUTABLE="$PWD/.venv/bin/python" >/dev/null
.venv/bin/cmake --build "$build" >/dev/null
"$build/core_tests"
"$build/test_gesture_stream"
rm -rf "$build"

# Run from outside the source tree so the installed package is what is tested.
.venv/bin/python -m pytest "$PWD/tests" -p no:cacheprovider "$@"
