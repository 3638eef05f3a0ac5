"""``hri-intent run`` / ``demo``: the whole system on a source, JSON-lines events out.

Settings come from ``--config`` (the TOML file of :mod:`hri_intent.config`)
or the defaults; a flag given on the command line overrides its key.
"""

from __future__ import annotations

import argparse
import dataclasses
import logging
import sys
import warnings
from pathlib import Path

from .. import ros
from .._config_base import number
from .._version import __version__
from ..config import IntentConfig, SystemConfig, VisionConfig, load_system_config

# flag -> (section field of SystemConfig or None for its own fields, key)
_OVERRIDES = {
    "gate": (None, "gate"),
    "unseen": (None, "person_unseen_s"),
    "engage_after": ("engagement", "engage_after_s"),
    "disengage_after": ("engagement", "disengage_after_s"),
    "touch_timeout": ("behaviour", "touch_timeout_s"),
    "max_faces": ("vision", "max_faces"),
    "workers": ("vision", "workers"),
    "fov_deg": ("vision", "fov_deg"),
    "camera_calib": ("vision", "camera_calib"),
    "refine_landmarks": ("vision", "refine_landmarks"),
    "pose_every": ("vision", "pose_every"),
    "body_every": ("vision", "body_every"),
    "face_tiles": ("vision", "face_tiles"),
    "low_memory": ("vision", "low_memory"),
}


class _DeprecatedAlias(argparse.Action):
    """An old flag spelling: stores into the new one's destination with a DeprecationWarning."""

    def __init__(self, option_strings, dest, new_flag: str, **kw):
        self.new_flag = new_flag
        super().__init__(option_strings, dest, **kw)

    def __call__(self, parser, namespace, values, option_string=None):
        warnings.warn(f"{option_string} is deprecated: use {self.new_flag}", DeprecationWarning, stacklevel=2)
        setattr(namespace, self.dest, values)


log = logging.getLogger("hri_intent")
_NO_DEFAULTS = argparse.Namespace(
    refine_landmarks=None, pose_every=None, body_every=None, face_tiles=None, low_memory=None
)


def _add_run_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--events", type=Path, help="write the JSON-lines events here instead of stdout")
    p.add_argument(
        "--robot",
        choices=("console", "none", "ros"),
        default="console",
        help="robot backend (console logs to stderr; ros: actions and touch on ROS topics, with --ros or --ros2)",
    )
    p.add_argument("--model", type=Path, help="bundle JSON (default: shipped)")
    p.add_argument(
        "--mode", choices=("default", "thesis"), default=IntentConfig().mode, help="potential-intent configuration"
    )
    p.add_argument(
        "--config",
        type=Path,
        help="TOML configuration of every stage (README: Configuration); its [intent] section overrides --mode",
    )
    p.add_argument("--openface", type=Path, help="OpenFace 2 FeatureExtraction CSV for an OpenPose folder")
    p.add_argument(
        "--openface-match",
        choices=("frame", "timestamp"),
        default="frame",
        help="match OpenFace rows to OpenPose frames by frame number or by timestamp (index / --fps)",
    )
    p.add_argument(
        "--fps", type=float, default=30.0, help="frame rate of an OpenPose or image folder (no timestamps there)"
    )
    p.add_argument(
        "--still-s",
        type=float,
        default=3.0,
        help="a still image source plays this many seconds at 30 FPS, as a person standing there (default 3)",
    )
    p.add_argument("--save-video", type=Path, help="write the annotated frames to this video (needs the vision extra)")
    p.add_argument("--show", action="store_true", help="show the annotated frames in a window (needs a display)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr (drawn only on a terminal)")
    p.add_argument(
        "--max-seconds",
        type=float,
        help="stop after this many seconds of the source's time (a camera's: since its first frame), as at its end",
    )
    p.add_argument(
        "--reconnect",
        action="store_true",
        help="a camera that stops delivering is reopened, a ROS image topic that falls silent is waited for "
        "(with backoff, up to 30 s between tries), instead of ending the run",
    )
    o = p.add_argument_group("overrides of the configuration file (default: its value, else the built-in default)")
    o.add_argument(
        "--gate", choices=("intent", "open"), help="open: analyse gestures of everybody seen, whatever their intent"
    )
    o.add_argument("--unseen", type=float, help="seconds unseen before a person has left (the id retires)")
    o.add_argument("--engage-after", type=float, help="seconds of potential intent before a person is engaged")
    o.add_argument("--disengage-after", type=float, help="seconds without it before a person disengages")
    o.add_argument("--touch-timeout", type=float, help="seconds a raised hand waits for the touch sensor")
    o.add_argument("--max-faces", type=int, help="MediaPipe front end: faces (people) looked for per frame")
    o.add_argument(
        "--max-people",
        dest="max_faces",
        type=int,
        action=_DeprecatedAlias,
        new_flag="--max-faces",
        help=argparse.SUPPRESS,
    )
    o.add_argument("--workers", type=int, help="MediaPipe front end: threads")
    o.add_argument("--camera-calib", type=Path, help="camera intrinsics: OpenCV YAML/JSON with camera_matrix")
    o.add_argument("--fov-deg", type=float, help="assumed horizontal field of view without --camera-calib (degrees)")
    add_light_arguments(o, defaults=None)
    ros.add_arguments(p)


