"""Re-identification on the development footage: returns found and false merges of the tracker's
appearance rule (the torso's hue-saturation histogram within a Bhattacharyya distance, the body's size
within a factor 1.5) for several colour thresholds, and the real ``PersonTracker`` on composed sequences.

    PYTHONPATH=python python experiments/reid_footage.py /work/shared/data/greetings/manifest.json \\
        /work/shared/data/intent/manifest.json experiments/footage/dev-footage.json [--cache /tmp/reid-cache]

Every manifest item runs through the live front end (``MediaPipeFrontEnd``, the defaults of
``hri-intent run`` but one worker), every video subsampled to ``--fps`` (at most ``--max-frames`` frames
spread over the clip), every still played ``--still-frames`` times; the skeletons of each frame, with their
owner (the manifest's boxes, ``evaluation.footage``'s rule; an item without boxes is one person, its largest
skeleton) and their torso histogram as the tracker takes it (``torso_histogram``; none where two torsos
overlap) are cached per item under ``--cache``. Needs the vision extra; the media stay where they are.

The persons: one per manifest person and item. Two persons are strangers when they are different persons
of one item, or come from items of different sources (the clip's or photo's name up to its first ``_``;
``coco``, ``dlib`` and ``mmpose`` photos are unrelated photos: each is its own source), so that the same
person in two clips of one source is never counted a stranger.

Tables printed:

1. Per threshold, on the histograms: returns (a video person's colour model after the first half of
   its frames against each frame of the second half, as if that frame were the first one back) and false
   merges (each person's model against every frame of every stranger), with and without the size rule;
   the model the tracker's last views (the nearest counts) and, for comparison, their running average.
2. The tracker (``reid_window_s`` 60 s, scene cuts off: every sequence plays in one scene) on
   "A, nobody for G s, A again" for G = 5, 30, 60, 61 s, and on "A, nobody for 5 s, stranger B" for every
   pair: returns found, false merges.
3. The tracker on a queue: every person in a random order, a video person twice (its halves), 1.5 s
   of nobody between appearances, so that up to every person seen in the last 60 s competes for a
   returning one: returns within the window found, appearances given a stranger's id.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import pickle
import random
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hri_intent.evaluation.footage import FootageItem, FootagePerson, _owner, face_point, load_manifest
from hri_intent.live.tracker import PersonTracker, _anchor, _overlap, _similar_size, torso_box, torso_histogram
from hri_intent.vision.scene import bhattacharyya_distance

THRESHOLDS = (0.10, 0.125, 0.15, 0.175, 0.20, 0.225, 0.25, 0.30)
TRACKER_THRESHOLDS = (0.125, 0.15, 0.175, 0.20, 0.25)
UNRELATED_PHOTOS = ("coco", "dlib", "mmpose")  # sources whose items are photos of unrelated people
FRAME_S = 0.25  # the composed sequences' frame time (s): exact in binary, so a gap of 60 s is exactly 60 s


def load_items(path: Path) -> list[FootageItem]:
    """An evaluate-footage manifest, or the greetings set's (a list of clips: one person each, no boxes)."""
    data = json.loads(path.read_text(encoding="utf-8"))
    if isinstance(data, list):
        return [
            FootageItem(
                (path.parent / c["file"]).resolve(), (FootagePerson(Path(c["file"]).stem, (), (), None),), False
            )
            for c in data
        ]
    return load_manifest(path)


def source_of(item: FootageItem) -> str:
    stem = item.source.stem
    head = stem.split("_")[0]
    return stem if head in UNRELATED_PHOTOS else head


def sampled_images(item: FootageItem, fps: float, max_frames: int, still_frames: int):
    """(frame index, time s, BGR image) of the frames used."""
    import cv2

    if not item.source.is_file():  # a manifest's relative path seen from another checkout
        raise SystemExit(f"{item.source}: not found")
    if item.still:
        img = cv2.imread(str(item.source))
        return [(0, k / 5.0, img) for k in range(still_frames)]
    cap = cv2.VideoCapture(str(item.source))
    rate = cap.get(cv2.CAP_PROP_FPS) or 30.0
    count = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
    stride = max(1, round(rate / fps), math.ceil(count / max_frames))
    out, i = [], 0
    while True:
        ok, img = cap.read()
        if not ok:
            break
        if i % stride == 0:
            out.append((i, i / rate, img))
        i += 1
    cap.release()
    return out


