"""``hri-intent train``: every model from the thesis data into a bundle
(needs the ``train`` extra; ``--plots`` the ``plots`` extra)."""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

from ..bundle import save_bundle
from ..extras import require

log = logging.getLogger("hri_intent")


def _cmd_train(args: argparse.Namespace) -> int:
    require("train", "sklearn", "hmmlearn", what="hri-intent train")
    if args.plots is not None:
        require("plots", "matplotlib", what="hri-intent train --plots")
        args.plots.mkdir(parents=True, exist_ok=True)
    for flag, path in (("--out", args.out), ("--report", args.report)):
        if path is not None and not path.resolve().parent.is_dir():  # fail now, not after the training
            raise ValueError(f"{flag} {path}: the folder {path.resolve().parent} does not exist")

    from ..io.feature_tables import bundled_feature_tables_path, load_feature_tables
    from ..progress import ProgressBar
    from ..training.gestures import train_gesture_models
    from ..training.intent import train_intent_models
    from ..training.model_selection import GRID_CELLS
    from ..training.thesis_data import extract_feature_tables

    if args.data is None:
        tables = load_feature_tables(bundled_feature_tables_path())
        source = "bundled thesis feature tables"
    else:
        tables = extract_feature_tables(args.data)
        source = str(args.data)
    log.info(f"training on {source} ...")
    # 6 grids (head pose x 2 representations, posture x 2 features, segments x 2),
    # the 2 pooled head-pose figures, the HMM cross-validation
    bar = ProgressBar(6 * GRID_CELLS + (0 if args.no_pooled else 2) + 1, "cross-validations")
    try:
        bundle, report = train_intent_models(tables, n_jobs=args.jobs, pooled=not args.no_pooled, progress=bar.advance)
        gestures, gesture_report = train_gesture_models(tables, n_jobs=args.jobs, progress=bar.advance)
    finally:
        bar.close()
    bundle["models"]["gestures"] = gestures
    report.update(gesture_report)
    report["data"] = source
    save_bundle(bundle, args.out)
    log.info(f"wrote {args.out}")
    if args.report:
        Path(args.report).write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
        log.info(f"wrote {args.report}")
    if args.plots is not None:
        from ..training.plots import write_plots

        for path in write_plots(report, args.plots):
            log.info(f"wrote {path}")
    h, p = report["head_pose"], report["posture"]
    print(
        f"head_pose: {h['chosen']} cv_accuracy={h['cv_accuracy']:.3f} (fit_headpose15)"
        + (f", {h['cv_accuracy_pooled']:.3f} pooled over all sessions" if "cv_accuracy_pooled" in h else "")
    )
    print(
        f"head_pose face_direction: {h['face_direction']['chosen']} "
        f"cv_accuracy={h['face_direction']['cv_accuracy']:.3f}"
    )
    print(
        f"posture: {p['chosen']} cv_accuracy={p['cv_accuracy']:.3f}; ratio feature: "
        f"{p['shoulder_width_ratio']['chosen']} cv_accuracy={p['shoulder_width_ratio']['cv_accuracy']:.3f}"
    )
    print(
        f"gaze threshold: {report['gaze']['threshold_m']:.2f} m; fused threshold: {report['intent']['threshold']:.2f}"
    )
    print(
        f"segments: {report['segments']['chosen']} cv_accuracy={report['segments']['cv_accuracy']:.3f}; "
        f"geometric (real recordings): {report['segments']['geometric']['chosen']} "
        f"cv_accuracy={report['segments']['geometric']['cv_accuracy']:.3f}; "
        f"HMM bank cv_accuracy={report['hmm']['cv_accuracy']:.3f}"
    )
    return 0


def add_parser(sub: argparse._SubParsersAction) -> dict[str, argparse.ArgumentParser]:
    t = sub.add_parser("train", help="train every model from the thesis data into a bundle (the train extra)")
    t.add_argument(
        "--data", type=Path, help="thesis data folder (default: the feature tables shipped with the package)"
    )
    t.add_argument("--out", type=Path, required=True, help="bundle JSON to write")
    t.add_argument("--report", type=Path, help="JSON report with the cross-validation tables")
    t.add_argument(
        "--plots",
        type=Path,
        metavar="DIR",
        help="write the thesis's figures here as PNG: CV grids, Bayes histograms, confusion matrices (the plots extra)",
    )
    t.add_argument("--jobs", type=int, default=-1, help="parallel CV jobs (default: all cores)")
    t.add_argument("--no-pooled", action="store_true", help="skip the pooled-sessions head-pose figure (faster)")
    t.set_defaults(fn=_cmd_train)
    return {"train": t}
