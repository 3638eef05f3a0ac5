"""What a ROS 2 subscriber of tools/run_ros2_tests.sh printed, against the demo's events file.

    python check.py NAME LISTENER_OUTPUT EVENTS.jsonl FRAMES

Passes (exit 0) when the subscriber received every event in order (the demo's four
gestures among them) and one IdsList per frame on /humans/persons/tracked.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

GESTURES = ["wave_right", "handshake_right", "wave_left", "bow"]


def main(name: str, output: Path, events: Path, frames: int) -> int:
    lines = output.read_text().splitlines()
    got = [x[len("events ") :] for x in lines if x.startswith("events ")]
    tracked = [x for x in lines if x.startswith("tracked")]
    expect = events.read_text().splitlines()
    gestures = [e["label"] for e in map(json.loads, got) if e["type"] == "gesture"]
    problems = []
    if got != expect:
        problems.append(f"{len(got)} events of {len(expect)}, or out of order")
    if gestures != GESTURES:
        problems.append(f"gestures {gestures}")
    if len(tracked) != frames:
        problems.append(f"{len(tracked)} IdsList on /humans/persons/tracked, not {frames}")
    if problems:
        print(f"{name}: FAILED: {'; '.join(problems)}")
        return 1
    print(f"{name}: {len(got)} events in order (gestures {', '.join(gestures)}), {len(tracked)} tracked IdsList")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3]), int(sys.argv[4])))
