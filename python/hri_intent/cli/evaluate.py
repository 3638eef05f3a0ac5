"""``hri-intent evaluate``: the gesture detector on labelled recordings
(leave-one-recording-out) and on synthetic non-gesture scenes."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

__all__ = ["STANDARD_PERTURBATIONS", "add_parser"]

STANDARD_PERTURBATIONS = ("none", "fps=30", "jitter=3", "missing=0.1", "mirror", "crop=hips")


def add_parser(subparsers: argparse._SubParsersAction) -> dict[str, argparse.ArgumentParser]:
    e = subparsers.add_parser(
        "evaluate",
        help="gesture recall / precision on labelled recordings, leave-one-recording-out",
        description="Run the gesture detector over labelled recordings (thesis gesture folders or "
        "--annotations), each with the segment classifier refit without it.",
    )
    e.add_argument(
        "dirs", nargs="*", type=Path, help="thesis gesture folders / recordings (label from the folder name)"
    )
    e.add_argument(
        "--annotations", type=Path, help='JSON {"recordings": [{"path", "label", "repetitions": [[start_s, end_s]]}]}'
    )
    e.add_argument(
        "--perturb",
        action="append",
        metavar="SPEC",
        help="fps=R,jitter=S,missing=F,mirror,crop=hips (any subset; repeat for several runs; default none)",
    )
    e.add_argument(
        "--standard", action="store_true", help="the standard perturbation set: " + " | ".join(STANDARD_PERTURBATIONS)
    )
    e.add_argument("--report", type=Path, help="write the full JSON report here")
    e.add_argument("--plots", type=Path, help="write confusion matrix, timeline and repetition PNGs into this folder")
    e.add_argument(
        "--thesis", action="store_true", help="thesis-compatible detector (published segment table, not refit)"
    )
    e.add_argument(
        "--config", type=Path, help="TOML configuration: the detector's settings from its [gestures] section"
    )
    e.add_argument("--model", type=Path, help="bundle JSON (default: shipped)")
    e.add_argument(
        "--no-loro",
        action="store_true",
        help="test with the bundle as it is (its classifier saw the thesis recordings)",
    )
    e.add_argument("--seed", type=int, default=0, help="seed of the jitter / missing-joint noise")
    e.add_argument("--repeats", type=int, default=1, help="runs of each random perturbation (jitter, missing), pooled")
    e.add_argument(
        "--synthetic-negatives",
        action="store_true",
        help="also: false gestures per minute on synthetic standing / walking / turning (3 px jitter) and "
        "held-out synthetic prays and bows with the hips out of view",
    )
    e.add_argument(
        "--synthetic-gestures",
        action="store_true",
        help="also: the table for synthetic recordings of all six gestures (2 x 10 repetitions each)",
    )
    e.add_argument("--minutes", type=float, default=2.0, help="minutes of each synthetic scene per seed (4 seeds)")
    e.set_defaults(fn=_cmd_evaluate)
    return {"evaluate": e}


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from ..evaluation.gestures import evaluate_recordings
    from ..evaluation.labels import load_labelled
    from ..evaluation.perturb import parse_perturbation
    from ..evaluation.synthetic_sets import (
        synthetic_held_out,
        synthetic_long_waves,
        synthetic_negatives,
        synthetic_recordings,
    )
    from ..evaluation.tables import format_gesture_table, format_latency, format_number

    if not args.dirs and args.annotations is None and not args.synthetic_negatives and not args.synthetic_gestures:
        print(
            "hri-intent: error: give recordings / folders, --annotations, --synthetic-gestures or "
            "--synthetic-negatives",
            file=sys.stderr,
        )
        return 2
    if args.minutes <= 0 or args.repeats < 1:
        print("hri-intent: error: --minutes must be > 0 and --repeats >= 1", file=sys.stderr)
        return 2
    specs = list(STANDARD_PERTURBATIONS) if args.standard else []
    specs += [s for s in (args.perturb or []) if s not in specs]
    perts = [parse_perturbation(s) for s in (specs or ["none"])]
    if args.config is not None and args.thesis:
        print("hri-intent: error: --config and --thesis both choose the detector's settings; give one", file=sys.stderr)
        return 2
    from ..config import load_system_config
    from ..gestures import GestureConfig

    settings = (
        load_system_config(args.config).gestures if args.config else (GestureConfig.thesis() if args.thesis else None)
    )
    try:
        if args.plots is not None:
            from ..evaluation.plots import _pyplot

            _pyplot()  # fail before the work, not after
        report: dict = {}
        recs = []
        if args.dirs or args.annotations is not None:
            recs = load_labelled(args.dirs, args.annotations)
            report = evaluate_recordings(
                recs,
                perts,
                bundle_path=args.model,
                settings=settings,
                loro=not args.no_loro,
                seed=args.seed,
                repeats=args.repeats,
            )
            print(
                f"{report['mode']} mode, "
                f"{'leave-one-recording-out' if report['leave_one_recording_out'] else 'no hold-out'}; "
                f"{len(recs)} recording(s), {args.repeats} run(s) of each random perturbation; recall / precision per "
                "gesture and perturbation (mirror: the same repetitions seen with the other arm):"
            )
            print(format_gesture_table(report))
            print(format_latency(report))
        if args.synthetic_gestures:
            syn = evaluate_recordings(
                synthetic_recordings(),
                perts,
                bundle_path=args.model,
                settings=settings,
                seed=args.seed,
                repeats=args.repeats,
            )
            report["synthetic_gestures"] = syn
            print("synthetic recordings (held-out seeds), recall / precision per gesture and perturbation:")
            print(format_gesture_table(syn))
            long = synthetic_long_waves(bundle_path=args.model, settings=settings)
            report["synthetic_long_waves"] = long
            print(
                "synthetic waves of 6 swing cycles (~8 s), 3 px jitter: recall / precision, latency (s) after the "
                "second swing (median / max)"
            )
            for g in ("wave_right", "wave_left"):
                m = long["per_gesture"][g]
                print(
                    f"  {g:14s} {format_number(m['recall'])} / {format_number(m['precision'])}, "
                    f"{format_number(m['latency_recognisable_s_median'])} / "
                    f"{format_number(m['latency_recognisable_s_max'])}"
                )
        if args.synthetic_negatives:
            neg = synthetic_negatives(minutes=args.minutes, bundle_path=args.model, settings=settings)
            held = synthetic_held_out(bundle_path=args.model, settings=settings)
            report["synthetic_negatives"] = neg
            report["synthetic_held_out"] = held
            print("synthetic non-gesture scenes, 3 px jitter: false gestures per minute")
            for name, r in neg.items():
                print(
                    f"  {name:14s} {r['per_minute']:5.2f}  ({r['false_gestures']} in {r['minutes']:.1f} min"
                    f"{': ' + ', '.join(r['labels']) if r['labels'] else ''})"
                )
            print("held-out synthetic gestures, hips out of view, 3 px jitter: recall / precision")
            for g, m in held["per_gesture"].items():
                if m["repetitions"] or m["events"]:
                    print(
                        f"  {g:14s} {format_number(m['recall'])} / {format_number(m['precision'])}  "
                        f"({m['right']} of {m['repetitions']}, {m['events']} events)"
                    )
        if args.report:
            args.report.write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
            print(f"wrote {args.report}", file=sys.stderr)
        if args.plots is not None and report.get("perturbations"):
            from ..evaluation.plots import write_plots

            for p in write_plots(report, recs, args.plots):
                print(f"wrote {p}", file=sys.stderr)
    except ImportError as e:
        msg = (
            str(e)
            if "pip install" in str(e)
            else f"{e}; evaluate needs the train extra: pip install 'hri_intent[train]'"
        )
        print(f"hri-intent: error: {msg}", file=sys.stderr)
        return 2
    return 0
