"""``hri-intent info``: every model of a bundle, figures to 3 decimals."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..bundle import load_bundle


def _number(v: Any) -> str:
    return f"{v:.3f}" if isinstance(v, float) else str(v)


def _classifier(m: dict[str, Any]) -> str:
    c = m.get("classifier", {})
    if c.get("type") == "svc":
        text = (
            f"SVC (RBF) C={float(c['C']):g} gamma={float(c['gamma']):g}, "
            f"{len(c['support_vectors'])} support vectors, classes {c['classes']}"
        )
    else:
        text = f"KNN k={c.get('k')}, {len(c.get('X', []))} training points, classes {sorted(set(c.get('labels', [])))}"
    if "cv_accuracy" in m:
        text += f", 5-fold CV accuracy {_number(float(m['cv_accuracy']))}"
    return text


def _cmd_info(args: argparse.Namespace) -> int:
    b = load_bundle(args.model)
    raw = b["raw"]
    models = raw["models"]
    print(
        f"bundle {b['path']}: {raw['format']} v{raw['version']}, {raw.get('created_by', '?')}, "
        f"created {raw.get('created_utc', '?')}"
    )
    for rep, m in models["head_pose"].items():
        print(f"  head_pose.{rep}: {_classifier(m)}")
    for feat, m in models["posture"].items():
        print(f"  posture.{feat}: {_classifier(m)}")
    print(f"  gaze.threshold_m={b['gaze_threshold_m']:.3f} (eye-gaze distance on the robot's plane, m)")
    print(f"  intent.threshold={b['intent_threshold']:.3f} (fused score)")
    g = models.get("gestures")
    if g is None:
        print("  gestures: none")
        return 0
    for key in ("segment_classifier", "segment_classifier_geometric"):
        if key in g:
            print(f"  gestures.{key} ({g[key].get('angles', '?')} angles): {_classifier(g[key])}")
    for name, h in g["hmm"].items():
        print(
            f"  gestures.hmm.{name}: discrete HMM, {len(h['startprob'])} states, {len(h['emissionprob'][0])} symbols, "
            f"{h.get('n_sequences', '?')} training sequences"
        )
    return 0


def add_parser(sub: argparse._SubParsersAction) -> dict[str, argparse.ArgumentParser]:
    i = sub.add_parser("info", help="list every model of a bundle")
    i.add_argument("--model", type=Path, help="bundle JSON (default: shipped)")
    i.set_defaults(fn=_cmd_info)
    return {"info": i}
