#!/usr/bin/env bash
# `hri-intent demo --ros2` against ROS 2 subscribers that are not ours: a Fast DDS
# one (Debian's libfastrtps-dev 2.9, fastddsgen -typeros2; Fast DDS is ROS 2's
# default middleware) and a Cyclone DDS C one (Debian's cyclonedds-dev 0.10, idlc),
# both built from IDL that Debian's ROS 2 rosidl tools (rosidl-tools: `rosidl
# translate --to idl`) make of the project's hri_msgs / std_msgs .msg files
# (tools/ros2_interop/). Both start before the demo; each must receive the demo's
# events in order (its four gestures) and one IdsList per frame. Every participant
# keeps to the loopback interface: Cyclone DDS through CYCLONEDDS_URI (lo,
# multicast off, the peer 127.0.0.1), Fast DDS through
# tools/ros2_interop/fastdds_loopback.xml (UDPv4 on 127.0.0.1 only, the initial
# peer 127.0.0.1), in a ROS_DOMAIN_ID of the run's own. Then a Fast DDS camera
# (sensor_msgs/Image, rgb8) publishes skimage's astronaut for `run --source
# ros2:/camera/image_raw`, which must engage her (needs the vision extra: skipped,
# and said, without it).
#
# Installs the Debian packages with apt-get when missing (as root). The project's
# Python: HRI_INTENT_PYTHON, else .venv/bin/python (what tools/run_tests.sh made;
# cyclonedds is added when missing), else a new .venv with the ros2 extra.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
PKGS=(libfastrtps-dev fastddsgen cyclonedds-dev cyclonedds-tools rosidl-tools g++ gcc)
if ! dpkg -s "${PKGS[@]}" >/dev/null 2>&1; then
  if [ "$(id -u)" != 0 ]; then
    echo "run_ros2_tests: missing Debian packages; as root: apt-get install ${PKGS[*]}" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${PKGS[@]}" >/dev/null
fi
# absolute: the interop steps run in a work folder of their own
PY=${HRI_INTENT_PYTHON:-$ROOT/.venv/bin/python}
if ! "$PY" -c "import hri_intent" 2>/dev/null; then
  python3 -m venv .venv
  .venv/bin/python -m pip install --quiet ".[ros2]"
  PY=$ROOT/.venv/bin/python
elif ! "$PY" -c "import cyclonedds" 2>/dev/null; then
  "$PY" -m pip install --quiet "cyclonedds==11.0.1"
fi

WORK=$(mktemp -d)
LISTENERS=()
cleanup() {
  for pid in "${LISTENERS[@]}"; do kill "$pid" 2>/dev/null || true; done
  rm -rf "$WORK"
}
trap cleanup EXIT
T=$ROOT/tools/ros2_interop
MSG=$ROOT/python/hri_intent/ros/msg/ros2
cd "$WORK"

# IDL from the .msg files by rosidl; the DDS IDL (pkg::msg::dds_::Name_) for idlc
TYPES=(builtin_interfaces/msg/Time std_msgs/msg/Header std_msgs/msg/String hri_msgs/msg/IdsList sensor_msgs/msg/Image)
for f in "${TYPES[@]}"; do
  pkg=${f%%/*} name=${f##*/}
  mkdir -p "msg/$pkg/msg" "fastdds/$pkg/msg" "cyclone/$pkg/msg"
  cp "$MSG/$pkg/$name.msg" "msg/$pkg/msg/"
  rosidl translate --to idl -o "idl/$pkg" "$pkg" "msg/$pkg:msg/$name.msg" >/dev/null
