"""``hri-intent gestures``: greeting gestures in a recording (potential-intent gate open)."""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

import numpy as np

from ..observations import RecordingError

log = logging.getLogger("hri_intent")


def _load_people(path: Path, fps: float) -> tuple[dict[int, tuple[np.ndarray, np.ndarray]], list[str]]:
    from ..io.openpose import read_openpose_folder
    from ..io.recordings import read_thesis_recording
    from ..live.tracker import track_people

    if path.is_dir():
        frames, errors = read_openpose_folder(path, fps=fps, on_error="skip")
        return track_people(frames), errors
    if path.exists() and path.suffix.lower() != ".csv":
        raise RecordingError(
            f"{path}: `gestures` reads a thesis CSV recording or an OpenPose --write_json folder; "
            f"for a video, camera or image folder use `hri-intent run --source {path} --gate open`"
        )
    rec = read_thesis_recording(path)
    return {0: (rec.time_s, rec.joints)}, []


def _cmd_gestures(args: argparse.Namespace) -> int:
    from ..gestures import GestureConfig, GestureDetector

    people, errors = _load_people(args.recording, args.fps)
    for e in errors:
        log.warning(f"skipped {e}")
    det = GestureDetector(args.model, GestureConfig.thesis() if args.thesis else GestureConfig())
    events = []
    for pid, (t, j) in sorted(people.items()):
        events.extend(det.feed_recording(t, j, person=pid))
    events.sort(key=lambda e: (e.start_s, e.person))
    for e in events:
        if args.json:
            print(json.dumps(e.to_json()))
        else:
            print(
                f"person {e.person}  {e.start_s:7.2f}-{e.end_s:7.2f} s  {e.label:16s} score {e.score:.2f}  "
                f"segments {list(e.segment_labels)}"
            )
    log.info(f"{len(events)} gesture(s), {len(people)} person(s), {len(errors)} unreadable frame file(s)")
    return 0


def add_parser(sub: argparse._SubParsersAction) -> dict[str, argparse.ArgumentParser]:
    g = sub.add_parser("gestures", help="detect greeting gestures in a recording (potential-intent gate open)")
    g.add_argument("recording", type=Path, help="thesis CSV recording or OpenPose --write_json folder")
    g.add_argument("--model", type=Path, help="bundle JSON (default: shipped)")
    g.add_argument("--json", action="store_true", help="one JSON object per line")
    g.add_argument("--fps", type=float, default=10.0, help="frame rate of an OpenPose folder (no timestamps there)")
    g.add_argument("--thesis", action="store_true", help="thesis-compatible pixel gates and 10 FPS timing")
    g.set_defaults(fn=_cmd_gestures)
    return {"gestures": g}
