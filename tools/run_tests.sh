#!/usr/bin/env bash
# Set up a virtual environment, build and install hri_intent with its test
# dependencies, run the C++ core tests (ctest) and the Python test suite.
# Exits non-zero on any failure, including "no tests collected".
#
# .venv is reused while it is up to date: the package is reinstalled only when
# a stamp (a hash of the build inputs, the interpreter and the extras) differs
# from the one written after the last install. With CI set (CI=true) the venv is
# always made from scratch.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
# vision: the MediaPipe front end is tested too (HRI_INTENT_REQUIRE_VISION
# turns a missing extra into a failure instead of a skip).
SPEC=".[test,vision]"
STAMP=.venv/hri_intent_install.stamp

stamp=$({
  "$PY" -VV
  echo "$SPEC"
  find pyproject.toml CMakeLists.txt cpp bindings python -type f ! -name '*.pyc' -print0 |
    LC_ALL=C sort -z | xargs -0 sha256sum
} | sha256sum | cut -d' ' -f1)

if [[ -n "${CI:-}" && "${CI}" != false ]]; then
  rm -f "$STAMP"  # first: a removal cut short must not leave a stamped half venv
  rm -rf .venv
fi
if [[ -f "$STAMP" && "$(cat "$STAMP")" == "$stamp" ]]; then
  echo "run_tests: .venv is up to date with the sources (delete .venv to reinstall)"
else
  rm -f "$STAMP"
  "$PY" -m venv .venv
  .venv/bin/python -m pip install --quiet --upgrade pip
  .venv/bin/python -m pip install --quiet "$SPEC"
  echo "$stamp" >"$STAMP"
fi
export HRI_INTENT_REQUIRE_VISION=1

# The core alone, without Python bindings; the build folder lives and dies with
# the venv whose cmake / ninja configured it, so a second run rebuilds only what changed.
build="$PWD/.venv/core-tests-build"
.venv/bin/cmake -S . -B "$build" -G Ninja -DCMAKE_MAKE_PROGRAM="$PWD/.venv/bin/ninja" \
  -DHRI_INTENT_BUILD_PYTHON=OFF -DHRI_INTENT_BUILD_TESTS=ON -DPython_EXECUTABLE="$PWD/.venv/bin/python" >/dev/null
.venv/bin/cmake --build "$build" >/dev/null
# ctest runs every test_<topic> binary and prints the output of any that fails.
.venv/bin/ctest --test-dir "$build" --output-on-failure
grep -h "vector kernels tested" "$build/Testing/Temporary/LastTest.log"

# Run from outside the source tree so the installed package is what is tested.
.venv/bin/python -m pytest "$PWD/tests" -p no:cacheprovider "$@"
