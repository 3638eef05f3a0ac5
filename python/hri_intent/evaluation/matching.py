"""Scoring one run: the detector's events on a recording, matched one-to-one to its repetitions.

An event matches the repetition it overlaps most in time (one event per
repetition, the largest overlap first). Latencies (s) run from the
repetition's end and from its recognisable point to the frame at which the
event came out (negative: reported before the end).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .synth import Repetition

__all__ = ["Event", "run_detector", "match_events", "score_matches"]


@dataclass
class Event:
    label: str
    start_s: float
    end_s: float
    emitted_s: float  # time of the frame after which the detector reported it
    score: float

    def to_json(self) -> dict:
        return {k: (round(v, 3) if isinstance(v, float) else v) for k, v in self.__dict__.items()}


def run_detector(detector, t: np.ndarray, joints: np.ndarray) -> list[Event]:
    """Feed a recording frame by frame (one person), then flush at its end."""
    out = []
    for k in range(len(t)):
        for e in detector.feed(0, float(t[k]), joints[k]):
            out.append(Event(e.label, e.start_s, e.end_s, float(t[k]), e.score))
    for e in detector.flush(0):
        out.append(Event(e.label, e.start_s, e.end_s, float(t[-1]), e.score))
    return out


def match_events(reps: list[Repetition], events: list[Event]) -> list[tuple[int | None, int | None]]:
    """One-to-one (repetition index, event index) pairs by largest time
    overlap; unmatched repetitions get (i, None), unmatched events (None, j)."""
    pairs = []
    for i, r in enumerate(reps):
        for j, e in enumerate(events):
            ov = min(r.end_s, e.end_s) - max(r.start_s, e.start_s)
            if ov > 0:
                pairs.append((ov, i, j))
    used_r, used_e, out = set(), set(), []
    for _, i, j in sorted(pairs, reverse=True):
        if i not in used_r and j not in used_e:
            used_r.add(i)
            used_e.add(j)
            out.append((i, j))
    out += [(i, None) for i in range(len(reps)) if i not in used_r]
    out += [(None, j) for j in range(len(events)) if j not in used_e]
    return out


def score_matches(reps: list[Repetition], events: list[Event]) -> list[dict]:
    """Per matched pair, unmatched repetition and unmatched event: labels, times and latencies."""
    out = []
    for i, j in match_events(reps, events):
        r = reps[i] if i is not None else None
        e = events[j] if j is not None else None
        out.append(
            {
                "true": r.label if r else None,
                "label": e.label if e else None,
                "repetition": [round(r.start_s, 3), round(r.end_s, 3)] if r else None,
                "event": e.to_json() if e else None,
                "latency_end_s": round(e.emitted_s - r.end_s, 3) if r and e else None,
                "latency_recognisable_s": round(e.emitted_s - r.recognisable_s, 3) if r and e else None,
            }
        )
    return out
