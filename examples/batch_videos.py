"""Run the live system over every video in a folder and print one summary line per video.

Needs the vision extra (pip install ".[vision]"). Each video gets a fresh
system, so ids and engagement start anew per file.

    python examples/batch_videos.py FOLDER [--json OUT.json]
"""

import argparse
import json
from pathlib import Path

from hri_intent import InteractionSystem, RecordingRobot, open_source

VIDEO_SUFFIXES = {".mp4", ".avi", ".mov", ".mkv", ".webm"}


def summarise(video: Path) -> dict:
    people: set[int] = set()
    engaged: set[int] = set()
    gestures: list[str] = []
    with InteractionSystem(robot=RecordingRobot()) as system, open_source(video) as frames:
        for event in system.run(frames):
            if event["type"] == "person_appeared":
                people.add(event["person"])
            elif event["type"] == "intent_changed" and event["intent"]:
                engaged.add(event["person"])
            elif event["type"] == "gesture":
                gestures.append(event["label"])
    return {"video": video.name, "people": len(people), "engaged": len(engaged), "gestures": gestures}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", type=Path)
    ap.add_argument("--json", type=Path, help="also write the summaries to this file")
    args = ap.parse_args()
    videos = sorted(p for p in args.folder.iterdir() if p.suffix.lower() in VIDEO_SUFFIXES)
    if not videos:
        raise SystemExit(f"{args.folder}: no video ({', '.join(sorted(VIDEO_SUFFIXES))})")
    rows = []
    for video in videos:
        row = summarise(video)
        rows.append(row)
        print(
            f"{row['video']}: {row['people']} people, {row['engaged']} engaged, gestures: {row['gestures'] or 'none'}"
        )
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
