"""Shared timing helper of the benchmark scripts."""

from __future__ import annotations

import statistics
import time


def median_us(fn, number: int, repeat: int) -> float:
    """Median over `repeat` runs of the mean microseconds per call of `number` calls (after one warm-up)."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number * 1e6)
    return statistics.median(times)
