#!/usr/bin/env bash
# Instructions per person-frame of the potential-intent step (default mode:
# features, head-pose and posture SVC scores, fusion), counted on aarch64
# under qemu-user with the NEON kernels and with the portable ones.
# Method: -singlestep makes every guest instruction its own translation
# block and -d nochain,exec logs every block executed, so the log's line
# count is the number of instructions executed; a run of N frames minus a run
# of none, over N, is the loop's count per frame (loading the models cancels).
# The x86-64 build is counted the same way under qemu-x86_64 -cpu max (it has
# AVX2 + FMA, not AVX-512) to compare the method with native figures.
# Counts, not time: instructions per cycle of a given ARM core are not known here.
# Needs the venv of tools/run_tests.sh and the Debian packages of .ci/run.
set -euo pipefail
cd "$(dirname "$0")/../.."
N=${N:-200}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
.venv/bin/python benchmarks/insn_count/dump_default_models.py >"$work/models.txt"
build() {  # dir, compiler, extra CMake arguments...
  local dir=$1 cxx=$2
  .venv/bin/cmake -S . -B "$dir" -G Ninja -DCMAKE_MAKE_PROGRAM="$PWD/.venv/bin/ninja" -DCMAKE_BUILD_TYPE=Release \
    -DHRI_INTENT_BUILD_PYTHON=OFF "${@:3}" >"$dir.log"
  .venv/bin/cmake --build "$dir" >>"$dir.log"
  "$cxx" -O3 -DNDEBUG -std=gnu++17 -Icpp/include -I/usr/include/eigen3 benchmarks/insn_count/intent_frame.cpp \
    "$dir/libhri_intent_core.a" -o "$dir/intent_frame"
}
build "$work/arm" aarch64-linux-gnu-g++ -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/aarch64-linux-gnu.cmake"
build "$work/x86" g++
insns() {  # emulator command..., program, frames, kernels
  "$@" 2>&1 >/dev/null | grep -c '^Trace'
}
for target in "aarch64:qemu-aarch64 -L /usr/aarch64-linux-gnu:arm" "x86-64:qemu-x86_64 -cpu max:x86"; do
  IFS=: read -r name emu dir <<<"$target"
  for kernels in vector portable; do
    prog=("$work/$dir/intent_frame" "$work/models.txt")
    read -r -a qemu <<<"$emu -singlestep -d nochain,exec"
    used=$("${qemu[@]:0:${#qemu[@]}-3}" "${prog[@]}" 1 "$kernels")
    zero=$("${qemu[@]}" "${prog[@]}" 0 "$kernels" 2>&1 >/dev/null | grep -c '^Trace')
    many=$("${qemu[@]}" "${prog[@]}" "$N" "$kernels" 2>&1 >/dev/null | grep -c '^Trace')
    echo "$name ($used): $(( (many - zero) / N )) instructions per person-frame"
  done
done
