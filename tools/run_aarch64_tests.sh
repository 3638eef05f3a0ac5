#!/usr/bin/env bash
# The C++ core and its tests cross-compiled for aarch64 and run under
# qemu-user (Debian: g++-aarch64-linux-gnu, qemu-user, libeigen3-dev).
# Checks that the core builds for ARM and that its NEON kernels agree with
# the portable ones there ("vector kernels tested: N" must be >= 1).
# Exits non-zero on any failure. Speed under emulation means nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
# CMake >= 3.20 and ninja: the venv's (tools/run_tests.sh makes it), else the system's.
CMAKE=${CMAKE:-$(command -v "$PWD/.venv/bin/cmake" || command -v cmake)}
CTEST=${CTEST:-$(dirname "$CMAKE")/ctest}
build=$(mktemp -d)
trap 'rm -rf "$build"' EXIT
gen=()
if command -v "$(dirname "$CMAKE")/ninja" >/dev/null; then gen=(-G Ninja -DCMAKE_MAKE_PROGRAM="$(dirname "$CMAKE")/ninja"); fi
"$CMAKE" -S . -B "$build" "${gen[@]}" -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/aarch64-linux-gnu.cmake" \
  -DCMAKE_BUILD_TYPE=Release -DHRI_INTENT_BUILD_PYTHON=OFF -DHRI_INTENT_BUILD_TESTS=ON >"$build/configure.log" ||
  { cat "$build/configure.log"; exit 1; }
"$CMAKE" --build "$build" >"$build/build.log" || { cat "$build/build.log"; exit 1; }
# ELF e_machine (bytes 18-19, little-endian) 0xb7 = EM_AARCH64: really built for ARM
[ "$(od -An -tx1 -j18 -N2 "$build/test_hmm" | tr -d ' \n')" = "b700" ] || { echo "aarch64: test binaries are not aarch64"; exit 1; }
"$CTEST" --test-dir "$build" --output-on-failure
# the kernels' agreement with std::exp, the portable path and the plain recursion
grep -hE " exp: | SVC | HMM bank: " "$build/Testing/Temporary/LastTest.log" | sed 's/^/aarch64 (qemu): /'
line=$(grep -h "vector kernels tested" "$build/Testing/Temporary/LastTest.log")
echo "aarch64 (qemu): $line"
n=$(sed -E 's/.*vector kernels tested: ([0-9]+).*/\1/' <<<"$line")
[ "$n" -ge 1 ] || { echo "aarch64: no vector kernel was tested under qemu"; exit 1; }