def add_light_arguments(g, defaults: VisionConfig | None) -> None:
    """The front end's cost flags (VisionConfig: refine_landmarks, pose_every, body_every, face_tiles, low_memory),
    defaulting to ``defaults``' values, or to None (a flag not given leaves the configuration file's value)."""
    d = defaults or _NO_DEFAULTS
    g.add_argument(
        "--refine-landmarks",
        action=argparse.BooleanOptionalAction,
        default=d.refine_landmarks,
        help="MediaPipe front end: face mesh with iris (eye gaze); --no-refine-landmarks: the gaze is the "
        "head's direction",
    )
    g.add_argument(
        "--pose-every",
        type=int,
        default=d.pose_every,
        help="MediaPipe front end: pose landmarks on every n-th frame (1..4), the last body held between",
    )
    g.add_argument(
        "--body-every",
        type=int,
        default=d.body_every,
        help="MediaPipe front end, several faces: the body (HOG people) detector on every n-th frame; 0: off",
    )
    g.add_argument(
        "--face-tiles",
        action=argparse.BooleanOptionalAction,
        default=d.face_tiles,
        help="MediaPipe front end, several faces: with the body detector, people found by their faces on "
        "tiles of the frame too (small faces)",
    )
    g.add_argument(
        "--low-memory",
        action="store_const",
        const=True,
        default=d.low_memory,
        help="MediaPipe front end, a smaller memory (a 2 GB board): the bodies followed from the body detector "
        "share one pose graph (vision.low_memory; docs: Memory)",
    )


def system_config_from_args(args: argparse.Namespace) -> SystemConfig:
    """The TOML file (or the defaults, in --mode), then every flag that was given."""
    cfg = load_system_config(args.config) if args.config else SystemConfig(intent=IntentConfig.for_mode(args.mode))
    top: dict = {}
    sections: dict[str, dict] = {}
    for flag, (section, key) in _OVERRIDES.items():
        value = getattr(args, flag, None)
        if value is None:
            continue
        value = str(value) if isinstance(value, Path) else value
        (top if section is None else sections.setdefault(section, {}))[key] = value
    for section, values in sections.items():
        top[section] = dataclasses.replace(getattr(cfg, section), **values)
    return dataclasses.replace(cfg, **top).validate()


def _open_events(path: Path | None):
    """The events' stream: the file (an OutputError naming it when it cannot be made) or stdout."""
    from ..observations import OutputError

    if path is None:
        return sys.stdout
    try:
        return path.open("wb", buffering=0)  # each line straight to the file: whole, or taken back
    except OSError as e:
        raise OutputError(f"--events {path}: cannot write there: {e.strerror or e}") from None


def _n(count: int, thing: str) -> str:
    """'1 bad frame', '2 bad frames'."""
    return f"{count} {thing}" + ("" if count == 1 else "s")


def _summary_line(summary: dict, stats, system) -> str:
    kinds = ", ".join(f"{n} {kind}" for kind, n in sorted(stats.bad.items(), key=lambda kv: -kv[1]))
    line = (
        f"{summary['frames']} frames in {summary['wall_s']:.2f} s ({summary['fps']:.1f} FPS); "
        f"{summary['events']} events, {summary['gestures']} gestures, {summary['robot_actions']} robot actions; "
        f"{_n(stats.bad_frames, 'bad frame')}{f' ({kinds})' if kinds else ''}, {stats.dropped} dropped, "
        f"{_n(system.skipped_frames, 'bad stamp')} skipped, {_n(system.time_cuts, 'cut')} in time"
    )
    if stats.faces_failed:
        line += f", {stats.faces_failed} failed OpenFace rows"
    if system.robot_thread.errors or system.robot_thread.dropped:
        line += (
            f"; robot: {_n(system.robot_thread.errors, 'failed call')}, {system.robot_thread.dropped} dropped actions"
        )
    if summary.get("stopped"):
        line += f"; stopped by {summary['stopped']}"
    return line