def skeleton_records(item: FootageItem, images, front_end) -> list[list[dict]]:
    """Per frame used: per skeleton, its owner (person index or None), joints, torso histogram, size."""
    frames = []
    boxed = any(p.key_frames for p in item.persons)
    for index, t, img in images:
        frame = front_end.process(img, t, index)
        people = [p for p in frame.people if p.joints is not None]
        joints = [np.asarray(p.joints, float) for p in people]
        boxes = [torso_box(j) for j in joints]
        recs = []
        for k, (p, j, b) in enumerate(zip(people, joints, boxes)):
            overlapped = b is None or any(o is not None and m != k and _overlap(b, o) for m, o in enumerate(boxes))
            hist = None if overlapped else torso_histogram(img, j)
            centre, width = _anchor(j)
            if centre is None:
                continue
            owner = _owner(j, item.persons, index, face_point(j, p.face, front_end.intrinsics(frame.image_size)))
            recs.append({"owner": owner, "joints": j, "hist": hist, "width": width})
        if not boxed and recs:  # one person, no boxes: the largest skeleton is them, the others nobody
            size = [r["width"] if not math.isnan(r["width"]) else 0.0 for r in recs]
            best = int(np.argmax(size))
            for k, r in enumerate(recs):
                r["owner"] = 0 if k == best else None
        frames.append({"index": index, "t": t, "people": recs})
    return frames


def cached_records(item, args) -> list[list[dict]]:
    from hri_intent.vision.config import VisionConfig
    from hri_intent.vision.front_end import MediaPipeFrontEnd

    key = f"{item.source}|{args.fps}|{args.max_frames}|{args.still_frames}|{[p.name for p in item.persons]}"
    path = args.cache / (hashlib.sha1(key.encode()).hexdigest()[:16] + ".pkl")
    if path.is_file():
        return pickle.loads(path.read_bytes())
    with MediaPipeFrontEnd(VisionConfig(workers=1)) as fe:
        recs = skeleton_records(item, sampled_images(item, args.fps, args.max_frames, args.still_frames), fe)
    path.write_bytes(pickle.dumps(recs))
    return recs


@dataclass
class Person:
    name: str
    source: str
    item: int
    still: bool
    frames: list[tuple[int, np.ndarray, np.ndarray | None, float]]  # (frame index, joints, histogram, size px)

    def halves(self):
        n = len(self.frames) // 2
        return self.frames[:n], self.frames[n:]

    def usable(self) -> bool:  # a return needs a colour before and after
        a, b = self.halves()
        return not self.still and any(f[2] is not None for f in a) and any(f[2] is not None for f in b)


def model(frames, views: bool) -> tuple[list[np.ndarray], float]:
    """The tracker's colour and size model after these frames: its last ``reid_views`` torso histograms
    (the frames are further apart than ``reid_view_interval_s``), or with ``views`` False its running
    average of them (the rule before the views); the size's running average."""
    colours, width = [h for _, _, h, _ in frames if h is not None], float("nan")
    for _, _, _, w in frames:
        if not math.isnan(w):
            width = w if math.isnan(width) else 0.8 * width + 0.2 * w
    if views:
        return colours[-PersonTracker().reid_views :], width
    average = None
    for h in colours:
        average = h if average is None else 0.9 * average + 0.1 * h
    return ([] if average is None else [average]), width


def distance(h: np.ndarray, colours: list[np.ndarray]) -> float:
    return min(bhattacharyya_distance(h, c) for c in colours)


def strangers(a: Person, b: Person) -> bool:
    return (a.item == b.item and a.name != b.name) or a.source != b.source


