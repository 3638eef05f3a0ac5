"""``hri-intent intent-demo``: the potential-intent detector alone on a scene of real thesis measurements."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from .. import _core
from .._version import __version__
from ..config import FusionConfig, IntentConfig, load_config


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
        yield (
            name,
            expect,
            tables["gaze_distance_m"][gi],
            tables["head_angles"][hi],
            tables["posture_width_px"][pi],
            tables["posture_ratio"][pi],
        )


def _cmd_demo(args: argparse.Namespace) -> int:
    from ..detector import PotentialIntentDetector
    from ..io.feature_tables import bundled_feature_tables_path, load_feature_tables

    cfg = load_config(args.config) if args.config else IntentConfig.for_mode(args.mode)
    if cfg.mode == "thesis" and cfg.fusion.missing == FusionConfig().missing:
        # the thesis's published computation: the weighted mean of what was measured, no face rule (the
        # default mode keeps the default rule: the scene's faces are OpenFace measurements, a face channel)
        cfg = dataclasses.replace(cfg, fusion=dataclasses.replace(cfg.fusion, missing="renormalize"))
    det = PotentialIntentDetector(args.model, cfg)
    tables = load_feature_tables(bundled_feature_tables_path())
    rng = np.random.default_rng(args.seed)
    print(
        f"hri-intent {__version__} demo: potential intent ({cfg.mode} mode; head={cfg.head_pose.representation}, "
        f"posture={cfg.posture.feature}) on a scene assembled from real thesis measurements"
    )
    print(f"{'phase':36s} {'frames':>6s} {'gaze':>5s} {'head':>5s} {'post.':>5s} {'fused':>5s} {'intent':>7s} expected")
    correct = total = 0
    for name, expect, d, angles, width, ratio in _demo_scene(tables, rng, args.frames):
        head = (
            angles
            if cfg.head_pose.representation == "thesis_euler"
            else np.asarray(_core.face_direction_angles_from_thesis(angles))
        )
        posture = width if cfg.posture.feature == "shoulder_width_px" else ratio
        r = det.score_features(head, d, posture)
        frac = float(np.mean(r["potential_intent"]))
        correct += int(np.sum(r["potential_intent"] == expect))
        total += len(d)
        print(
            f"{name:36s} {len(d):6d} {np.mean(r['gaze']):5.2f} {np.mean(r['head']):5.2f} {np.mean(r['posture']):5.2f} "
            f"{np.mean(r['fused']):5.2f} {frac:6.0%} {'yes' if expect else 'no'}"
        )
    print(
        f"frames decided as expected: {correct}/{total} ({correct / total:.1%}); "
        f"gaze threshold {det.gaze_threshold_m:.2f} m, fused threshold {det.intent_threshold:.2f}"
    )
    return 0


def add_parser(sub: argparse._SubParsersAction) -> dict[str, argparse.ArgumentParser]:
    d = sub.add_parser("intent-demo", help="the potential-intent detector alone on a scene of real thesis measurements")
    d.add_argument("--model", type=Path, help="bundle JSON (default: shipped)")
    d.add_argument("--mode", choices=("default", "thesis"), default=IntentConfig().mode)
    d.add_argument("--config", type=Path, help="TOML configuration (overrides --mode)")
    d.add_argument("--frames", type=int, default=50, help="frames per phase")
    d.add_argument("--seed", type=int, default=0)
    d.set_defaults(fn=_cmd_demo)
    return {"intent-demo": d}
