#!/usr/bin/env bash
# The README's "Evaluating gestures" figures: the gesture detector on the
# thesis recordings, leave-one-recording-out, under the standard
# perturbations (3 runs of each random one), in the default and thesis
# modes, plus the synthetic non-gesture scenes. Usage:
#   bash tools/evaluate_gestures.sh [OUT_DIR]   (default: evaluation/)
# Needs the package installed with the train and plots extras
# (pip install ".[train,plots]"); HRI_INTENT=path/to/hri-intent to override.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-evaluation}
hri=${HRI_INTENT:-hri-intent}
data=data/thesis
[ -d "$data" ] || data=../shared/data/thesis
mkdir -p "$out"
dirs=("$data"/hi_rigth_gesture "$data"/handshake_rigth_gesture "$data"/bow_gesture
      "$data"/hi_left_gesture "$data"/handshake_left_gesture "$data"/pray_gesture)
"$hri" evaluate "${dirs[@]}" --standard --repeats 3 --synthetic-negatives --synthetic-gestures \
    --report "$out/default.json" --plots "$out/default" | tee "$out/default.txt"
"$hri" evaluate "${dirs[@]}" --standard --repeats 3 --synthetic-negatives --synthetic-gestures --thesis \
    --report "$out/thesis.json" --plots "$out/thesis" | tee "$out/thesis.txt"
