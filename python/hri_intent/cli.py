"""Command line: ``hri-intent train | demo | info``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from . import __version__, _core, ros
from .bundle import BundleError, load_bundle, save_bundle
from .config import ConfigError, IntentConfig, load_config
from .recordings import RecordingError
from .vision import VisionUnavailable

__all__ = ["main"]


def _cmd_train(args: argparse.Namespace) -> int:
    from .gesture_training import train_gesture_models
    from .thesis_data import bundled_feature_tables_path, extract_feature_tables, load_feature_tables
    from .training import train_intent_models

    if args.data is None:
        tables = load_feature_tables(bundled_feature_tables_path())
        source = "bundled thesis feature tables"
    else:
        tables = extract_feature_tables(args.data)
        source = str(args.data)
    print(f"training on {source} ...", file=sys.stderr)
    bundle, report = train_intent_models(tables, n_jobs=args.jobs, pooled=not args.no_pooled)
    gestures, gesture_report = train_gesture_models(None, tables, n_jobs=args.jobs)
    bundle["models"]["gestures"] = gestures
    report.update(gesture_report)
    report["data"] = source
    save_bundle(bundle, args.out)
    print(f"wrote {args.out}", file=sys.stderr)
    if args.report:
        Path(args.report).write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
        print(f"wrote {args.report}", file=sys.stderr)
    h, p = report["head_pose"], report["posture"]
    print(f"head_pose: {h['chosen']} cv_accuracy={h['cv_accuracy']:.3f} (fit_headpose15)"
          + (f", {h['cv_accuracy_pooled']:.3f} pooled over all sessions" if "cv_accuracy_pooled" in h else ""))
    print(f"head_pose face_direction: {h['face_direction']['chosen']} cv_accuracy={h['face_direction']['cv_accuracy']:.3f}")
    print(f"posture: {p['chosen']} cv_accuracy={p['cv_accuracy']:.3f}; ratio feature: "
          f"{p['shoulder_width_ratio']['chosen']} cv_accuracy={p['shoulder_width_ratio']['cv_accuracy']:.3f}")
    print(f"gaze threshold: {report['gaze']['threshold_m']:.2f} m; fused threshold: {report['intent']['threshold']:.2f}")
    print(f"segments: {report['segments']['chosen']} cv_accuracy={report['segments']['cv_accuracy']:.3f}; "
          f"geometric (real recordings): {report['segments']['geometric']['chosen']} "
          f"cv_accuracy={report['segments']['geometric']['cv_accuracy']:.3f}; "
          f"HMM bank cv_accuracy={report['hmm']['cv_accuracy']:.3f}")
    return 0


def _demo_scene(tables: dict[str, np.ndarray], rng: np.random.Generator, frames: int):
    """A scripted scene assembled from real thesis measurements, phase by phase:
    (name, expected potential intent, gaze label, head label, posture label)."""
    phases = [
        ("facing the robot, looking at it", True, 1, 1, 1),
        ("looking away, body still facing", False, 0, 0, 1),
        ("turned sideways, not looking", False, 0, 0, 0),
        ("back, looking at the robot again", True, 1, 1, 1),
    ]
    head15 = tables["head_session"] == "fit_headpose15"
    gaze12 = tables["gaze_session"] == "12"
    for name, expect, g, h, p in phases:
        gi = rng.choice(np.where(gaze12 & (tables["gaze_label"] == g))[0], frames)
        hi = rng.choice(np.where(head15 & (tables["head_label"] == h))[0], frames)
        pi = rng.choice(np.where((tables["posture_label"] == p) & np.isfinite(tables["posture_ratio"]))[0], frames)
        yield name, expect, tables["gaze_distance_m"][gi], tables["head_angles"][hi], tables["posture_width_px"][pi], tables["posture_ratio"][pi]


def _cmd_demo(args: argparse.Namespace) -> int:
    from .detector import PotentialIntentDetector
    from .thesis_data import bundled_feature_tables_path, load_feature_tables

    cfg = load_config(args.config) if args.config else IntentConfig.for_mode(args.mode)
    det = PotentialIntentDetector(args.model, cfg)
    tables = load_feature_tables(bundled_feature_tables_path())
    rng = np.random.default_rng(args.seed)
    print(f"hri-intent {__version__} demo: potential intent ({cfg.mode} mode; head={cfg.head_pose.representation}, "
          f"posture={cfg.posture.feature}) on a scene assembled from real thesis measurements")
    print(f"{'phase':36s} {'frames':>6s} {'gaze':>5s} {'head':>5s} {'post.':>5s} {'fused':>5s} {'intent':>7s} expected")
    correct = total = 0
    for name, expect, d, angles, width, ratio in _demo_scene(tables, rng, args.frames):
        head = angles if cfg.head_pose.representation == "thesis_euler" else np.asarray(_core.face_direction_angles_from_thesis(angles))
        posture = width if cfg.posture.feature == "shoulder_width_px" else ratio
        r = det.score_features(head, d, posture)
        frac = float(np.mean(r["potential_intent"]))
        correct += int(np.sum(r["potential_intent"] == expect))
        total += len(d)
        print(f"{name:36s} {len(d):6d} {np.mean(r['gaze']):5.2f} {np.mean(r['head']):5.2f} {np.mean(r['posture']):5.2f} "
              f"{np.mean(r['fused']):5.2f} {frac:6.0%} {'yes' if expect else 'no'}")
    print(f"frames decided as expected: {correct}/{total} ({correct / total:.1%}); "
          f"gaze threshold {det.gaze_threshold_m:.2f} m, fused threshold {det.intent_threshold:.2f}")
    return 0


def _load_people(path: Path, fps: float) -> tuple[dict[int, tuple[np.ndarray, np.ndarray]], list[str]]:
    from .openpose import read_openpose_folder, track_people
    from .recordings import read_thesis_recording

    if path.is_dir():
        frames, errors = read_openpose_folder(path, fps=fps, on_error="skip")
        return track_people(frames), errors
    rec = read_thesis_recording(path)
    return {0: (rec.time_s, rec.joints)}, []


def _cmd_gestures(args: argparse.Namespace) -> int:
    from .gestures import GestureDetector, GestureSettings

    people, errors = _load_people(args.recording, args.fps)
    for e in errors:
        print(f"hri-intent: skipped {e}", file=sys.stderr)
    det = GestureDetector(args.model, GestureSettings.thesis() if args.thesis else GestureSettings())
    events = []
    for pid, (t, j) in sorted(people.items()):
        events.extend(det.feed_recording(t, j, person=pid))
    events.sort(key=lambda e: (e.start_s, e.person))
    for e in events:
        if args.json:
            print(json.dumps(e.to_json()))
        else:
            print(f"person {e.person}  {e.start_s:7.2f}-{e.end_s:7.2f} s  {e.label:16s} score {e.score:.2f}  segments {list(e.segment_labels)}")
    print(f"{len(events)} gesture(s), {len(people)} person(s), {len(errors)} unreadable frame file(s)", file=sys.stderr)
    return 0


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
    from .engagement import EngagementConfig
    from .robot import BehaviourConfig, ConsoleRobot, RecordingRobot
    from .runner import Progress, run_system
    from .sources import SourceStats, open_source
    from .system import InteractionSystem, SystemConfig

    source = args.source
    if source is None:  # demo
        source = str(Path(__file__).resolve().parent / "data" / "demo_recording.csv")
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


def _cmd_info(args: argparse.Namespace) -> int:
    b = load_bundle(args.model)
    raw = b["raw"]
    print(f"bundle {b['path']}: {raw['format']} v{raw['version']}, {raw.get('created_by', '?')}")
    for rep, m in raw["models"]["head_pose"].items():
        print(f"  head_pose.{rep}: {m.get('chosen')} cv_accuracy={m.get('cv_accuracy')}")
    for feat, m in raw["models"]["posture"].items():
        print(f"  posture.{feat}: {m.get('chosen')} cv_accuracy={m.get('cv_accuracy')}")
    print(f"  gaze.threshold_m={b['gaze_threshold_m']}  intent.threshold={b['intent_threshold']}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="hri-intent", description="Visual intention of interaction for HRI")
    ap.add_argument("--version", action="version", version=f"hri-intent {__version__}")
    sub = ap.add_subparsers(dest="cmd", required=True)

    t = sub.add_parser("train", help="train every model from the thesis data into a bundle")
    t.add_argument("--data", type=Path, help="thesis data folder (default: the feature tables shipped with the package)")
    t.add_argument("--out", type=Path, required=True, help="bundle JSON to write")
    t.add_argument("--report", type=Path, help="JSON report with the cross-validation tables")
    t.add_argument("--jobs", type=int, default=-1, help="parallel CV jobs (default: all cores)")
    t.add_argument("--no-pooled", action="store_true", help="skip the pooled-sessions head-pose figure (faster)")
    t.set_defaults(fn=_cmd_train)

    d = sub.add_parser("intent-demo", help="the potential-intent detector alone on a scene of real thesis measurements")
    d.add_argument("--model", type=Path, help="bundle JSON (default: shipped)")
    d.add_argument("--mode", choices=("default", "thesis"), default="default")
    d.add_argument("--config", type=Path, help="TOML configuration (overrides --mode)")
    d.add_argument("--frames", type=int, default=50, help="frames per phase")
    d.add_argument("--seed", type=int, default=0)
    d.set_defaults(fn=_cmd_demo)

    r = sub.add_parser("run", help="the whole system on a source: people, intent, gestures, robot behaviour")
    _add_run_arguments(r)
    r.add_argument("--source", required=True, help="camera index, video file, image folder, OpenPose JSON folder or thesis CSV")
    r.set_defaults(fn=_cmd_run)

    dm = sub.add_parser("demo", help="the whole system on the bundled recording (offline, no arguments)")
    _add_run_arguments(dm)
    dm.set_defaults(fn=_cmd_run, source=None)

    g = sub.add_parser("gestures", help="detect greeting gestures in a recording (potential-intent gate open)")
    g.add_argument("recording", type=Path, help="thesis CSV recording or OpenPose --write_json folder")
    g.add_argument("--model", type=Path, help="bundle JSON (default: shipped)")
    g.add_argument("--json", action="store_true", help="one JSON object per line")
    g.add_argument("--fps", type=float, default=10.0, help="frame rate of an OpenPose folder (no timestamps there)")
    g.add_argument("--thesis", action="store_true", help="thesis-compatible pixel gates and 10 FPS timing")
    g.set_defaults(fn=_cmd_gestures)

    i = sub.add_parser("info", help="describe a model bundle")
    i.add_argument("--model", type=Path)
    i.set_defaults(fn=_cmd_info)

    args = ap.parse_args(argv)
    try:
        return args.fn(args)
    except BrokenPipeError:  # `hri-intent demo | head`: the reader left
        sys.stderr.close()
        return 0
    except (BundleError, ConfigError, RecordingError, ros.RosUnavailable, VisionUnavailable, FileNotFoundError, ValueError) as e:
        print(f"hri-intent: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
