"""A tracker that gives skeletons stable person ids across frames.

:class:`PersonTracker` assigns ids by the position of the upper body, in
shoulder widths (or 0.6 torso lengths, for a body in profile) from where its
velocity predicts it, and, when the frame's image is given, by the colour of
the torso (a hue-saturation histogram): the cost of a pair is the distance in
shoulder widths (a move of at most ``max_jump_bw``, more for a track unseen for
a while: it may have walked on behind someone) plus ``appearance_weight`` times
the Bhattacharyya distance of the histograms (a cost, not a gate: an occluded
torso shows the colours of whoever is in front). Pairs are taken greedily, cheapest first; an id retires
after ``max_unseen_s`` without a match, and for ``reid_window_s`` after that a new
skeleton whose torso's colours are those of one of the id's last views (``reid_views``, ``reid_view_interval_s``
apart) and whose size is the id's gets it back (the person returned). A scene cut (the frame's thumbnail
changes its grey-level histogram at once) retires every id: nobody walks
through a cut.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..body25 import Joint, present
from ..config import SystemConfig
from ..io.openpose import OpenPoseFrame
from ..vision.geometry import same_body  # noqa: F401 (re-exported: one body found twice)
from ..vision.scene import SCENE_CUT_DISTANCE, bhattacharyya_distance, is_scene_cut, scene_signature

__all__ = ["PersonTracker", "track_people", "torso_histogram", "scene_signature", "bhattacharyya_distance", "same_body"]

# The joints whose mean is a skeleton's position (the upper body's centre)
_ANCHOR_JOINTS = (Joint.NOSE, Joint.NECK, Joint.R_SHOULDER, Joint.L_SHOULDER, Joint.MID_HIP)


def _anchor(j: np.ndarray) -> tuple[tuple[float, float] | None, float]:
    """Upper-body centre (px) and size (px) of one skeleton: the shoulder width,
    or 0.6 of the neck-to-hip length when that is larger (a body in profile
    shows its shoulders on top of each other). Plain floats: this runs per
    person and frame, numpy's call overhead would dominate."""
    pts = {}
    for i in _ANCHOR_JOINTS:
        x, y = float(j[i, 0]), float(j[i, 1])
        # missing (body25.present's rule, on the floats: a call per joint would double the time), non-finite or
        # absurd positions
        if not (x == 0.0 and y == 0.0) and abs(x) < 1e7 and abs(y) < 1e7:
            pts[i] = (x, y)
    if not pts:
        return None, float("nan")
    cx = sum(p[0] for p in pts.values()) / len(pts)
    cy = sum(p[1] for p in pts.values()) / len(pts)
    rs, ls, neck, hip = Joint.R_SHOULDER, Joint.L_SHOULDER, Joint.NECK, Joint.MID_HIP
    # math.hypot, not shoulder_width (np.hypot): the two round differently now and then
    width = math.hypot(pts[rs][0] - pts[ls][0], pts[rs][1] - pts[ls][1]) if rs in pts and ls in pts else float("nan")
    if neck in pts and hip in pts:
        torso = 0.6 * math.hypot(pts[neck][0] - pts[hip][0], pts[neck][1] - pts[hip][1])
        width = torso if math.isnan(width) else max(width, torso)
    return (cx, cy), width


@dataclass
class _Track:
    pid: int
    centre: tuple[float, float]  # px
    width: float  # px, NaN unknown
    last_t: float
    colour: np.ndarray | None = None  # torso hue-saturation histogram (sums to 1), None unknown
    velocity: tuple[float, float] = (0.0, 0.0)  # px/s, smoothed
    # the torso histograms of its last views, at least reid_view_interval_s apart (re-identification: one
    # of them is the light and pose the person comes back in more often than their running average)
    views: list[np.ndarray] = field(default_factory=list)
    view_t: float = -math.inf  # when the last view was kept (s)

    def add_view(self, colour: np.ndarray, t: float, keep: int, interval_s: float) -> None:
        if t - self.view_t >= interval_s:
            self.views = [*self.views[-(keep - 1) :], colour] if keep > 1 else [colour]
            self.view_t = t

    def predicted(self, t: float, horizon_s: float) -> tuple[float, float]:
        """Where the velocity puts the track at t, extrapolated at most horizon_s (a stale velocity misleads)."""
        dt = min(t - self.last_t, horizon_s)
        return self.centre[0] + self.velocity[0] * dt, self.centre[1] + self.velocity[1] * dt


def _similar_size(a: float, b: float) -> bool:
    """Body sizes (px) within a factor 1.5 of each other (a person who returns stands about where they were)."""
    return math.isnan(a) or math.isnan(b) or (a > 0 and b > 0 and max(a, b) <= 1.5 * min(a, b))


