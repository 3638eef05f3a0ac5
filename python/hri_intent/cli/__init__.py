"""Command line: ``hri-intent train | intent-demo | run | demo | gestures | info``.

One module per command, each with ``add_parser(subparsers)``; ``main`` turns
the errors a user can cause (bad files, bad options) into one line and exit 2.
"""

from __future__ import annotations

import argparse
import sys

from .._version import __version__
from ..bundle import BundleError
from ..config import ConfigError
from ..observations import RecordingError
from ..ros import RosUnavailable
from ..vision import VisionUnavailable
from . import gestures, info, intent_demo, run, train

__all__ = ["main"]

COMMANDS = (train, intent_demo, run, gestures, info)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="hri-intent", description="Visual intention of interaction for HRI")
    ap.add_argument("--version", action="version", version=f"hri-intent {__version__}")
    sub = ap.add_subparsers(dest="cmd", required=True)
    for command in COMMANDS:
        command.add_parser(sub)
    args = ap.parse_args(argv)
    try:
        return args.fn(args)
    except BrokenPipeError:  # `hri-intent demo | head`: the reader left
        sys.stderr.close()
        return 0
    except (BundleError, ConfigError, RecordingError, RosUnavailable, VisionUnavailable, FileNotFoundError,
            ValueError) as e:
        print(f"hri-intent: error: {e}", file=sys.stderr)
        return 2

