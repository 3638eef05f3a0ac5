#!/usr/bin/env bash
# The ROS 1 tests (tests/test_ros.py, tests/faults/test_ros_faults.py) against a real roscore, with Debian's
# ROS 1 (rospy 1.15, packaged for /usr/bin/python3 only): installs it with
# apt-get when missing (as root), makes a venv that sees Debian's packages
# (--system-site-packages), installs the project there and runs the tests.
# HRI_INTENT_REQUIRE_ROS=1 turns a missing rospy into a failure, not a skip.
set -euo pipefail
cd "$(dirname "$0")/.."
PKGS=(ros-core python3-rospy python3-rostopic python3-std-msgs python3-sensor-msgs python3-geometry-msgs
      python3-tf2-msgs python3-genpy python3-venv)
if ! command -v roscore >/dev/null || ! /usr/bin/python3 -c "import rospy, genpy, tf2_msgs.msg, sensor_msgs.msg" 2>/dev/null; then
  if [ "$(id -u)" != 0 ]; then
    echo "run_ros_tests: ROS 1 is missing; as root: apt-get install ${PKGS[*]}" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${PKGS[@]}" >/dev/null
fi
/usr/bin/python3 -m venv --system-site-packages .venv-ros
.venv-ros/bin/python -m pip install --quiet --upgrade pip
.venv-ros/bin/python -m pip install --quiet ".[mcap,vision]" pytest  # the bag faults and the image topics beside the rest
export HRI_INTENT_REQUIRE_ROS=1
# The installed package is what is tested (the source sits under python/, off the path).
.venv-ros/bin/python -m pytest "$PWD/tests/test_ros.py" "$PWD/tests/faults/test_ros_faults.py" -p no:cacheprovider "$@"
