"""``hri-intent evaluate-footage MANIFEST``: the live system on footage with ground truth
(the manifest format: :mod:`hri_intent.evaluation.footage`)."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from ..config import EngagementConfig, IntentConfig, SystemConfig, VisionConfig, load_config
from .run import _DeprecatedAlias, add_light_arguments


def _cmd(args: argparse.Namespace) -> int:
    from ..evaluation.footage import MirroredFrontEnd, evaluate_manifest
    from ..evaluation.tables import format_footage_table
    from ..live.robot import RecordingRobot
    from ..live.system import InteractionSystem
    from ..vision.calibration import camera_matrix, load_camera_calib
    from ..vision.front_end import MediaPipeFrontEnd
    from ..vision.sources import frame_width, still_frames, video_fps, video_frames

    intent_cfg = load_config(args.config) if args.config else IntentConfig.for_mode(args.mode)
    cfg = SystemConfig(intent=intent_cfg, engagement=EngagementConfig(args.engage_after, args.disengage_after))
    # checked before the first item, not at the first video
    vision = VisionConfig(
        max_faces=args.max_faces,
        workers=args.workers,
        fov_deg=args.fov_deg,
        camera_calib=None if args.camera_calib is None else str(args.camera_calib),
        refine_landmarks=args.refine_landmarks,
        pose_every=args.pose_every,
        body_every=args.body_every,
        face_tiles=args.face_tiles,
        low_memory=bool(args.low_memory),
    ).validate()

    # the intrinsics the front end measures faces with (MediaPipeFrontEnd.intrinsics: the calibration
    # file's, else from the field of view), so that the evaluation places each face where it was seen
    K_file = None if vision.camera_calib is None else load_camera_calib(vision.camera_calib)

    def intrinsics(image_size):
        return K_file if K_file is not None else camera_matrix(image_size, vision.fov_deg)

    def make_system():
        return InteractionSystem(args.model, cfg, RecordingRobot())

    def frames_of(item):  # a fresh front end per item (no tracking state carried over), closed at its end
        def frames():
            fe = MediaPipeFrontEnd(vision)
            if args.mirror:
                fe = MirroredFrontEnd(fe)  # closes the one it wraps
            try:
                yield from (
                    still_frames(item.source, item.still_s, item.still_fps, front_end=fe)
                    if item.still
                    else video_frames(item.source, front_end=fe)
                )
            finally:
                fe.close()

        return frames(), item.still_fps if item.still else video_fps(item.source)

    results, summary = evaluate_manifest(
        args.manifest,
        make_system,
        frames_of,
        min_facing_s=args.min_facing,
        within_s=args.within,
        mirror_width=(lambda item: frame_width(item.source)) if args.mirror else None,
        intrinsics=intrinsics,
    )
    print(format_footage_table(results, summary))
    if args.json:
        clean = {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in summary.items()}
        args.json.write_text(json.dumps({"summary": clean, "items": results}, indent=1), encoding="utf-8")
    return 0


def add_parser(sub: argparse._SubParsersAction) -> dict[str, argparse.ArgumentParser]:
    p = sub.add_parser("evaluate-footage", help="the live system on videos / images with ground truth (a manifest)")
    p.add_argument(
        "manifest",
        type=Path,
        help="JSON manifest: per video or image, the persons' boxes and when they face the camera",
    )
    p.add_argument("--model", type=Path, help="bundle JSON (default: shipped)")
    p.add_argument(
        "--mode", choices=("default", "thesis"), default=IntentConfig().mode, help="potential-intent configuration"
    )
    p.add_argument("--config", type=Path, help="TOML potential-intent configuration (overrides --mode)")
    p.add_argument(
        "--max-faces",
        type=int,
        default=VisionConfig().max_faces,
        help="MediaPipe front end: faces (people) looked for per frame",
    )
    p.add_argument(
        "--max-people",
        dest="max_faces",
        type=int,
        action=_DeprecatedAlias,
        new_flag="--max-faces",
        help=argparse.SUPPRESS,
    )
    p.add_argument("--workers", type=int, default=VisionConfig().workers, help="MediaPipe front end: threads")
    p.add_argument("--camera-calib", type=Path, help="camera intrinsics: OpenCV YAML/JSON with camera_matrix")
    p.add_argument(
        "--fov-deg",
        type=float,
        default=VisionConfig().fov_deg,
        help="assumed horizontal field of view without --camera-calib",
    )
    add_light_arguments(p, VisionConfig())
    p.add_argument(
        "--mirror",
        action="store_true",
        help="see the footage mirrored left-right (its ground truth mirrored too): a robustness check",
    )
    p.add_argument(
        "--engage-after",
        type=float,
        default=EngagementConfig().engage_after_s,
        help="seconds of potential intent before a person is engaged",
    )
    p.add_argument(
        "--disengage-after",
        type=float,
        default=EngagementConfig().disengage_after_s,
        help="seconds without it before a person disengages",
    )
    p.add_argument(
        "--min-facing", type=float, default=1.0, help="a person facing the camera this long (s) should be engaged"
    )
    p.add_argument("--within", type=float, default=2.0, help="... within this many seconds of starting to face it")
    p.add_argument("--json", type=Path, help="also write every result and event to this JSON file")
    p.set_defaults(fn=_cmd)
    return {"evaluate-footage": p}