def _close_robot(robot) -> None:
    close = getattr(robot, "close", None)  # a ROS robot leaves its topics
    if close is not None:
        close()


_MALLOC_ARENAS = 2  # glibc heap arenas of a run (mallopt M_ARENA_MAX)


def _cap_malloc_arenas() -> None:
    """Caps glibc's heap arenas at _MALLOC_ARENAS for this process, before its threads start: MediaPipe's
    graph threads (a pool per graph) each keep an arena of freed buffers otherwise, ~40 MB at four
    people at 640x480 (docs: Memory), at the same frame rate. Not on other C libraries; a
    MALLOC_ARENA_MAX in the environment wins."""
    import ctypes
    import os

    if "MALLOC_ARENA_MAX" in os.environ or not sys.platform.startswith("linux"):
        return
    try:
        libc = ctypes.CDLL("libc.so.6")
    except OSError:  # musl: no glibc arenas
        return
    libc.mallopt(-8, _MALLOC_ARENAS)  # M_ARENA_MAX


def _cmd_run(args: argparse.Namespace) -> int:
    from ..io.sources import open_source
    from ..live.annotate import check_video_outputs
    from ..live.robot import ConsoleRobot, RecordingRobot
    from ..live.runner import JsonLinesWriter, StopSignals, run_system
    from ..live.system import InteractionSystem
    from ..observations import SourceStats
    from ..progress import ProgressBar

    _cap_malloc_arenas()
    check_video_outputs(args.save_video, args.show)  # before the first frame, not after it
    if args.max_seconds is not None:
        number("--max-seconds", args.max_seconds, 0, lo_open=True, unit="seconds")
    number("--still-s", args.still_s, 0, 3600, lo_open=True, unit="seconds")
    source = args.source
    if source is None:  # demo
        source = str(Path(__file__).resolve().parents[1] / "data" / "demo_recording.csv")
        log.info(
            f"hri-intent {__version__} demo: the whole system on {Path(source).name} (real thesis recordings, one "
            "after another: a right wave, a right handshake, a left wave, bows); events on stdout, robot on stderr"
        )
    cfg = system_config_from_args(args)
    robot = (
        ConsoleRobot() if args.robot == "console" else ros.make_robot(args) if args.robot == "ros" else RecordingRobot()
    )
    try:
        system = InteractionSystem(args.model, cfg, robot)
    except BaseException:
        _close_robot(robot)
        raise
    stats = SourceStats(max_bad_in_row=cfg.max_bad_frames)
    out = _open_events(args.events)
    summary = None
    try:
        with StopSignals() as stop:
            if ros.is_source(source):
                opened = ros.open_source(
                    source, stats=stats, vision=cfg.vision, reconnect=args.reconnect, distro=args.ros2_distro
                )
            else:
                opened = open_source(
                    source,
                    fps=args.fps,
                    openface_csv=args.openface,
                    openface_match=args.openface_match,
                    stats=stats,
                    vision=cfg.vision,
                    reconnect=args.reconnect,
                    still_s=args.still_s,
                )
            with opened as frames:
                sinks = ros.make_sinks(args, frames, live=source.isdigit() or ros.is_live(source))
                progress = None if args.no_progress else ProgressBar(lambda: stats.total_frames, "frames")
                lines = JsonLinesWriter(out, str(args.events) if args.events else "stdout")
                try:
                    summary = run_system(
                        system,
                        frames,
                        lines,
                        progress=progress,
                        save_video=args.save_video,
                        show=args.show,
                        sinks=sinks,
                        stop=stop,
                        max_seconds=args.max_seconds,
                    )
                except Exception as e:  # the run finished its outputs; its summary comes before the error
                    summary = getattr(e, "summary", None)
                    raise
    finally:
        if args.events:
            out.close()
        system.close()
        _close_robot(robot)
        if summary is not None:
            log.info(_summary_line(summary, stats, system))
            for e in stats.skipped[:20]:
                log.debug(f"skipped {e}")
    return 0


def add_parser(sub: argparse._SubParsersAction) -> dict[str, argparse.ArgumentParser]:
    r = sub.add_parser("run", help="the whole system on a source: people, intent, gestures, robot behaviour")
    _add_run_arguments(r)
    r.add_argument(
        "--source",
        required=True,
        help="camera index, video file, image folder, OpenPose JSON folder, thesis CSV, "
        "ros:/image_topic, ros2:/image_topic or bag.mcap:/image_topic",
    )
    r.set_defaults(fn=_cmd_run)
    dm = sub.add_parser("demo", help="the whole system on the bundled recording (offline, no arguments)")
    _add_run_arguments(dm)
    dm.set_defaults(fn=_cmd_run, source=None)
    return {"run": r, "demo": dm}
