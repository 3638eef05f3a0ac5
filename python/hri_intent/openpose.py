"""OpenPose ``--write_json`` folders and a tracker that gives people stable ids.

OpenPose writes one JSON file per frame with ``people[]``, each with
``pose_keypoints_2d`` = 25 x (x, y, confidence) for BODY_25, and no identity
across frames (``person_id`` is -1). :class:`PersonTracker` assigns ids by the
position of the upper body, in shoulder widths, greedily nearest first; an id
retires after ``max_unseen_s`` without a match.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .recordings import RecordingError

__all__ = ["OpenPoseFrame", "read_openpose_folder", "PersonTracker", "track_people"]


@dataclass(frozen=True)
class OpenPoseFrame:
    index: int
    t: float  # seconds (index / fps)
    path: str
    people: list[np.ndarray]  # each (25, 3): x_px, y_px, confidence


def _parse(path: Path, data: object) -> list[np.ndarray]:
    if not isinstance(data, dict) or not isinstance(data.get("people"), list):
        raise RecordingError(f"{path}: not an OpenPose frame (no 'people' list)")
    people = []
    for k, person in enumerate(data["people"]):
        kp = person.get("pose_keypoints_2d") if isinstance(person, dict) else None
        if not isinstance(kp, list) or len(kp) != 75:
            raise RecordingError(f"{path}: person {k}: pose_keypoints_2d must hold 75 numbers (BODY_25), got "
                                 f"{len(kp) if isinstance(kp, list) else type(kp).__name__}")
        try:
            a = np.asarray(kp, dtype=np.float64).reshape(25, 3)
        except (TypeError, ValueError):
            raise RecordingError(f"{path}: person {k}: pose_keypoints_2d holds non-numbers") from None
        a[~np.isfinite(a).all(axis=1)] = 0.0  # a non-finite joint counts as missing
        people.append(a)
    return people


def read_openpose_folder(folder: str | Path, fps: float = 10.0, on_error: str = "raise") -> tuple[list[OpenPoseFrame], list[str]]:
    """All ``*.json`` frames of a folder in name order.

    ``on_error="skip"`` skips unreadable files (truncated, garbled, wrong
    schema) and returns their messages; ``"raise"`` raises RecordingError.
    Time is ``frame index / fps`` (OpenPose writes no timestamps).
    """
    root = Path(folder)
    if not root.is_dir():
        raise RecordingError(f"OpenPose folder not found: {root}")
    if not (fps > 0):
        raise RecordingError("fps must be > 0")
    files = sorted(root.glob("*.json"))
    if not files:
        raise RecordingError(f"{root}: no OpenPose *.json files")
    frames, errors = [], []
    for i, f in enumerate(files):
        try:
            try:
                data = json.loads(f.read_text(encoding="utf-8"))
            except (json.JSONDecodeError, UnicodeDecodeError) as e:
                raise RecordingError(f"{f}: not valid JSON: {e}") from None
            frames.append(OpenPoseFrame(i, i / fps, str(f), _parse(f, data)))
        except RecordingError as e:
            if on_error != "skip":
                raise
            errors.append(str(e))
    return frames, errors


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