def histogram_table(persons: list[Person], views: bool) -> list[dict]:
    returns, merges = [], []
    for p in persons:
        if p.usable():
            before, after = p.halves()
            colour, width = model(before, views)
            returns += [(distance(h, colour), _similar_size(w, width)) for _, _, h, w in after if h is not None]
    pair_count = 0
    for a in persons:
        colour, width = model(a.halves()[0] if a.usable() else a.frames, views)
        if not colour:
            continue
        for b in persons:
            if b is a or not strangers(a, b):
                continue
            pair_count += 1
            merges += [
                (distance(h, colour), _similar_size(w, width), id(b)) for _, _, h, w in b.frames if h is not None
            ]
    closest = min((d for d, same_size, _ in merges if same_size), default=math.nan)
    rows = []
    for tau in THRESHOLDS:
        rows.append(
            {
                "threshold": tau,
                "returns": len(returns),
                "found": sum(d <= tau for d, _ in returns),
                "found_size": sum(d <= tau and s for d, s in returns),
                "stranger_frames": len(merges),
                "pairs": pair_count,
                "merged_frames": sum(d <= tau for d, _, _ in merges),
                "merged_frames_size": sum(d <= tau and s for d, s, _ in merges),
                "closest_stranger_of_similar_size": closest,
            }
        )
    return rows


class Images:
    """The images of the persons' frames, decoded again (no front end) once per item and kept."""

    def __init__(self, items, persons, args):
        self.images = {}
        wanted = {(p.item, f[0]) for p in persons for f in p.frames}
        for n in sorted({p.item for p in persons}):
            for i, _, img in sampled_images(items[n], args.fps, args.max_frames, args.still_frames):
                if (n, i) in wanted:
                    self.images[n, i] = img

    def get(self, item: int, index: int):
        return self.images[item, index]


def play(tracker, t, person: Person, frames, images: Images, scene) -> tuple[float, list[int]]:
    ids = []
    for index, joints, _, _ in frames:
        ids += [i for i in tracker.update(t, [joints], images.get(person.item, index), scene) if i >= 0]
        t += FRAME_S
    return t, ids


def nobody(tracker, t, gap_s, scene) -> float:
    """Frames without anybody until ``gap_s`` after the last person frame (at t - FRAME_S)."""
    end = t - FRAME_S + gap_s
    while t < end:
        tracker.update(t, [], None, scene)
        t += FRAME_S
    return end


def first_id(ids):
    return ids[0] if ids else None


def tracker_runs(persons, images, tau, scene) -> dict:
    usable = [p for p in persons if p.usable()]
    out = {"threshold": tau, "persons": len(usable)}
    for gap in (5.0, 30.0, 60.0, 61.0):
        found = 0
        for p in usable:
            tr = PersonTracker(reid_window_s=60.0, reid_max_colour_distance=tau)
            before, after = p.halves()
            t, ids_a = play(tr, 0.0, p, before, images, scene)
            t = nobody(tr, t, gap, scene)
            _, ids_b = play(tr, t, p, after, images, scene)
            found += first_id(ids_b) is not None and first_id(ids_b) in set(ids_a)
        out[f"returns_found_gap_{gap:g}s"] = found
    merged = pairs = 0
    for a in usable:
        for b in persons:
            if b is a or not strangers(a, b):
                continue
            tr = PersonTracker(reid_window_s=60.0, reid_max_colour_distance=tau)
            t, ids_a = play(tr, 0.0, a, a.halves()[0], images, scene)
            t = nobody(tr, t, 5.0, scene)
            _, ids_b = play(tr, t, b, b.frames[:4], images, scene)
            pairs += 1
            merged += bool(set(ids_b) & set(ids_a))
    out["stranger_pairs"], out["false_merges"] = pairs, merged
    return out


