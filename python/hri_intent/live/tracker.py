"""A tracker that gives skeletons stable person ids across frames.

:class:`PersonTracker` assigns ids by the position of the upper body, in
shoulder widths, greedily nearest first; an id retires after ``max_unseen_s``
without a match.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..io.openpose import OpenPoseFrame

__all__ = ["PersonTracker", "track_people"]


def _anchor(j: np.ndarray) -> tuple[tuple[float, float] | None, float]:
    """Upper-body centre (px) and shoulder width (px) of one skeleton
    (plain floats: this runs per person and frame, numpy's call overhead
    would dominate)."""
    pts = {}
    for i in (0, 1, 2, 5, 8):
        x, y = float(j[i, 0]), float(j[i, 1])
        # missing: (0, 0), non-finite or absurd positions
        if not (x == 0.0 and y == 0.0) and abs(x) < 1e7 and abs(y) < 1e7:
            pts[i] = (x, y)
    if not pts:
        return None, float("nan")
    cx = sum(p[0] for p in pts.values()) / len(pts)
    cy = sum(p[1] for p in pts.values()) / len(pts)
    width = math.hypot(pts[2][0] - pts[5][0], pts[2][1] - pts[5][1]) if 2 in pts and 5 in pts else float("nan")
    return (cx, cy), width


@dataclass
class _Track:
    pid: int
    centre: tuple[float, float]  # px
    width: float  # px, NaN unknown
    last_t: float


@dataclass
class PersonTracker:
    """Greedy nearest-first assignment of skeletons to person ids."""

    max_jump_bw: float = 1.5  # largest move between frames, in shoulder widths
    max_unseen_s: float = 1.0  # an id retires after this long unseen (s)
    fallback_width_px: float = 80.0  # the scale when neither skeleton shows both shoulders (px)
    _tracks: list[_Track] = field(default_factory=list)
    _next: int = 0

    def active_ids(self) -> set[int]:
        """Ids not yet retired (as of the last update)."""
        return {tr.pid for tr in self._tracks}

    def update(self, t: float, people: list[np.ndarray]) -> list[int]:
        """Ids for this frame's people (same order); -1 for a skeleton with no usable joint."""
        self._tracks = [tr for tr in self._tracks if t - tr.last_t <= self.max_unseen_s]
        anchors = [_anchor(p) for p in people]
        pairs = []
        for i, (c, w) in enumerate(anchors):
            if c is None:
                continue
            for k, tr in enumerate(self._tracks):
                known = [v for v in (w, tr.width) if not math.isnan(v)]
                scale = sum(known) / len(known) if known else self.fallback_width_px  # mean of the known widths
                if not scale > 0:
                    continue
                d = math.hypot(c[0] - tr.centre[0], c[1] - tr.centre[1]) / scale
                if d <= self.max_jump_bw:
                    pairs.append((d, i, k))
        ids = [-1] * len(people)
        used_tracks = set()
        for d, i, k in sorted(pairs):
            if ids[i] >= 0 or k in used_tracks:
                continue
            ids[i] = self._tracks[k].pid
            used_tracks.add(k)
        for i, (c, w) in enumerate(anchors):
            if c is None:
                continue
            if ids[i] < 0:
                ids[i] = self._next
                self._next += 1
                self._tracks.append(_Track(ids[i], c, w, t))
            else:
                tr = next(tr for tr in self._tracks if tr.pid == ids[i])
                tr.centre, tr.last_t = c, t
                if not math.isnan(w):
                    tr.width = w if math.isnan(tr.width) else 0.8 * tr.width + 0.2 * w
        return ids


def track_people(frames: list[OpenPoseFrame], tracker: PersonTracker | None = None) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Per person id: (times (n,), joints (n, 25, 3)) over the frames it was seen in."""
    tr = tracker or PersonTracker()
    per: dict[int, tuple[list[float], list[np.ndarray]]] = {}
    for f in frames:
        for pid, j in zip(tr.update(f.t, f.people), f.people):
            if pid < 0:
                continue
            ts, js = per.setdefault(pid, ([], []))
            ts.append(f.t)
            js.append(j)
    return {pid: (np.asarray(ts), np.stack(js)) for pid, (ts, js) in per.items()}