def torso_box(joints: np.ndarray) -> tuple[float, float, float, float] | None:
    """(x0, y0, x1, y1) px: between the shoulders (the middle 60 % across) and
    down to the hips (or one shoulder width); None without both shoulders."""
    rs, ls = Joint.R_SHOULDER, Joint.L_SHOULDER
    if not (present(joints, rs, min_confidence=0.0) and present(joints, ls, min_confidence=0.0)):
        return None
    xs = sorted((float(joints[rs, 0]), float(joints[ls, 0])))
    top = min(float(joints[rs, 1]), float(joints[ls, 1]))
    hips = [
        float(joints[i, 1]) for i in (Joint.MID_HIP, Joint.R_HIP, Joint.L_HIP) if present(joints, i, min_confidence=0.0)
    ]
    width = xs[1] - xs[0]
    bottom = max(hips) if hips else top + max(width, 1.0)
    return xs[0] + 0.2 * width, top, xs[1] - 0.2 * width, bottom


def _overlap(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def torso_histogram(image: np.ndarray, joints: np.ndarray, bins: tuple[int, int] = (12, 4)) -> np.ndarray | None:
    """Hue-saturation histogram (sums to 1) of the torso box (torso_box); None
    without both shoulders or with too few pixels."""
    import cv2

    box = torso_box(joints)
    if box is None:
        return None
    x0, y0, x1, y1 = box
    h, w = image.shape[:2]
    x0, x1 = int(max(0, x0)), int(min(w, x1))
    y0, y1 = int(max(0, y0)), int(min(h, y1))
    if x1 - x0 < 3 or y1 - y0 < 3:
        return None
    hsv = cv2.cvtColor(np.ascontiguousarray(image[y0:y1, x0:x1]), cv2.COLOR_BGR2HSV)
    hist = cv2.calcHist([hsv], [0, 1], None, list(bins), [0, 180, 0, 256]).ravel()
    total = float(hist.sum())
    return hist / total if total > 0 else None


@dataclass
class PersonTracker:
    """Greedy nearest-first assignment of skeletons to person ids."""

    max_jump_bw: float = 1.5  # largest move between frames, in body sizes (shoulder widths, see _anchor)
    # the largest move widens by this per second a track has gone unseen beyond the last frame (an
    # occluded person walks on: 3 shoulder widths per second is about 1.2 m/s)
    unseen_walk_bw_per_s: float = 3.0
    max_unseen_s: float = 1.0  # an id retires after this long unseen (s)
    fallback_width_px: float = 80.0  # the scale when neither skeleton shows both shoulders (px)
    appearance_weight: float = 2.0  # shoulder widths of cost per unit of torso-colour distance
    unknown_appearance: float = 0.5  # the colour distance counted when either torso's colour is unknown
    predict_horizon_s: float = 0.2  # the velocity extrapolates at most this far (s)
    scene_cut_distance: float = SCENE_CUT_DISTANCE  # thumbnail histograms further apart = a cut (vision.scene)
    reid_window_s: float = field(default_factory=lambda: SystemConfig().reid_window_s)  # system.reid_window_s
    # Bhattacharyya distance of a new torso's histogram to one of a retired id's views for a re-found id: on the
    # development footage no two persons merged up to 0.175 (the closest strangers of similar size at 0.18,
    # experiments/reid_footage.py); 0.15 keeps a margin and found as many returns
    reid_max_colour_distance: float = 0.15
    reid_views: int = 8  # torso histograms kept per id for re-identification (its last views)
    reid_view_interval_s: float = 0.2  # ... at least this far apart (s): 8 views span 1.4 s or more
    scene_cuts: int = 0  # cuts seen
    reidentified: int = 0  # ids given back to a person who returned
    retired_at_cut: list[int] = field(default_factory=list)  # ids the last update retired because of a cut
    _tracks: list[_Track] = field(default_factory=list)
    _retired: list[_Track] = field(default_factory=list)  # retired tracks with a known colour, for re-finding
    _next: int = 0
    _scene: np.ndarray | None = None
    _last_t: float | None = None  # the previous update's time (s)

    def active_ids(self) -> set[int]:
        """Ids not yet retired (as of the last update)."""
        return {tr.pid for tr in self._tracks}

    def cut(self) -> list[int]:
        """A cut in time (the clock jumped): every id retires now; the ids given later stay new. Returns the
        retired ids."""
        retired = sorted(tr.pid for tr in self._tracks)
        self._tracks, self._retired, self._scene, self._last_t = [], [], None, None
        return retired

    def _refound(self, centre: tuple[float, float], width: float, colour: np.ndarray | None) -> _Track | None:
        """The retired track a new skeleton is, if any: its torso colours within ``reid_max_colour_distance``
        of one of the track's views and its size within a factor 1.5; of several, the nearest in colour.
        Taken out of the retired ones."""
        if colour is None or not self._retired:
            return None
        best, best_d = None, self.reid_max_colour_distance
        for tr in self._retired:
            d = min(bhattacharyya_distance(colour, v) for v in tr.views)
            if d <= best_d and _similar_size(width, tr.width) and tr.pid not in {x.pid for x in self._tracks}:
                best, best_d = tr, d
        if best is not None:
            self._retired.remove(best)
        return best

    def update(
        self, t: float, people: list[np.ndarray], image: np.ndarray | None = None, scene: np.ndarray | None = None
    ) -> list[int]:
        """Ids for this frame's people (same order); -1 for a skeleton with no usable joint.
        ``image`` (BGR, the frame the skeletons come from) adds torso colour and scene cuts;
        ``scene``: its ``scene_signature`` when the source computed it already (else computed here)."""
        kept = [tr for tr in self._tracks if t - tr.last_t <= self.max_unseen_s]
        self._retired = [tr for tr in self._retired if t - tr.last_t <= self.reid_window_s]
        self._retired += [tr for tr in self._tracks if t - tr.last_t > self.max_unseen_s and tr.views]
        self._tracks = kept
        self.retired_at_cut = []
        colours: list[np.ndarray | None] = [None] * len(people)
        if image is not None or scene is not None:  # a source's own signature cuts without an image too
            scene = scene_signature(image) if scene is None else scene
            if is_scene_cut(self._scene, scene, self.scene_cut_distance):
                self.retired_at_cut = sorted(tr.pid for tr in self._tracks)
                self._tracks, self._retired = [], []  # a cut: everybody before it has left, nobody returns
                self.scene_cuts += 1
            self._scene = scene
        if image is not None:
            # a torso that overlaps another one shows both: its colour says nothing
            boxes = [torso_box(np.asarray(p, float)) for p in people]
            colours = [
                None
                if b is None or any(o is not None and k != i and _overlap(b, o) for k, o in enumerate(boxes))
                else torso_histogram(image, np.asarray(p, float))
                for i, (b, p) in enumerate(zip(boxes, people))
            ]
        anchors = [_anchor(p) for p in people]
        frame_s = t - self._last_t if self._last_t is not None else 0.0  # a track seen last frame is not "unseen"
        self._last_t = t
        pairs = []
        for i, (c, w) in enumerate(anchors):
            if c is None:
                continue
            for k, tr in enumerate(self._tracks):
                known = [v for v in (w, tr.width) if not math.isnan(v)]
                scale = sum(known) / len(known) if known else self.fallback_width_px  # mean of the known widths
                if not scale > 0:
                    continue
                px, py = tr.predicted(t, self.predict_horizon_s)  # constant velocity: people crossing pass each other
                d = math.hypot(c[0] - px, c[1] - py) / scale
                if d > self.max_jump_bw + self.unseen_walk_bw_per_s * max(0.0, t - tr.last_t - frame_s):
                    continue
                if image is not None:  # unknown colour (no shoulders, overlapping torsos) costs a middling distance
                    known_colour = colours[i] is not None and tr.colour is not None
                    a = bhattacharyya_distance(colours[i], tr.colour) if known_colour else self.unknown_appearance
                    d += self.appearance_weight * a
                pairs.append((d, i, k))
        ids = [-1] * len(people)
        used_tracks = set()
        for _d, i, k in sorted(pairs):
            if ids[i] >= 0 or k in used_tracks:
                continue
            ids[i] = self._tracks[k].pid
            used_tracks.add(k)
        for i, (c, w) in enumerate(anchors):
            if c is None:
                continue
            if ids[i] < 0:
                back = self._refound(c, w, colours[i])
                if back is not None:  # the person returned: their views from before stay theirs
                    ids[i] = back.pid
                    self.reidentified += 1
                    tr = _Track(back.pid, c, w, t, colours[i], views=back.views)
                else:
                    ids[i] = self._next
                    self._next += 1
                    tr = _Track(ids[i], c, w, t, colours[i])
                if colours[i] is not None:
                    tr.add_view(colours[i], t, self.reid_views, self.reid_view_interval_s)
                self._tracks.append(tr)
            else:
                tr = next(tr for tr in self._tracks if tr.pid == ids[i])
                dt = t - tr.last_t
                if dt > 0:
                    v = ((c[0] - tr.centre[0]) / dt, (c[1] - tr.centre[1]) / dt)
                    # smoothed: a pose estimator's centre jitters by pixels per frame (hundreds of px/s at 50 FPS)
                    tr.velocity = (0.7 * tr.velocity[0] + 0.3 * v[0], 0.7 * tr.velocity[1] + 0.3 * v[1])
                tr.centre, tr.last_t = c, t
                if not math.isnan(w):
                    tr.width = w if math.isnan(tr.width) else 0.8 * tr.width + 0.2 * w
                if colours[i] is not None:  # a slowly updated model of the torso's colour
                    tr.colour = colours[i] if tr.colour is None else 0.9 * tr.colour + 0.1 * colours[i]
                    tr.add_view(colours[i], t, self.reid_views, self.reid_view_interval_s)
        return ids


def track_people(
    frames: list[OpenPoseFrame], tracker: PersonTracker | None = None
) -> dict[int, tuple[np.ndarray, np.ndarray]]:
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
