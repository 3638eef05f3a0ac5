"""Replay a recording through the whole system and print its events as JSON lines.

The same lines as ``hri-intent run --source RECORDING --robot none`` writes:
a recording can be a thesis CSV, an OpenPose ``--write_json`` folder, or (with
the vision extra) a video or a folder of images.

    python examples/replay_recording.py [RECORDING]   (default: the bundled demo recording)
"""

import json
import sys
from collections import Counter
from pathlib import Path

import hri_intent
from hri_intent import InteractionSystem, RecordingRobot, open_source

DEMO = Path(hri_intent.__file__).parent / "data" / "demo_recording.csv"


def main() -> None:
    source = sys.argv[1] if len(sys.argv) > 1 else str(DEMO)
    kinds: Counter[str] = Counter()
    with InteractionSystem(robot=RecordingRobot()) as system, open_source(source) as frames:
        for event in system.run(frames):
            kinds[event["type"]] += 1
            print(json.dumps(event.to_dict()))
    print(", ".join(f"{n} {kind}" for kind, n in sorted(kinds.items())), file=sys.stderr)


if __name__ == "__main__":
    main()