done
for f in "${TYPES[@]}"; do
  pkg=${f%%/*}
  (cd idl && fastddsgen -cs -typeros2 -replace -I . -d "../fastdds/$pkg/msg" "$f.idl" >/dev/null)
  python3 "$T/dds_idl.py" "idl/$f.idl" "dds_idl/$f.idl"
  idlc -x final -I dds_idl -o "cyclone/$pkg/msg" "dds_idl/$f.idl"
done
fastdds_types() { for f in "$@"; do echo "fastdds/$f.cxx" "fastdds/${f}PubSubTypes.cxx"; done; }
base=(builtin_interfaces/msg/Time std_msgs/msg/Header)
# shellcheck disable=SC2046
g++ -std=c++17 -O1 -I fastdds -o fastdds_listener "$T/fastdds_listener.cpp" \
  $(fastdds_types "${base[@]}" std_msgs/msg/String hri_msgs/msg/IdsList) -lfastrtps -lfastcdr &
# shellcheck disable=SC2046
g++ -std=c++17 -O1 -I fastdds -o fastdds_camera "$T/fastdds_camera.cpp" \
  $(fastdds_types "${base[@]}" sensor_msgs/msg/Image) -lfastrtps -lfastcdr &
gcc -O1 -I cyclone -o cyclone_listener "$T/cyclone_listener.c" cyclone/builtin_interfaces/msg/Time.c \
  cyclone/std_msgs/msg/Header.c cyclone/std_msgs/msg/String.c cyclone/hri_msgs/msg/IdsList.c -lddsc
wait %1 %2

export ROS_DOMAIN_ID=$((100 + RANDOM % 100)) IDLE_S=3
export CYCLONEDDS_URI="<CycloneDDS><Domain Id='any'><General><Interfaces><NetworkInterface name='lo'/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer Address='127.0.0.1'/></Peers></Discovery></Domain></CycloneDDS>"
export FASTRTPS_DEFAULT_PROFILES_FILE=$T/fastdds_loopback.xml
./fastdds_listener >fastdds.out 2>fastdds.err &
LISTENERS+=($!)
./cyclone_listener >cyclone.out 2>cyclone.err &
LISTENERS+=($!)
for out in fastdds.out cyclone.out; do
  for _ in $(seq 100); do grep -q '^ready$' "$out" && break; sleep 0.1; done
  grep -q '^ready$' "$out" || { cat "${out%.out}.err" >&2; echo "run_ros2_tests: ${out%.out} listener did not start" >&2; exit 1; }
done
"$PY" -m hri_intent demo --ros2 --fast --robot none --no-progress --events events.jsonl
frames=$(("$(wc -l <"$ROOT/python/hri_intent/data/demo_recording.csv")" - 1))
passed=0 failed=0
for i in 0 1; do
  name=$([ "$i" = 0 ] && echo "Fast DDS 2.9 subscriber" || echo "Cyclone DDS 0.10 C subscriber")
  out=$([ "$i" = 0 ] && echo fastdds.out || echo cyclone.out)
  wait "${LISTENERS[$i]}" || true
  if python3 "$T/check.py" "$name" "$out" events.jsonl "$frames"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
done
LISTENERS=()

# a Fast DDS camera's images as a source: the astronaut, frontal at about an arm's length, is engaged
if "$PY" -c "import mediapipe, cv2, skimage" 2>/dev/null; then
  "$PY" -c "import sys; from skimage import data; sys.stdout.buffer.write(data.astronaut().tobytes())" >astronaut.rgb
  "$PY" -m hri_intent run --source ros2:/camera/image_raw --robot none --no-progress --events camera.jsonl \
    2>camera.err &
  run_pid=$!
  ./fastdds_camera astronaut.rgb 512 512 40
  if wait "$run_pid" && "$PY" - camera.jsonl <<'PY'; then
import json, sys
events = [json.loads(x) for x in open(sys.argv[1])]
engaged = [e for e in events if e["type"] == "intent_changed" and e["intent"]]
print(f"Fast DDS 2.9 camera -> ros2: source: {len(events)} events, engaged at t = {engaged[0]['t'] if engaged else None}")
sys.exit(0 if engaged else 1)
PY
    passed=$((passed + 1))
  else
    tail -5 camera.err
    echo "Fast DDS 2.9 camera -> ros2: source: FAILED (not engaged)"
    failed=$((failed + 1))
  fi
else
  echo "Fast DDS 2.9 camera -> ros2: source: skipped (the vision extra is not installed in $PY)"
fi
echo "ros2-interop: $passed passed, $failed failed"
[ "$failed" = 0 ]
