#!/usr/bin/env bash
# The vision extra resolves from PyPI, wheels only, on each platform MediaPipe
# is pinned for (pyproject.toml: 0.10.18 on aarch64 Linux, the newest with a
# wheel there; 0.10.21 elsewhere). uv evaluates the environment markers for
# the target platform; pip would evaluate them for this host. Needs PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
UV=${UV:-.venv/bin/uv}
[ -x "$UV" ] || .venv/bin/python -m pip install --quiet uv
check() {
  local platform=$1 want=$2 out
  out=$("$UV" pip compile pyproject.toml --extra vision --python-platform "$platform" --python-version 3.11 \
    --only-binary :all: --no-header --no-annotate -q)
  grep -qx "mediapipe==$want" <<<"$out" || { echo "vision extra on $platform: not mediapipe==$want"; exit 1; }
  echo "vision extra on $platform resolves: mediapipe $want, $(grep -c '==' <<<"$out") packages, wheels only"
}
check aarch64-manylinux_2_17 0.10.18
check x86_64-manylinux_2_28 0.10.21