def queue_run(persons, images, tau, scene, seed) -> dict:
    """Every person in a random order (a video person's halves as two appearances, the second after the
    first), 1.5 s of nobody between appearances; which ids each appearance gets."""
    rng = random.Random(seed)
    tokens = [p for p in persons for _ in range(2 if p.usable() else 1) if any(f[2] is not None for f in p.frames)]
    rng.shuffle(tokens)
    seen: set[int] = set()
    appearances = []  # (person, half: 0, 1 or None for the whole of a still)
    for p in tokens:
        appearances.append((p, None if not p.usable() else int(id(p) in seen)))
        seen.add(id(p))
    tr = PersonTracker(reid_window_s=60.0, reid_max_colour_distance=tau)
    owner_of_id, last_seen, t = {}, {}, 0.0
    stats = {"threshold": tau, "seed": seed, "appearances": len(appearances)}
    stats.update(returns_in_window=0, returns_found=0, returns_after_window=0, new_after_window=0, false_merges=0)
    for p, half in appearances:
        t0 = t
        t, ids = play(tr, t, p, p.frames if half is None else p.halves()[half], images, scene)
        if half == 1:
            back = first_id(ids) is not None and owner_of_id.get(first_id(ids)) is p
            if t0 - last_seen[id(p)] <= 60.0:
                stats["returns_in_window"] += 1
                stats["returns_found"] += back
            else:
                stats["returns_after_window"] += 1
                stats["new_after_window"] += not back
        stats["false_merges"] += any(i in owner_of_id and strangers(owner_of_id[i], p) for i in ids)
        for i in ids:
            owner_of_id.setdefault(i, p)
        last_seen[id(p)] = t - FRAME_S
        t = nobody(tr, t, 1.5, scene)
    stats["duration_s"] = round(t, 1)
    return stats


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("manifests", nargs="+", type=Path)
    ap.add_argument("--cache", type=Path, default=Path("/tmp/reid-cache"))
    ap.add_argument("--fps", type=float, default=5.0, help="video frames used per second of the clip")
    ap.add_argument("--max-frames", type=int, default=60, help="at most this many frames of a video")
    ap.add_argument("--still-frames", type=int, default=3, help="front end passes on a still")
    ap.add_argument("--seeds", type=int, default=5, help="queue orders")
    ap.add_argument("--json", type=Path, help="write every table here")
    args = ap.parse_args(argv)
    args.cache.mkdir(parents=True, exist_ok=True)
    items = [it for m in args.manifests for it in load_items(m)]
    persons: list[Person] = []
    for n, item in enumerate(items):
        print(f"[{n + 1}/{len(items)}] {item.source.name}", file=sys.stderr, flush=True)
        recs = cached_records(item, args)
        for k, pe in enumerate(item.persons):
            frames = [
                (f["index"], r["joints"], r["hist"], r["width"]) for f in recs for r in f["people"] if r["owner"] == k
            ]
            if frames:
                persons.append(Person(f"{item.source.name}: {pe.name}", source_of(item), n, item.still, frames))
    print(f"{len(persons)} persons ({sum(p.usable() for p in persons)} videos with a colour in both halves)")
    hist = {}
    for views, label in ((False, "running average"), (True, f"last {PersonTracker().reid_views} views")):
        hist[label] = histogram_table(persons, views)
        print(f"\nhistograms, the model {label}: closest stranger of similar size at", end=" ")
        print(f"{hist[label][0]['closest_stranger_of_similar_size']:.3f}")
        print("threshold | returns found (colour / +size) | false-merge frames (colour / +size) of stranger frames")
        for r in hist[label]:
            print(
                f"{r['threshold']:.3f} | {r['found']}/{r['returns']} / {r['found_size']} | "
                f"{r['merged_frames']} / {r['merged_frames_size']} of {r['stranger_frames']} ({r['pairs']} pairs)"
            )
    from hri_intent.vision.scene import scene_signature

    scene = scene_signature(np.full((48, 64, 3), 90, np.uint8))  # one scene throughout: no cut retires anybody
    images = Images(items, persons, args)
    runs, queues = [], []
    print("\ntracker, reid_window_s 60 | returns found (gap 5 / 30 / 60 / 61 s) | false merges of stranger pairs")
    for tau in TRACKER_THRESHOLDS:
        r = tracker_runs(persons, images, tau, scene)
        runs.append(r)
        print(
            f"{tau:.3f} | {r['returns_found_gap_5s']} / {r['returns_found_gap_30s']} / {r['returns_found_gap_60s']}"
            f" / {r['returns_found_gap_61s']} of {r['persons']} | {r['false_merges']} of {r['stranger_pairs']}"
        )
    print("\nqueue | returns in the window found | after it, new ids | appearances given a stranger's id")
    for tau in TRACKER_THRESHOLDS:
        for seed in range(args.seeds):
            q = queue_run(persons, images, tau, scene, seed)
            queues.append(q)
            print(
                f"{tau:.3f} seed {seed} | {q['returns_found']}/{q['returns_in_window']} | "
                f"{q['new_after_window']}/{q['returns_after_window']} | {q['false_merges']} of {q['appearances']}"
                f" ({q['duration_s']} s)"
            )
    if args.json:
        args.json.write_text(json.dumps({"histograms": hist, "tracker": runs, "queue": queues}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
