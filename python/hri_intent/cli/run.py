"""``hri-intent run`` / ``demo``: the whole system on a source, JSON-lines events out."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .. import ros
from .._version import __version__
from ..config import IntentConfig, load_config


def _add_run_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--events", type=Path, help="write the JSON-lines events here instead of stdout")
    p.add_argument("--robot", choices=("console", "none"), default="console", help="robot backend (console logs to stderr)")
    p.add_argument("--gate", choices=("intent", "open"), default="intent",
                   help="open: analyse gestures of everybody seen, whatever their intent")
    p.add_argument("--model", type=Path, help="bundle JSON (default: shipped)")
    p.add_argument("--mode", choices=("default", "thesis"), default="default", help="potential-intent configuration")
    p.add_argument("--config", type=Path, help="TOML potential-intent configuration (overrides --mode)")
    p.add_argument("--openface", type=Path, help="OpenFace 2 FeatureExtraction CSV for an OpenPose folder")
    p.add_argument("--openface-match", choices=("frame", "timestamp"), default="frame",
                   help="match OpenFace rows to OpenPose frames by frame number or by timestamp (index / --fps)")
    p.add_argument("--fps", type=float, default=30.0, help="frame rate of an OpenPose or image folder (no timestamps there)")
    p.add_argument("--save-video", type=Path, help="write the annotated frames to this video (needs the vision extra)")
    p.add_argument("--show", action="store_true", help="show the annotated frames in a window (needs a display)")
    p.add_argument("--camera-calib", type=Path, help="camera intrinsics: OpenCV YAML/JSON with camera_matrix")
    p.add_argument("--fov-deg", type=float, default=60.0, help="assumed horizontal field of view without --camera-calib")
    p.add_argument("--max-people", type=int, default=2, help="MediaPipe front end: people per frame (faces found)")
    p.add_argument("--workers", type=int, default=2, help="MediaPipe front end: frames processed in parallel (threads)")
    p.add_argument("--touch-timeout", type=float, default=5.0, help="seconds a raised hand waits for the touch sensor")
    p.add_argument("--engage-after", type=float, default=1.0, help="seconds of potential intent before a person is engaged")
    p.add_argument("--disengage-after", type=float, default=1.5, help="seconds without it before a person disengages")
    p.add_argument("--unseen", type=float, default=1.0, help="seconds unseen before a person has left (the id retires)")
    p.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    ros.add_arguments(p)


def _cmd_run(args: argparse.Namespace) -> int:
    from ..live.engagement import EngagementConfig
    from ..live.robot import BehaviourConfig, ConsoleRobot, RecordingRobot
    from ..live.runner import Progress, run_system
    from ..io.sources import open_source
    from ..observations import SourceStats
    from ..live.system import InteractionSystem, SystemConfig

    source = args.source
    if source is None:  # demo
        source = str(Path(__file__).resolve().parents[1] / "data" / "demo_recording.csv")
        print(f"hri-intent {__version__} demo: the whole system on {Path(source).name} (real thesis recordings, one "
              "after another: a right wave, a right handshake, a left wave, bows); events on stdout, robot on stderr",
              file=sys.stderr)
    intent_cfg = load_config(args.config) if args.config else IntentConfig.for_mode(args.mode)
    cfg = SystemConfig(intent=intent_cfg, engagement=EngagementConfig(args.engage_after, args.disengage_after), gate=args.gate,
                       behaviour=BehaviourConfig(touch_timeout_s=args.touch_timeout), person_unseen_s=args.unseen)
    robot = ConsoleRobot() if args.robot == "console" else RecordingRobot()
    system = InteractionSystem(args.model, cfg, robot)
    stats = SourceStats()
    vision = {"max_people": args.max_people, "camera_calib": args.camera_calib, "fov_deg": args.fov_deg,
              "workers": args.workers}
    if ros.is_source(source):
        frames = ros.open_source(source, stats=stats, **vision)
    else:
        frames = open_source(source, fps=args.fps, openface_csv=args.openface, openface_match=args.openface_match,
                             stats=stats, **vision)
    sinks = ros.make_sinks(args, frames, live=source.isdigit() or source.startswith("ros:"))
    out = args.events.open("w", encoding="utf-8") if args.events else sys.stdout
    try:
        progress = None if args.no_progress or not sys.stderr.isatty() else Progress(sys.stderr)
        summary = run_system(system, frames, out, progress=progress, save_video=args.save_video, show=args.show,
                             sinks=sinks)
    finally:
        if args.events:
            out.close()
    skipped = len(stats.skipped)
    print(f"{summary['frames']} frames in {summary['wall_s']:.2f} s ({summary['fps']:.1f} FPS); "
          f"{summary['events']} events, {summary['gestures']} gestures, {summary['robot_actions']} robot actions; "
          f"{skipped} unreadable, {stats.dropped} dropped, {system.skipped_frames} out-of-order frames skipped"
          + (f", {stats.faces_failed} failed OpenFace rows" if stats.faces_failed else ""), file=sys.stderr)
    for e in stats.skipped[:20]:
        print(f"hri-intent: skipped {e}", file=sys.stderr)
    return 0


def add_parser(sub: argparse._SubParsersAction) -> None:
    r = sub.add_parser("run", help="the whole system on a source: people, intent, gestures, robot behaviour")
    _add_run_arguments(r)
    r.add_argument("--source", required=True, help="camera index, video file, image folder, OpenPose JSON folder, thesis CSV, "
                   "ros:/image_topic or bag.mcap:/image_topic")
    r.set_defaults(fn=_cmd_run)


    dm = sub.add_parser("demo", help="the whole system on the bundled recording (offline, no arguments)")
    _add_run_arguments(dm)
    dm.set_defaults(fn=_cmd_run, source=None)
