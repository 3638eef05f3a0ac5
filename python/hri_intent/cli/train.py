"""``hri-intent train``: every model from the thesis data into a bundle."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..bundle import save_bundle

def _cmd_train(args: argparse.Namespace) -> int:
    from ..training.gestures import train_gesture_models
    from ..io.feature_tables import bundled_feature_tables_path, load_feature_tables
    from ..training.thesis_data import extract_feature_tables
    from ..training.intent import train_intent_models

    if args.data is None:
        tables = load_feature_tables(bundled_feature_tables_path())
        source = "bundled thesis feature tables"
    else:
        tables = extract_feature_tables(args.data)
        source = str(args.data)
    print(f"training on {source} ...", file=sys.stderr)
    bundle, report = train_intent_models(tables, n_jobs=args.jobs, pooled=not args.no_pooled)
    gestures, gesture_report = train_gesture_models(tables, n_jobs=args.jobs)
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


def add_parser(sub: argparse._SubParsersAction) -> None:
    t = sub.add_parser("train", help="train every model from the thesis data into a bundle")
    t.add_argument("--data", type=Path, help="thesis data folder (default: the feature tables shipped with the package)")
    t.add_argument("--out", type=Path, required=True, help="bundle JSON to write")
    t.add_argument("--report", type=Path, help="JSON report with the cross-validation tables")
    t.add_argument("--jobs", type=int, default=-1, help="parallel CV jobs (default: all cores)")
    t.add_argument("--no-pooled", action="store_true", help="skip the pooled-sessions head-pose figure (faster)")
    t.set_defaults(fn=_cmd_train)
