"""Soak: a long synthetic multi-person stream through the streaming pipeline.

People walk in, stand, wave now and then, and leave, at 30 FPS; up to
--people at a time. Prints resident memory after warm-up and at every tenth
of the run, the events found, and a SHA-256 of the event stream (the same
input must give bit-identical events: run it twice).

    python tools/soak.py [--frames 1000000] [--people 4] [--system]

--system runs the Python InteractionSystem (tracker, events, behaviour)
instead of the core pipeline alone (slower: use fewer frames).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import time

import numpy as np


def rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def skeleton(cx: float, cy: float, wave: float) -> np.ndarray:
    j = np.zeros((25, 3))
    j[:9, 2] = 0.9
    j[0, :2], j[1, :2] = (cx, cy - 60), (cx, cy)
    j[2, :2], j[5, :2], j[8, :2] = (cx - 50, cy), (cx + 50, cy), (cx, cy + 150)
    j[3, :2], j[6, :2] = (cx - 60, cy + 60), (cx + 60, cy + 60)
    j[4, :2] = (cx - 60, cy + 120) if wave < 0 else (cx - 70 + 40 * np.sin(wave), cy - 40)
    j[7, :2] = (cx + 60, cy + 120)
    return j


def chunks(frames: int, people: int, seed: int, chunk: int = 2_000):
    """(t (n,), ids (n, P), joints (n, P, 25, 3)) chunks of one deterministic stream."""
    rng = np.random.default_rng(seed)
    P = people
    # per slot: next id, presence timer, x position, waving phase
    present = np.zeros(P, bool)
    timer = rng.uniform(0, 5, P)
    ids = np.full(P, -1)
    next_id = 0
    for start in range(0, frames, chunk):
        n = min(chunk, frames - start)
        T = (start + np.arange(n)) / 30.0
        pids = np.full((n, P), -1, np.int32)
        J = np.zeros((n, P, 25, 3))
        for f in range(n):
            for k in range(P):
                timer[k] -= 1 / 30
                if timer[k] <= 0:
                    present[k] = not present[k]
                    timer[k] = rng.uniform(3, 20) if present[k] else rng.uniform(1.5, 6)
                    if present[k]:
                        ids[k] = next_id
                        next_id += 1
                if present[k]:
                    t = T[f]
                    wave = (t * 8.0) if (int(t / 4 + k) % 3 == 0) else -1.0
                    pids[f, k] = ids[k]
                    J[f, k] = skeleton(200 + 400 * k, 300, wave)
        yield T, pids, J


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=1_000_000)
    ap.add_argument("--people", type=int, default=4)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--system", action="store_true", help="the Python InteractionSystem around the core")
    args = ap.parse_args()

    from hri_intent import _core
    from hri_intent.config import SystemConfig
    from hri_intent.live.robot import RecordingRobot
    from hri_intent.live.system import InteractionSystem
    from hri_intent.observations import Frame, PersonObservation

    system = InteractionSystem(config=SystemConfig(gate="open"), robot=RecordingRobot())
    pipe = _core.Pipeline(
        system.intent.model, system.gestures.classifier, _core.PipelineConfig(gate_open=True, max_people=args.people)
    )
    digest = hashlib.sha256()
    counts: dict[str, int] = {}
    curve = []
    done = 0
    marks = sorted({min(50_000, args.frames), *range(args.frames // 10, args.frames + 1, max(args.frames // 10, 1))})
    t0 = time.perf_counter()
    for T, pids, J in chunks(args.frames, args.people, args.seed):
        if args.system:
            events = []
            for f in range(len(T)):
                people = tuple(PersonObservation(joints=J[f, k]) for k in range(args.people) if pids[f, k] >= 0)
                events.extend(system.step(Frame(float(T[f]), (1920, 1080), people, done + f)))
        else:
            events = pipe.replay(T, pids, J, finish=False)
            for e in events:
                if e["type"] == "gesture":
                    e["gesture"] = {k: e["gesture"][k] for k in ("model", "start_s", "end_s", "log_likelihoods")}
        for e in events:
            counts[e["type"]] = counts.get(e["type"], 0) + 1
            digest.update(json.dumps(dict(e), sort_keys=True).encode())
        done += len(T)
        while marks and done >= marks[0]:
            marks.pop(0)
            curve.append((done, rss_mb()))
    wall = time.perf_counter() - t0
    active = len(system.people) if args.system else pipe.n_active
    print(
        f"{done} frames, {args.people} people max, {'InteractionSystem' if args.system else 'core Pipeline'}: "
        f"{wall:.1f} s ({done / wall:,.0f} frames/s)"
    )
    print("events:", json.dumps(counts, sort_keys=True))
    print("resident memory (MB) by frame:", ", ".join(f"{n}: {m:.1f}" for n, m in curve))
    warm = next((m for n, m in curve if n >= 50_000), curve[0][1])
    print(f"growth after warm-up: {curve[-1][1] - warm:+.2f} MB; people still tracked: {active}")
    print("sha256 of the events:", digest.hexdigest())
    return 0


if __name__ == "__main__":
    sys.exit(main())
