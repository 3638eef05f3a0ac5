"""``hri-intent info``: describe a model bundle."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..bundle import load_bundle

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


def add_parser(sub: argparse._SubParsersAction) -> None:
    i = sub.add_parser("info", help="describe a model bundle")
    i.add_argument("--model", type=Path)
    i.set_defaults(fn=_cmd_info)
