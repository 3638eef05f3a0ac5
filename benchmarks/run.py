"""Every benchmark in one run: the core against its reference, same process.

    pip install . -Ccmake.define.HRI_INTENT_BENCH_HOOKS=ON   # the C++ timing hooks
    python benchmarks/run.py [--quick] [--json OUT.json]

Rows: name, ours_us, reference_us, ratio (reference / ours), reference (what
was compared). Machines are shared and noisy: quote the ratios, and the
machine this printed.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
os.environ.setdefault("OMP_NUM_THREADS", "1")

import bench_gesture  # noqa: E402
import bench_intent  # noqa: E402
import bench_onecore  # noqa: E402
import bench_system  # noqa: E402
from _timing import require_bench_hooks  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats (a smoke run)")
    ap.add_argument("--json", type=Path, help="write the rows as a JSON list")
    args = ap.parse_args()
    require_bench_hooks()
    rows = (
        bench_intent.run(args.quick)
        + bench_gesture.run(args.quick)
        + bench_system.run(args.quick)
        + bench_onecore.run(args.quick)
    )
    from hri_intent import _core

    print(
        f"{datetime.date.today()}  {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} cores, "
        f"python {platform.python_version()}, core kernels {_core.vector_isa()}; medians"
    )
    print(f"{'name':40s} {'ours_us':>10s} {'ref_us':>11s} {'ratio':>8s}  reference")
    for r in rows:
        o = f"{r['ours_us']:10.2f}" if r["ours_us"] is not None else f"{'-':>10s}"
        ref = f"{r['reference_us']:11.2f}" if r["reference_us"] is not None else f"{'-':>11s}"
        ratio = f"{r['ratio']:8.1f}" if r["ratio"] is not None else f"{'-':>8s}"
        print(f"{r['name']:40s} {o} {ref} {ratio}  {r['reference']}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
