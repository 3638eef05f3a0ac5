"""A one-line progress bar on stderr: done / total, rate and time left.

Drawn only when the stream is a terminal (never into a log file or a pipe);
without a known total it shows the count and the rate.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO

__all__ = ["ProgressBar"]


def _clock(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


class ProgressBar:
    """``total``: the number of steps, a function returning it (a source learns
    its length when it opens) or None; ``unit``: what a step is ("frames")."""

    WIDTH = 24  # characters of the bar

    def __init__(
        self,
        total: int | Callable[[], int | None] | None,
        unit: str,
        stream: TextIO | None = None,
        every_s: float = 0.25,
        force: bool = False,
    ):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = force or bool(getattr(self.stream, "isatty", lambda: False)())
        self._total, self.unit, self.every_s = total, unit, every_s
        self.done = 0
        self._t0 = time.perf_counter()
        self._last = -1.0
        self._drawn = False

    @property
    def total(self) -> int | None:
        t = self._total() if callable(self._total) else self._total
        return t if t is not None and t > 0 else None

    def advance(self, n: int = 1, note: str = "") -> None:
        self.update(self.done + n, note)

    def update(self, done: int, note: str = "", force: bool = False) -> None:
        self.done = done
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self._last < self.every_s:
            return
        self._last = now
        self.stream.write("\r" + self.line(now - self._t0, note) + "\x1b[K")  # \x1b[K: clear to the end of the line
        self.stream.flush()
        self._drawn = True

    def line(self, elapsed_s: float, note: str = "") -> str:
        rate = self.done / elapsed_s if elapsed_s > 0 else 0.0
        total = self.total
        if total is None:
            text = f"{self.done} {self.unit}, {rate:.1f} {self.unit}/s, {_clock(elapsed_s)}"
        else:
            frac = min(self.done / total, 1.0)
            bar = "#" * int(frac * self.WIDTH) + "." * (self.WIDTH - int(frac * self.WIDTH))
            left = (total - self.done) / rate if rate > 0 and self.done < total else 0.0
            text = (
                f"[{bar}] {self.done}/{total} {self.unit} {frac:4.0%}, {rate:.1f} {self.unit}/s, "
                f"{_clock(elapsed_s)} elapsed, ETA {_clock(left) if rate > 0 else '?'}"
            )
        return f"{text}, {note}" if note else text

    def close(self) -> None:
        if self.enabled:
            self.update(self.done, force=True)
            self.stream.write("\n")
            self.stream.flush()
