#!/usr/bin/env bash
# The C++ core tests and the Python suite with the core and bindings built
# under AddressSanitizer + UndefinedBehaviorSanitizer (HRI_INTENT_SANITIZE).
# Python itself is not instrumented, so the ASan runtime is preloaded and
# leak checking is off (CPython's own allocations at exit are not ours);
# any memory error or undefined behaviour in our code aborts the run.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
"$PY" -m venv .venv-asan
.venv-asan/bin/python -m pip install --quiet --upgrade pip
.venv-asan/bin/python -m pip install --quiet scikit-build-core pybind11 cmeel-eigen cmake ninja
build=$(mktemp -d)
.venv-asan/bin/cmake -S . -B "$build" -G Ninja -DCMAKE_MAKE_PROGRAM="$PWD/.venv-asan/bin/ninja" \
  -DHRI_INTENT_BUILD_PYTHON=OFF -DHRI_INTENT_BUILD_TESTS=ON -DHRI_INTENT_SANITIZE=ON \
  -DPython_EXECUTABLE="$PWD/.venv-asan/bin/python" >/dev/null
.venv-asan/bin/cmake --build "$build" >/dev/null
ASAN_OPTIONS=detect_leaks=1 .venv-asan/bin/ctest --test-dir "$build" --output-on-failure
rm -rf "$build"
.venv-asan/bin/python -m pip install --quiet ".[test]" -Ccmake.define.HRI_INTENT_SANITIZE=ON -Cinstall.strip=false
export LD_PRELOAD="$(gcc -print-file-name=libasan.so):$(gcc -print-file-name=libubsan.so)"
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
.venv-asan/bin/python -m pytest "$PWD/tests" -p no:cacheprovider --ignore="$PWD/tests/test_vision.py" "$@"
