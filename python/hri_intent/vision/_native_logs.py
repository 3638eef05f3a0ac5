"""MediaPipe's and TensorFlow Lite's own log lines kept off the terminal.

mediapipe 0.10.21 writes absl lines (``W0000 00:00:... inference_feedback_manager.cc:114] ...``) and
TensorFlow Lite lines (``INFO: Created TensorFlow Lite XNNPACK delegate for CPU.``) straight to file
descriptor 2 from its C++ threads; no environment variable or Python setting turns them off. So before
mediapipe is first imported (:func:`filter_native_logs`, called by the front end), file descriptor 2
becomes a pipe whose reader thread passes every line on to the real stderr except those native log
lines (errors, ``E``/``F`` lines, still pass). Python's ``sys.stderr``, when it is file descriptor 2,
moves to a duplicate of the real stderr first, so Python's messages, tracebacks and progress bars are
never delayed or filtered. At exit the real stderr is put back (so a fatal error's message is never
lost): a front end left open until then may print its lines as it closes, so close it (a ``with``
block). ``HRI_INTENT_NATIVE_LOGS=1`` (or ``hri-intent -v``) lets everything through.
"""

from __future__ import annotations

import atexit
import os
import re
import sys
import threading

__all__ = ["filter_native_logs", "NATIVE_LOG_LINE"]

# absl / glog "W0000 00:00:1797727758.191164    5355 file.cc:114] ..." (info and warning) and TensorFlow
# Lite's "INFO: ..." / "WARNING: ..." (its XNNPACK delegate; absl's "before InitializeLog" notice)
NATIVE_LOG_LINE = re.compile(rb"^(?:[IW]\d{4} [\d:.]+ +\d+ [^\]]+\] |(?:INFO|WARNING): )")
_PREFIX = re.compile(rb"^(?:[IW][\d :.]*|I|IN|INF|INFO|INFO:|W|WA|WAR|WARN|WARNI|WARNIN|WARNING|WARNING:)$")

_installed = False
_lock = threading.Lock()


def filter_native_logs() -> bool:
    """Install the filter (once per process; see the module docstring). False when it is not installed:
    ``HRI_INTENT_NATIVE_LOGS=1``, or file descriptor 2 cannot be duplicated."""
    global _installed
    with _lock:
        if _installed:
            return True
        if os.environ.get("HRI_INTENT_NATIVE_LOGS") == "1":
            return False
        try:
            real = os.dup(2)
        except OSError:
            return False
        try:
            if sys.stderr is not None and sys.stderr.fileno() == 2:
                sys.stderr.flush()
                sys.stderr = open(  # noqa: SIM115 - the process's stderr from now on
                    os.dup(real), "w", buffering=1, encoding=sys.stderr.encoding or "utf-8", errors="backslashreplace"
                )
        except (AttributeError, OSError, ValueError):
            pass  # a captured sys.stderr (a test's, an IDE's): its writes never reached descriptor 2
        r, w = os.pipe()
        os.dup2(w, 2)
        os.close(w)
        reader = threading.Thread(target=_forward, args=(r, real), name="hri-intent native logs", daemon=True)
        reader.start()
        atexit.register(_restore, real, reader)
        _installed = True
        return True


def _forward(r: int, real: int) -> None:
    """Copy the pipe to the real stderr, whole lines at a time, dropping native log lines; a partial line
    that cannot be the start of one (a progress bar's ``\\r``) goes on at once."""
    pending = b""
    while True:
        try:
            chunk = os.read(r, 65536)
        except OSError:
            break
        if not chunk:
            break
        *lines, pending = (pending + chunk).split(b"\n")
        out = b"".join(line + b"\n" for line in lines if not NATIVE_LOG_LINE.match(line))
        if pending and not _PREFIX.match(pending) and not NATIVE_LOG_LINE.match(pending):
            out, pending = out + pending, b""
        if out:
            try:
                os.write(real, out)
            except OSError:
                pass
    if pending and not NATIVE_LOG_LINE.match(pending):
        try:
            os.write(real, pending)
        except OSError:
            pass
    os.close(r)


def _restore(real: int, reader: threading.Thread) -> None:
    """At exit: descriptor 2 is the real stderr again (the pipe ends, its last lines forwarded)."""
    try:
        sys.stderr.flush()
    except (AttributeError, OSError, ValueError):
        pass
    os.dup2(real, 2)
    reader.join(timeout=1.0)
