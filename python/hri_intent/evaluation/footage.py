"""Evaluating the live system on footage with ground truth (``hri-intent evaluate-footage``).

The manifest is a JSON file::

    {"items": [
      {"source": "clip.avi",                       # relative to the manifest's folder
       "persons": [
         {"name": "woman in denim",
          "boxes": {"0": [x0, y0, x1, y1], "140": [...]},   # px, keyed by frame index
          "facing": [[190, 204]],                  # frames (inclusive) facing AND looking at the camera
          "category": "head_turned"}               # optional: the row of the table by category
       ]},
      {"source": "photo.jpg", "persons": [{"name": "man", "boxes": {"0": [30, 70, 300, 427]}, "facing": "all"}]},
      {"source": "wave.mp4", "persons": [{"name": "woman", "facing": "all",  # no boxes: the whole frame
         "gestures": [{"label": "wave", "arm": "right", "start_s": 1.4, "end_s": 17.3,
                       "accepted": ["wave_right"], "borderline": false}]}]}
    ]}

A still image is played as ``still_s`` seconds (default 3) at ``still_fps``
(default 30) frames per second, the same image every frame. A person's box
between two key frames is interpolated linearly; outside the span of its key
frames the person is not in view (a person with one key frame is in view
throughout). A track (a person id of the system) belongs in a frame to
the person whose box holds its face (the face observation placed in the
image, else its head joints; of overlapping boxes the one holding most of
its joints); a track without a face, or with a face in nobody's box, to the
person whose box holds most of its joints (at least half of them).

Per person: should it be engaged (facing for at least ``min_facing_s``), the
first ``intent_changed`` to true of any of its tracks, whether that came while
facing (or within ``grace_s`` after) and within ``within_s`` of the start of
the facing interval, and its id switches (the matched id changed from one
frame to the next; a match is kept while its track stays on the person, as in
CLEAR MOT). An engagement of a track that belongs to no listed person
is a false engagement of the item. Recall = persons that should be engaged
and were, on time / persons that should; precision = persons rightly engaged /
persons (and unlisted tracks) engaged at all. A person's optional
``category`` (any string: how the person is seen, e.g. ``look_frontal``,
``eyes_aside``, ``profile``, ``back``) groups the persons in a second
table (:func:`.tables.summarise_footage_categories`); persons without one
are counted under "(none)", and a manifest without categories gives no such
table.

Gestures: a person's span (``label`` wave / handshake / bow / pray, ``arm``
right / left / both (the person's own), ``start_s`` / ``end_s``, optional
``accepted`` labels, default from label and arm: a wave of both arms accepts
either arm's wave) is answered by the first gesture event of one of its tracks
with an accepted label at t in [start_s, end_s + ANSWER_GRACE_S]; its delays
after the span's start and end are reported. Other gesture events of the
person inside a span's window have the wrong label; the rest, and every
gesture of a track that belongs to nobody, are false gestures. A span marked
``borderline`` (not a plain greeting: a sign-language HELLO) is counted apart.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..body25 import HEAD_JOINTS, present
from ..observations import IMAGE_SUFFIXES, VIDEO_SUFFIXES, FaceObservation, Frame, RecordingError
from .tables import summarise_footage

__all__ = ["FootagePerson", "FootageItem", "MirroredFrontEnd", "load_manifest", "evaluate_item"]


# A gesture is answered by an event at most this long after its span ends (s).
ANSWER_GRACE_S = 1.5
_WHOLE_FRAME = (-math.inf, -math.inf, math.inf, math.inf)


@dataclass(frozen=True)
class GestureSpan:
    label: str  # wave, handshake, bow, pray
    arm: str  # the person's own arm: right, left or both
    start_s: float
    end_s: float
    accepted: tuple[str, ...]  # event labels that answer it
    borderline: bool = False  # not a plain greeting (counted apart)

    @property
    def gesture_class(self) -> str:
        """The class it is counted in: its one accepted label, else label and arm (wave_both)."""
        return self.accepted[0] if len(self.accepted) == 1 else f"{self.label}_{self.arm}"


_OTHER_SIDE = {"right": "left", "left": "right"}


def _mirrored_span(g: GestureSpan) -> GestureSpan:
    """The span as a mirrored image shows it: a right arm's gesture is seen as a left arm's."""

    def other(label: str) -> str:
        head, _, side = label.rpartition("_")
        return f"{head}_{_OTHER_SIDE[side]}" if side in _OTHER_SIDE else label

    return dataclasses.replace(g, arm=_OTHER_SIDE.get(g.arm, g.arm), accepted=tuple(other(a) for a in g.accepted))


def accepted_labels(label: str, arm: str) -> tuple[str, ...]:
    """The event labels that answer a span (wave / handshake by arm, both arms: either; bow, pray)."""
    if label in ("wave", "handshake"):
        return (f"{label}_right", f"{label}_left") if arm == "both" else (f"{label}_{arm}",)
    return (label,)


@dataclass(frozen=True)
class FootagePerson:
    name: str
    key_frames: tuple[int, ...]  # empty: no boxes, the person is the whole frame throughout
    boxes: tuple[tuple[float, float, float, float], ...]  # px (x0, y0, x1, y1), one per key frame
    facing: tuple[tuple[int, int], ...] | None  # inclusive frame ranges; None = every frame
    gestures: tuple[GestureSpan, ...] = ()
    category: str | None = None  # the row of the table by category; None: "(none)"

    def box_at(self, frame: int) -> tuple[float, float, float, float] | None:
        """The box at a frame; None outside the key frames' span (not in view) unless there is one key frame."""
        k = self.key_frames
        if not k:
            return _WHOLE_FRAME
        if len(k) == 1:
            return self.boxes[0]
        if frame < k[0] or frame > k[-1]:
            return None
        if frame == k[-1]:
            return self.boxes[-1]
        i = int(np.searchsorted(k, frame, side="right")) - 1
        a = (frame - k[i]) / (k[i + 1] - k[i])
        return tuple(float((1 - a) * u + a * v) for u, v in zip(self.boxes[i], self.boxes[i + 1]))

    def facing_ranges(self, n_frames: int) -> tuple[tuple[int, int], ...]:
        return ((0, n_frames - 1),) if self.facing is None else self.facing


