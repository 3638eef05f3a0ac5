"""Shared timing helper of the benchmark scripts."""

from __future__ import annotations

import statistics
import time

BENCH_HOOKS_BUILD = "pip install . -Ccmake.define.HRI_INTENT_BENCH_HOOKS=ON"


def require_bench_hooks() -> None:
    """Exit with one line if the installed core was built without its C++ timing hooks (the wheel's default)."""
    from hri_intent import _core

    missing = [h for h in ("_bench_intent_person", "_bench_gesture_classify") if not hasattr(_core, h)]
    if missing:
        raise SystemExit(f"benchmarks: hri_intent._core has no {', '.join(missing)}; rebuild with: {BENCH_HOOKS_BUILD}")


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
