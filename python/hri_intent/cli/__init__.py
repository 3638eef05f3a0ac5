"""Command line: ``hri-intent train | intent-demo | run | demo | gestures | info | evaluate | evaluate-footage |
config``.

One module per command, each with ``add_parser(subparsers)``; ``main`` turns
the errors a user can cause (bad files, bad options, a missing extra) into one
line and exit 2. Messages go to the logger ``hri_intent`` on stderr (``-v``:
debug, with MediaPipe's own log lines; ``-q``: warnings and errors only);
results and events go to stdout.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys

from .._version import __version__
from ..bundle import BundleError
from ..config import ConfigError
from ..extras import ExtraUnavailable
from ..observations import OutputError, RecordingError
from . import config_cmd, evaluate, evaluate_footage, gestures, info, intent_demo, run, train

__all__ = ["main"]

COMMANDS = (train, intent_demo, run, gestures, info, evaluate, evaluate_footage, config_cmd)
log = logging.getLogger("hri_intent")


class _Formatter(logging.Formatter):
    """Information as is; warnings and errors as ``hri-intent: error: ...``."""

    def format(self, record: logging.LogRecord) -> str:
        msg = super().format(record)
        return msg if record.levelno < logging.WARNING else f"hri-intent: {record.levelname.lower()}: {msg}"


def _setup_logging(verbose: int, quiet: bool) -> logging.Handler:
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(_Formatter("%(message)s"))
    log.addHandler(handler)
    log.setLevel(logging.WARNING if quiet else logging.DEBUG if verbose else logging.INFO)
    log.propagate = False
    return handler


def _silence_native_stderr() -> None:
    """Send native libraries' own writes to file descriptor 2 (MediaPipe's absl
    and TensorFlow Lite lines, which no setting of mediapipe 0.10.21 turns off,
    some printed while its graphs close at exit) to /dev/null for the rest of
    the process; Python's ``sys.stderr`` moves to a duplicate of the real
    stderr, so messages, tracebacks and the progress bar still show. Only when
    ``sys.stderr`` is fd 2 (not when a test captures it); ``-v`` skips this."""
    try:
        if sys.stderr.fileno() != 2:
            return
    except (AttributeError, OSError, ValueError):
        return
    sys.stderr.flush()
    real = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 2)
    os.close(devnull)
    sys.stderr = open(real, "w", buffering=1, encoding=sys.stderr.encoding or "utf-8", errors="backslashreplace")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="hri-intent", description="Visual intention of interaction for HRI")
    ap.add_argument("--version", action="version", version=f"hri-intent {__version__}")
    ap.add_argument(
        "-v",
        "--verbose",
        action="count",
        default=0,
        help="debug messages, and MediaPipe's / TensorFlow Lite's own log lines",
    )
    ap.add_argument("-q", "--quiet", action="store_true", help="only warnings and errors on stderr")
    sub = ap.add_subparsers(dest="cmd", required=True)
    parsers = {}
    for command in COMMANDS:
        parsers.update(command.add_parser(sub))
    args, unknown = ap.parse_known_args(argv)
    if unknown:  # the subcommand's own usage, not the top-level one
        parsers[args.cmd].error(f"unrecognized arguments: {' '.join(unknown)}")
    if not args.verbose:
        _silence_native_stderr()
    handler = _setup_logging(args.verbose, args.quiet)
    try:
        return _run(args)
    finally:
        log.removeHandler(handler)


def _run(args: argparse.Namespace) -> int:
    try:
        return args.fn(args)
    except BrokenPipeError:  # `hri-intent demo | head`: the reader left
        sys.stderr.close()
        return 0
    except (
        BundleError,
        ConfigError,
        RecordingError,
        OutputError,
        ExtraUnavailable,
        FileNotFoundError,
        ValueError,
    ) as e:
        log.error(str(e))
        return 2
    except KeyboardInterrupt:
        log.error("interrupted")
        return 130
    except Exception as e:  # a bug, not a user error: one line, the traceback with -v
        log.debug("traceback", exc_info=True)
        log.error(f"unexpected {type(e).__name__}: {e} (run with -v for the traceback)")
        return 1