@dataclass(frozen=True)
class FootageItem:
    source: Path
    persons: tuple[FootagePerson, ...]
    still: bool
    still_s: float = 3.0
    still_fps: float = 30.0

    def mirrored(self, width_px: int) -> FootageItem:
        """The ground truth of the footage mirrored left-right (frames ``width_px`` wide)."""
        flip = tuple(
            dataclasses.replace(
                p,
                boxes=tuple((width_px - x1, y0, width_px - x0, y1) for x0, y0, x1, y1 in p.boxes),
                gestures=tuple(_mirrored_span(g) for g in p.gestures),
            )
            for p in self.persons
        )
        return dataclasses.replace(self, persons=flip)


class MirroredFrontEnd:
    """A front end that sees every image mirrored left-right (a robustness check: a mirrored scene should
    give the mirrored result); closes the front end it wraps."""

    def __init__(self, front_end: Any):
        self.front_end = front_end

    def process(self, image_bgr: np.ndarray, t_s: float, index: int = 0) -> Frame:
        return self.front_end.process(np.ascontiguousarray(image_bgr[:, ::-1]), t_s, index)

    def close(self) -> None:
        self.front_end.close()


def _box(v: Any, where: str) -> tuple[float, float, float, float]:
    try:
        b = tuple(float(x) for x in v)
    except (TypeError, ValueError):
        raise RecordingError(f"{where}: a box is [x0, y0, x1, y1] in pixels") from None
    if len(b) != 4 or not (b[2] > b[0] and b[3] > b[1]):
        raise RecordingError(f"{where}: a box is [x0, y0, x1, y1] with x1 > x0 and y1 > y0, got {v!r}")
    return b


def _gesture_spans(spans: Any, where: str) -> tuple[GestureSpan, ...]:
    if not isinstance(spans, list):
        raise RecordingError(f'{where}: "gestures" is a list of {{"label", "arm", "start_s", "end_s"}}')
    out = []
    for g in spans:
        try:
            label, arm = str(g["label"]), str(g.get("arm", "both"))
            start, end = float(g["start_s"]), float(g["end_s"])
            accepted = tuple(str(a) for a in g.get("accepted", accepted_labels(label, arm)))
        except (TypeError, KeyError, ValueError):
            raise RecordingError(f'{where}: a gesture is {{"label", "arm", "start_s", "end_s"}}, got {g!r}') from None
        if arm not in ("right", "left", "both") or not (math.isfinite(start) and end >= start) or not accepted:
            raise RecordingError(
                f"{where}: a gesture needs arm right / left / both and 0 <= start_s <= end_s, got {g!r}"
            )
        out.append(GestureSpan(label, arm, start, end, accepted, bool(g.get("borderline", False))))
    return tuple(out)


def load_manifest(path: str | Path) -> list[FootageItem]:
    """The items of a manifest (see the module docstring); a malformed one raises :class:`RecordingError`."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise RecordingError(f"manifest not found: {p}") from None
    except (ValueError, UnicodeDecodeError) as e:
        raise RecordingError(f"{p}: not valid JSON: {e}") from None
    if not isinstance(data, dict) or not isinstance(data.get("items"), list):
        raise RecordingError(f'{p}: expected an object with an "items" list')
    items = []
    for n, it in enumerate(data["items"]):
        where = f"{p} item {n}"
        if not isinstance(it, dict) or not isinstance(it.get("source"), str):
            raise RecordingError(f'{where}: needs a "source" (file name)')
        src = (p.parent / it["source"]).resolve()
        suffix = src.suffix.lower()
        if suffix not in IMAGE_SUFFIXES and suffix not in VIDEO_SUFFIXES:
            raise RecordingError(f"{where}: {src.name} is neither an image nor a video")
        persons = []
        for m, pe in enumerate(it.get("persons", [])):
            w = f"{where} person {m}"
            boxes = pe.get("boxes", {}) if isinstance(pe, dict) else None
            if not isinstance(boxes, dict):
                raise RecordingError(f'{w}: "boxes" is {{"frame": [x0, y0, x1, y1], ...}} (none: the whole frame)')
            try:
                frames = [int(k) for k in boxes]
            except ValueError:
                raise RecordingError(f"{w}: box keys are frame indices") from None
            keyed = sorted((f, _box(v, w)) for f, v in zip(frames, boxes.values()))
            fac = pe.get("facing", [])
            if fac == "all":
                facing = None
            else:
                try:
                    facing = tuple((int(a), int(b)) for a, b in fac)
                except (TypeError, ValueError):
                    raise RecordingError(f'{w}: "facing" is "all" or a list of [first_frame, last_frame]') from None
            category = pe.get("category")
            if category is not None and (not isinstance(category, str) or not category.strip()):
                raise RecordingError(f'{w}: "category" is a non-empty string, got {category!r}')
            persons.append(
                FootagePerson(
                    str(pe.get("name", f"person {m}")),
                    tuple(k for k, _ in keyed),
                    tuple(b for _, b in keyed),
                    facing,
                    _gesture_spans(pe.get("gestures", []), w),
                    None if category is None else category.strip(),
                )
            )
        items.append(
            FootageItem(
                src,
                tuple(persons),
                suffix in IMAGE_SUFFIXES,
                float(it.get("still_s", 3.0)),
                float(it.get("still_fps", 30.0)),
            )
        )
    return items


def _inside(pts: np.ndarray, box: tuple[float, float, float, float]) -> np.ndarray:
    x0, y0, x1, y1 = box
    return (pts[:, 0] >= x0) & (pts[:, 0] <= x1) & (pts[:, 1] >= y0) & (pts[:, 1] <= y1)


def face_point(joints: np.ndarray, face: FaceObservation | None, K: np.ndarray | None) -> np.ndarray | None:
    """Where a track's face is in the image (px): this frame's face observation projected through the
    intrinsics ``K`` it was measured with (the head model's origin, between the eyes), else the mean of the
    skeleton's head joints that are present (nose, eyes, ears; a face without a body carries the mesh's),
    else None (no face: a body seen without its head)."""
    if face is not None and K is not None:
        x, y, z = (float(v) for v in face.head_position_m)
        if z > 0 and math.isfinite(x) and math.isfinite(y):
            return np.array([K[0, 0] * x / z + K[0, 2], K[1, 1] * y / z + K[1, 2]])
    head = [joints[i, :2] for i in HEAD_JOINTS if present(joints, i)]
    return np.mean(head, axis=0) if head else None


def _owner(
    joints: np.ndarray, persons: tuple[FootagePerson, ...], frame: int, face_at: np.ndarray | None = None
) -> int | None:
    """The person a track belongs to at ``frame``.

    With a face position (``face_at``, px) that lies in a person's box: that person; of several
    overlapping boxes that hold it, the one holding most of the skeleton's joints, then the one whose
    centre is nearest the face across. The face decides because a person's intent is read from the face,
    and a skeleton placed partly on a neighbour (a hug, a crowd) would move the credit to the neighbour.
    Without a face, or with one in nobody's box (boxes drawn by eye can cut a head at their edge, a side
    view's nose most often): the person whose box holds most of the skeleton's joints (at least half),
    else None."""
    pts = joints[present(joints), :2]
    in_view = [(k, box) for k, pe in enumerate(persons) if (box := pe.box_at(frame)) is not None]
    f = None if face_at is None else np.asarray(face_at, float).reshape(1, 2)
    holding = [] if f is None else [(k, box) for k, box in in_view if _inside(f, box)[0]]
    if holding:
        fx = float(np.asarray(face_at, float).reshape(2)[0])

        def rank(kb: tuple[int, tuple[float, float, float, float]]) -> tuple[float, float]:
            box = kb[1]
            frac = float(np.mean(_inside(pts, box))) if len(pts) else 0.0
            width = box[2] - box[0]
            across = abs(fx - (box[0] + box[2]) / 2) / width if math.isfinite(width) else 0.0
            return frac, -across

        return max(holding, key=rank)[0]
    if len(pts) == 0:
        return None
    best, best_frac = None, 0.5
    for k, box in in_view:
        frac = float(np.mean(_inside(pts, box)))
        if frac > best_frac or (frac == best_frac and best is not None and frac > 0.5):
            best, best_frac = k, frac
    return best


@dataclass
class _Run:
    frames: int = 0
    fps: float = 30.0
    owners: list[dict[int, int | None]] = field(default_factory=list)  # per frame: track id -> person
    events: list[dict] = field(default_factory=list)
    frame_of_t: dict[float, int] = field(default_factory=dict)


def run_item(
    item: FootageItem,
    system,
    frames: Iterable[Frame],
    fps: float,
    intrinsics: Callable[[tuple[int, int]], np.ndarray] | None = None,
) -> _Run:
    """Feed the frames to the system, recording every event and which person each track is in each frame
    (:func:`_owner`, by the track's face first: :func:`face_point`). ``intrinsics(image_size)``: the camera
    matrix the front end measured the faces with, to place them in the image; None: faces are placed by
    the skeleton's head joints."""
    run = _Run(fps=fps)
    for f in frames:
        evs = [dict(e) for e in system.step(f)]  # the events as plain dicts (their JSON lines), plus the frame
        K = None if intrinsics is None else intrinsics(f.image_size)
        owners = {}
        for pid, st in system.people.items():
            if st.last_t == system.t and st.joints is not None:
                joints = np.asarray(st.joints, float)
                owners[pid] = _owner(joints, item.persons, run.frames, face_point(joints, st.face, K))
        run.events.extend({**e, "frame": run.frames} for e in evs)
        run.owners.append(owners)
        run.frames += 1
    run.events.extend({**e.to_dict(), "frame": run.frames - 1} for e in system.finish())
    return run


def _matched_ids(owners: list[dict[int, int | None]], person: int) -> list[int]:
    """The track matched to a person in each frame it is seen, as in CLEAR MOT: the
    track of the last match while it still lies on the person, else the lowest id
    on the person (a second track that shows on the same body now and then is no
    switch; the match moving to it for good is one)."""
    seq: list[int] = []
    for per_frame in owners:
        mine = sorted(pid for pid, o in per_frame.items() if o == person)
        if mine:
            seq.append(seq[-1] if seq and seq[-1] in mine else mine[0])
    return seq


def evaluate_item(
    item: FootageItem, run: _Run, min_facing_s: float = 1.0, within_s: float = 2.0, grace_s: float = 0.5
) -> dict[str, Any]:
    """Per-person results and the item's counts (see the module docstring)."""
    fps, n = run.fps, run.frames
    persons = []
    engagements = [e for e in run.events if e["type"] == "intent_changed" and e.get("intent")]
    claimed = set()
    for k, pe in enumerate(item.persons):
        ranges = [(a, min(b, n - 1)) for a, b in pe.facing_ranges(n) if a < n]
        should = any((b - a + 1) / fps >= min_facing_s for a, b in ranges)
        ids_seq = _matched_ids(run.owners, k)
        switches = sum(1 for a, b in zip(ids_seq, ids_seq[1:]) if a != b)
        first, right, wrong = None, None, 0
        for e in engagements:
            fr = e["frame"]
            if run.owners[fr].get(e["person"]) != k:
                continue
            claimed.add(id(e))
            ok = any(a <= fr <= b + grace_s * fps for a, b in ranges)
            if first is None:
                first = fr
            if ok and right is None:
                right = fr
            wrong += not ok
        on_time = right is not None and any(
            a <= right <= a + within_s * fps for a, b in ranges if (b - a + 1) / fps >= min_facing_s
        )
        facing_s = round(sum(b - a + 1 for a, b in ranges) / fps, 2)
        persons.append(
            {
                "name": pe.name,
                "category": pe.category,
                "facing_s": facing_s,
                "should_engage": should,
                "engaged_s": None if first is None else round(first / fps, 2),
                "on_time": bool(should and on_time),
                "wrong_engagements": wrong,
                "tracks": len(set(ids_seq)),
                "id_switches": switches,
                "seen_frames": len(ids_seq),
            }
        )
    unlisted = [e for e in engagements if id(e) not in claimed]
    gestures = [e["label"] for e in run.events if e["type"] == "gesture"]
    spans, wrong, false = _score_gestures(item, run)
    return {
        "source": item.source.name,
        "frames": n,
        "persons": persons,
        "unlisted_engagements": len(unlisted),
        "gestures": gestures,
        "gesture_spans": spans,
        "wrong_gestures": wrong,
        "false_gestures": false,
        "events": run.events,
    }


def _track_owner(run: _Run, track: int, frame: int) -> int | None:
    """The person a track belongs to at ``frame``, or where it was last seen before (an answer given
    as the source ended, or on a frame the track was missed)."""
    for f in range(min(frame, len(run.owners) - 1), -1, -1):
        if track in run.owners[f]:
            return run.owners[f][track]
    return None


def _score_gestures(item: FootageItem, run: _Run) -> tuple[list[dict[str, Any]], list[dict], list[dict]]:
    """Per span: answered by which event and how late; the gesture events with a wrong label inside a
    span's window, and the false ones (see the module docstring)."""
    events = [e for e in run.events if e["type"] == "gesture"]
    owner = [_track_owner(run, e["person"], e["frame"]) for e in events]
    used: set[int] = set()
    spans = []
    for k, pe in enumerate(item.persons):
        for g in pe.gestures:
            hit = next(
                (
                    i
                    for i, e in enumerate(events)
                    if i not in used
                    and owner[i] == k
                    and e["label"] in g.accepted
                    and g.start_s <= e["t"] <= g.end_s + ANSWER_GRACE_S
                ),
                None,
            )
            if hit is not None:
                used.add(hit)
            t = None if hit is None else events[hit]["t"]
            spans.append(
                {
                    "person": pe.name,
                    "class": g.gesture_class,
                    "borderline": g.borderline,
                    "start_s": g.start_s,
                    "end_s": g.end_s,
                    "answered": hit is not None,
                    "label": None if hit is None else events[hit]["label"],
                    "after_start_s": None if t is None else round(t - g.start_s, 3),
                    "after_end_s": None if t is None else round(t - g.end_s, 3),
                }
            )

    def in_window(i: int) -> bool:
        k = owner[i]
        return k is not None and any(
            g.start_s <= events[i]["t"] <= g.end_s + ANSWER_GRACE_S for g in item.persons[k].gestures
        )

    brief = [{"t": e["t"], "label": e["label"], "track": e["person"]} for e in events]
    wrong = [brief[i] for i in range(len(events)) if i not in used and in_window(i)]
    false = [brief[i] for i in range(len(events)) if i not in used and not in_window(i)]
    return spans, wrong, false


def evaluate_manifest(
    path: str | Path,
    make_system: Callable[[], Any],
    frames_of: Callable[[FootageItem], tuple[Iterable[Frame], float]],
    mirror_width: Callable[[FootageItem], int] | None = None,
    intrinsics: Callable[[tuple[int, int]], np.ndarray] | None = None,
    **rules,
) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """Every item of a manifest through a fresh system; ``frames_of(item)`` gives (frames, fps).
    ``mirror_width(item)``: the footage is seen mirrored (frames_of mirrors the images), so its ground
    truth is mirrored too, about that width (px). ``intrinsics``: see :func:`run_item`."""
    results = []
    for item in load_manifest(path):
        if not item.source.is_file():
            raise RecordingError(f"footage not found: {item.source}")
        frames, fps = frames_of(item)
        truth = item.mirrored(mirror_width(item)) if mirror_width is not None else item
        results.append(evaluate_item(truth, run_item(truth, make_system(), frames, fps, intrinsics), **rules))
    return results, summarise_footage(results)
