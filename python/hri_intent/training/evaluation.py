"""Gesture evaluation on labelled recordings, leave-one-recording-out.

What is measured: the streaming gesture detector (``GestureDetector``) fed
frame by frame; each event is matched to a repetition of the recording's
gesture by time overlap (one event per repetition, the largest overlap
first). Per gesture: recall (repetitions whose matched event has the right
label), precision (events with that label that are right), a confusion
matrix (rows: the true gesture or "none" for events matching no
repetition; columns: the reported gesture or "missed"), and latencies (s)
from the repetition's end and from its recognisable point to the frame at
which the event came out (negative: reported before the end).

Labels come from the thesis folder names (:data:`FOLDER_LABELS`) or from an
annotation file (JSON)::

    {"recordings": [{"path": "hi_rigth_gesture/hi_r1.csv", "label": "wave_right",
                     "repetitions": [[2.5, 10.6]]}]}

(paths relative to the annotation file; ``repetitions`` optional, each
[start_s, end_s] or [start_s, end_s, recognisable_s]; without the third the
recognisable point is the end). Without annotated repetitions they are
located from the kinematics (:func:`locate_repetitions`).

Leave-one-recording-out: the default mode's segment classifier is trained
on segments of the thesis recordings themselves (``segment_annotation``).
For each tested recording it is refit (same model and hyper-parameters as
the bundle's) on the training table without that recording's segments and
those of its mirror image. A recording that is the only source of some
segment label (``bow.csv``: every trunk segment) is instead split into
:data:`BLOCKS` blocks cut at rests, each tested with a classifier fitted on
everything else, including the recording's other blocks. The HMMs are
trained on the thesis's ``*_sequences.csv`` files, which carry no recording
ids, and are not refit. The thesis mode's segment classifier
(``gestures_detection/data.csv``) is not refit either.

Perturbations (:mod:`hri_intent.perturb`) apply to the tested recording
only; repetitions are located on the unperturbed recording and keep their
times (a mirrored recording's labels swap sides).
"""

from __future__ import annotations

import copy
import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import perturb
from ..body25 import Joint, present, shoulder_width
from ..io.recordings import csv_files, read_thesis_recording
from ..synth import Repetition

__all__ = ["FOLDER_LABELS", "LabelledRecording", "find_recordings", "read_annotations", "locate_repetitions",
           "match_events", "summarise", "evaluate_recordings", "synthetic_negatives", "synthetic_held_out", "synthetic_long_waves", "synthetic_recordings",
           "format_table", "format_latency"]

FOLDER_LABELS = {
    "hi_rigth_gesture": "wave_right",
    "hi_left_gesture": "wave_left",
    "handshake_rigth_gesture": "handshake_right",
    "handshake_left_gesture": "handshake_left",
    "bow_gesture": "bow",
    "pray_gesture": "pray",
}
GESTURE_NAMES = ("handshake_right", "handshake_left", "wave_right", "wave_left", "bow", "pray")
BLOCKS = 3  # a recording that alone holds a segment label is held out in this many blocks
NONE, MISSED = "none", "missed"

# Repetition finder thresholds (shoulder widths): a repetition is where the
# signal (wrist height above its hanging position, or the nose's drop) passes
# CORE, extended to where it leaves REST; runs closer than MERGE_S merge.
CORE_SW, REST_SW, MERGE_S, MIN_CORE_S = 0.5, 0.12, 0.5, 0.3


@dataclass
class LabelledRecording:
    path: Path
    label: str
    time_s: np.ndarray
    joints: np.ndarray
    repetitions: list[Repetition]
    located: bool  # repetitions from the kinematics (not annotated)

    @property
    def key(self) -> str:
        """The name the training tables give this recording's segments: folder/file."""
        return f"{self.path.parent.name}/{self.path.name}"


# ------------------------------------------------------------------ inputs


def find_recordings(paths: list[str | Path]) -> list[tuple[Path, str]]:
    """(csv, label) for every recording under the given files / folders whose
    folder name is a thesis gesture folder (``*_sequences.csv`` skipped).
    A CSV may be gzip'ed; it is named without its ``.gz`` (io.recordings.open_text)."""
    out = []
    for p in map(Path, paths):
        p = p.with_name(p.name.removesuffix(".gz"))
        if p.suffix == ".csv":
            if not (p.is_file() or p.with_name(p.name + ".gz").is_file()):
                raise FileNotFoundError(f"no such recording: {p}")
            files, single = [p], True
        elif p.is_dir():
            files, single = [f for d in (p, *sorted(q for q in p.rglob("*") if q.is_dir())) for f in csv_files(d, "*.csv")], False
        else:
            raise FileNotFoundError(f"no such file or folder: {p}")
        for f in files:
            if f.name.endswith("_sequences.csv"):
                continue
            label = FOLDER_LABELS.get(f.parent.name)
            if label is None:
                if single:
                    raise ValueError(f"{f}: no label (folder {f.parent.name!r} is not a thesis gesture folder; use --annotations)")
                continue
            out.append((f, label))
    return out


def read_annotations(path: str | Path) -> list[tuple[Path, str, list[tuple[float, float]] | None]]:
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise FileNotFoundError(f"annotation file not found: {p}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ValueError(f"{p}: not valid JSON: {e}") from None
    recs = data.get("recordings") if isinstance(data, dict) else None
    if not isinstance(recs, list) or not recs:
        raise ValueError(f"{p}: expected {{\"recordings\": [{{\"path\", \"label\", \"repetitions\"}}, ...]}}")
    out = []
    for i, r in enumerate(recs):
        where = f"{p}: recordings[{i}]"
        if not isinstance(r, dict) or not isinstance(r.get("path"), str) or not isinstance(r.get("label"), str):
            raise ValueError(f"{where}: needs a string path and label")
        if r["label"] not in (*GESTURE_NAMES, NONE):
            raise ValueError(f"{where}: label {r['label']!r} is not one of {', '.join((*GESTURE_NAMES, NONE))}")
        reps = r.get("repetitions")
        if reps is not None:
            try:
                reps = [tuple(float(v) for v in r) for r in reps]
                if any(len(r) not in (2, 3) for r in reps):
                    raise ValueError
            except (TypeError, ValueError):
                raise ValueError(f"{where}: repetitions must be [[start_s, end_s(, recognisable_s)], ...]") from None
            if any(not (np.all(np.isfinite(r)) and r[0] < r[1] and r[0] <= r[-1] <= r[1]) for r in reps):
                raise ValueError(f"{where}: each repetition needs finite start_s < end_s (and recognisable_s between them)")
        out.append(((p.parent / r["path"]).resolve(), r["label"], reps))
    return out


def _filled(t: np.ndarray, xy: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """A joint's (n, 2) track with missing frames linearly interpolated (held at the ends)."""
    if not ok.any():
        return np.full_like(xy, np.nan)
    return np.stack([np.interp(t, t[ok], xy[ok, c]) for c in range(2)], -1)


def _shoulder_width(joints: np.ndarray) -> float:
    ok = present(joints)
    both = ok[:, Joint.R_SHOULDER] & ok[:, Joint.L_SHOULDER]
    if not both.any():
        raise ValueError("no frame with both shoulders: cannot scale the kinematics")
    return float(np.median(shoulder_width(joints[both])))


def repetition_signal(t: np.ndarray, joints: np.ndarray, label: str) -> np.ndarray:
    """Departure from rest (shoulder widths): for arm gestures the wrist's
    height above its hanging position (relative to its shoulder; pray: the
    lower of both wrists), for a bow the nose's drop below its usual height."""
    ok = present(joints)
    sw = _shoulder_width(joints)
    track = {k: _filled(t, joints[:, k, :2], ok[:, k])
             for k in (Joint.NOSE, Joint.R_SHOULDER, Joint.R_WRIST, Joint.L_SHOULDER, Joint.L_WRIST)}
    if label == "bow":
        y = track[Joint.NOSE][:, 1] / sw
        return y - np.percentile(y, 30)
    right, left = (Joint.R_WRIST, Joint.R_SHOULDER), (Joint.L_WRIST, Joint.L_SHOULDER)
    wrists = {"right": [right], "left": [left]}.get(label.rsplit("_", 1)[-1], [right, left])
    rises = []
    for w, s in wrists:
        rel = (track[w][:, 1] - track[s][:, 1]) / sw
        rises.append(np.percentile(rel, 90) - rel)  # the hanging arm is the wrist's lowest usual position
    return np.min(rises, axis=0)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[first, last] index pairs of the True runs."""
    d = np.diff(np.r_[0, mask.astype(int), 0])
    return list(zip(np.where(d == 1)[0], np.where(d == -1)[0] - 1))


def locate_repetitions(t: np.ndarray, joints: np.ndarray, label: str) -> list[Repetition]:
    """Repetitions of ``label`` from the kinematics: where :func:`repetition_signal`
    passes 0.5 shoulder widths, extended to where it leaves 0.12, runs less
    than 0.5 s apart merged. The recognisable point: a wave's second swing
    turning point after the raise (the raise and two swings), otherwise where
    the signal first reaches 90 % of the repetition's peak (hand held out,
    bow's bottom, hands joined)."""
    sig = repetition_signal(t, joints, label)
    spans = []
    for a, b in _runs(sig > CORE_SW):
        if t[b] - t[a] < MIN_CORE_S:  # a spike (a joint mis-detected for a frame or two)
            continue
        while a > 0 and sig[a - 1] > REST_SW:
            a -= 1
        while b < len(t) - 1 and sig[b + 1] > REST_SW:
            b += 1
        if spans and t[a] - t[spans[-1][1]] < MERGE_S:
            spans[-1] = (spans[-1][0], max(b, spans[-1][1]))
        else:
            spans.append((a, b))
    out = []
    for a, b in spans:
        seg = sig[a : b + 1]
        peak = a + int(np.argmax(seg >= 0.9 * seg.max()))
        recog = t[peak]
        if label.startswith("wave"):
            recog = _second_swing(t, joints, label, peak, b) or t[b]
        out.append(Repetition(label, float(t[a]), float(t[b]), float(recog)))
    return out


def _second_swing(t, joints, label, a, b) -> float | None:
    """Time of the second turning point of the wrist's sideways swing after
    frame ``a`` (swings smaller than 0.2 shoulder widths ignored)."""
    w, s = (Joint.R_WRIST, Joint.R_SHOULDER) if label.endswith("right") else (Joint.L_WRIST, Joint.L_SHOULDER)
    ok = present(joints)
    sw = _shoulder_width(joints)
    x = (_filled(t, joints[:, w, :2], ok[:, w])[:, 0] - _filled(t, joints[:, s, :2], ok[:, s])[:, 0])[a : b + 1] / sw
    turns, direction = 0, 0.0
    extreme = x[0]  # the swing's furthest point so far
    for k in range(1, len(x)):
        d = x[k] - extreme
        if direction == 0.0:
            if abs(d) >= 0.2:
                direction, extreme = np.sign(d), x[k]
        elif np.sign(d) == direction:
            extreme = x[k]
        elif abs(d) >= 0.2:  # turned back by a real swing: the last extreme was a turning point
            turns += 1
            if turns == 2:
                return float(t[a + k - 1])
            direction, extreme = -direction, x[k]
    return None


def load_labelled(paths: list[str | Path], annotations: str | Path | None = None) -> list[LabelledRecording]:
    items: list[tuple[Path, str, list | None]] = [(p, lab, None) for p, lab in find_recordings(paths)] if paths else []
    if annotations is not None:
        ann = read_annotations(annotations)
        by_path = {p.resolve(): i for i, (p, _, _) in enumerate(items)}
        for p, lab, reps in ann:
            if p.resolve() in by_path:
                items[by_path[p.resolve()]] = (p, lab, reps)
            else:
                items.append((p, lab, reps))
    if not items:
        raise ValueError("no labelled recordings: give thesis gesture folders or --annotations")
    out = []
    for p, lab, reps in items:
        rec = read_thesis_recording(p)
        if reps is None:
            located = locate_repetitions(rec.time_s, rec.joints, lab) if lab != NONE else []
        else:
            located = [Repetition(lab, r[0], r[1], r[-1]) for r in reps]
        out.append(LabelledRecording(Path(p), lab, rec.time_s, rec.joints, located, reps is None))
    return out


# ------------------------------------------------------------------ training per fold


def _fit_segment_classifier(chosen: dict, X: np.ndarray, y: np.ndarray) -> dict:
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    from .export import classifier_to_json

    if chosen["model"] == "svc":
        est = SVC(C=chosen["C"], gamma=chosen["gamma"])
    else:
        est = KNeighborsClassifier(min(int(chosen["k"]), len(y)))
    return classifier_to_json(est.fit(X, y))


def _block_segments(t: np.ndarray, joints: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Annotated segments (angles, labels) of one stretch of recording and of its mirror image."""
    from .segment_annotation import annotate, recording_segments, segmentation_only

    seg_clf = segmentation_only()
    X, y = [], []
    for j in (joints, perturb.mirror(joints)):
        for s in recording_segments(seg_clf, t, j):
            X.append(s["angles_deg"])
            y.append(annotate(s["parts"], s["angles_deg"]))
    return np.asarray(X, float).reshape(-1, 5), np.asarray(y, np.int64)


def _cut_blocks(rec: LabelledRecording, n: int) -> list[tuple[int, int]]:
    """``n`` frame ranges [a, b) cut in the middle of rests, about equal in repetitions."""
    reps = rec.repetitions
    if len(reps) < 2 * n:
        return [(0, len(rec.time_s))]
    cuts = []
    for k in range(1, n):
        i = round(k * len(reps) / n)
        mid = 0.5 * (reps[i - 1].end_s + reps[i].start_s)
        cuts.append(int(np.searchsorted(rec.time_s, mid)))
    bounds = [0, *cuts, len(rec.time_s)]
    return list(zip(bounds[:-1], bounds[1:]))


@dataclass
class _Fold:
    rec: LabelledRecording
    frames: tuple[int, int]
    gestures: dict  # the bundle's gesture section for this fold (raw JSON)
    name: str  # what is tested: the recording, or one block of it
    held_out: str  # what the fold's segment classifier was fitted without


class FoldTrainer:
    """The bundle with its geometric segment classifier refit without each held-out recording."""

    def __init__(self, bundle_raw: dict, tables: dict[str, np.ndarray]):
        self.raw = bundle_raw
        self.g = bundle_raw["models"]["gestures"]
        self.chosen = self.g["segment_classifier_geometric"]["chosen"]
        self.X = tables["segment_geometric_angles_deg"]
        self.y = tables["segment_geometric_label"]
        self.src = np.array([str(s).replace(" (mirrored)", "") for s in tables["segment_geometric_source"]])

    def folds(self, rec: LabelledRecording, loro: bool) -> list[_Fold]:
        whole = (0, len(rec.time_s))
        if not loro:
            return [_Fold(rec, whole, self.g, rec.key, "nothing (no hold-out)")]
        keep = self.src != rec.key
        if keep.all():  # not a training recording: the shipped classifier never saw it
            return [_Fold(rec, whole, self.g, rec.key, "nothing (not in the training set)")]
        if set(np.unique(self.y)) <= set(np.unique(self.y[keep])):
            return [_Fold(rec, whole, self._refit(self.X[keep], self.y[keep]), rec.key, f"{rec.key} and its mirror image")]
        blocks = _cut_blocks(rec, BLOCKS)
        parts = [_block_segments(rec.time_s[a:b], rec.joints[a:b]) for a, b in blocks]
        out = []
        for i, (a, b) in enumerate(blocks):
            X = np.concatenate([self.X[keep], *[p[0] for k, p in enumerate(parts) if k != i]])
            y = np.concatenate([self.y[keep], *[p[1] for k, p in enumerate(parts) if k != i]])
            name = f"{rec.key} block {i + 1}/{len(blocks)}"
            out.append(_Fold(rec, (a, b), self._refit(X, y), name, f"{name} and its mirror image"))
        return out

    def _refit(self, X, y) -> dict:
        g = copy.copy(self.g)
        g["segment_classifier_geometric"] = {**g["segment_classifier_geometric"],
                                             "classifier": _fit_segment_classifier(self.chosen, X, y)}
        return g

    def bundle(self, gestures: dict) -> dict:
        from ..bundle import validate_bundle

        return validate_bundle({**self.raw, "models": {**self.raw["models"], "gestures": gestures}})


# ------------------------------------------------------------------ running and scoring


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


def summarise(results: list[dict], labels=GESTURE_NAMES) -> dict:
    """Per-gesture recall / precision / latencies and the confusion matrix over fold results."""
    rows, cols = [*labels, NONE], [*labels, MISSED]
    conf = np.zeros((len(rows), len(cols)), int)
    lat_end: dict[str, list[float]] = {g: [] for g in labels}
    lat_rec: dict[str, list[float]] = {g: [] for g in labels}
    for r in results:
        for m in r["matches"]:
            true = m["true"] if m["true"] is not None else NONE
            got = m["label"] if m["label"] is not None else MISSED
            if true not in rows or got not in cols:
                continue
            conf[rows.index(true), cols.index(got)] += 1
            if m["true"] is not None and m["label"] == m["true"]:
                lat_end[true].append(m["latency_end_s"])
                lat_rec[true].append(m["latency_recognisable_s"])
    per = {}
    for i, g in enumerate(labels):
        reps = int(conf[i].sum())
        reported = int(conf[:, i].sum())
        per[g] = {"repetitions": reps, "events": reported, "right": int(conf[i, i]),
                  "recall": conf[i, i] / reps if reps else None, "precision": conf[i, i] / reported if reported else None,
                  "latency_end_s_median": float(np.median(lat_end[g])) if lat_end[g] else None,
                  "latency_end_s_max": float(np.max(lat_end[g])) if lat_end[g] else None,
                  "latency_recognisable_s_median": float(np.median(lat_rec[g])) if lat_rec[g] else None,
                  "latency_recognisable_s_max": float(np.max(lat_rec[g])) if lat_rec[g] else None}
    return {"per_gesture": per, "confusion": {"rows": rows, "columns": cols, "counts": conf.tolist()}}


def _score_fold(reps: list[Repetition], events: list[Event]) -> list[dict]:
    out = []
    for i, j in match_events(reps, events):
        r = reps[i] if i is not None else None
        e = events[j] if j is not None else None
        out.append({"true": r.label if r else None, "label": e.label if e else None,
                    "repetition": [round(r.start_s, 3), round(r.end_s, 3)] if r else None,
                    "event": e.to_json() if e else None,
                    "latency_end_s": round(e.emitted_s - r.end_s, 3) if r and e else None,
                    "latency_recognisable_s": round(e.emitted_s - r.recognisable_s, 3) if r and e else None})
    return out


def _swap_side(label: str) -> str:
    for a, b in (("_right", "_left"), ("_left", "_right")):
        if label.endswith(a):
            return label[: -len(a)] + b
    return label


def evaluate_recordings(recs: list[LabelledRecording], perturbations: list[perturb.Perturbation], *,
                        bundle_path: str | Path | None = None, tables: dict | None = None, settings=None,
                        loro: bool = True, seed: int = 0, repeats: int = 1) -> dict:
    """Every recording (fold) under every perturbation; the report dict.
    Random perturbations (jitter, missing) run ``repeats`` times with
    different noise, pooled."""
    from ..bundle import BundleError, load_bundle
    from ..gestures import GestureDetector, GestureSettings
    from ..io.feature_tables import bundled_feature_tables_path, load_feature_tables

    raw = load_bundle(bundle_path)["raw"]  # checked: a bad file is a one-line BundleError
    g = raw["models"].get("gestures", {})
    if "segment_classifier_geometric" not in g or "chosen" not in g["segment_classifier_geometric"]:
        raise BundleError("the bundle has no default-mode gesture models (segment_classifier_geometric); retrain with `hri-intent train`")
    trainer = FoldTrainer(raw, tables if tables is not None else load_feature_tables(bundled_feature_tables_path()))
    settings = settings or GestureSettings()
    # only the default mode's classifier (geometric angles) is trained on the recordings
    loro = loro and settings.angles == "geometric"
    folds = [f for rec in recs for f in trainer.folds(rec, loro)]
    detectors = {id(f): trainer.bundle(f.gestures) for f in folds}
    report: dict[str, Any] = {"mode": "thesis" if settings.thesis_compatible else "default",
                              "settings": {k: (v if not isinstance(v, float) or np.isfinite(v) else str(v))  # JSON has no inf
                                           for k, v in dataclasses.asdict(settings).items()},
                              "leave_one_recording_out": bool(loro),
                              "recordings": [{"path": str(r.path), "label": r.label, "repetitions_located": r.located,
                                              "repetitions": [[round(p.start_s, 2), round(p.end_s, 2)] for p in r.repetitions]}
                                             for r in recs],
                              "perturbations": {}}
    for p in perturbations:
        results = []
        runs = repeats if (p.jitter_px or p.missing) else 1
        for n, f in ((n, f) for _ in range(runs) for n, f in enumerate(folds)):
            a, b = f.frames
            t, j = f.rec.time_s[a:b], f.rec.joints[a:b]
            t, j = perturb.apply(p, t, j, np.random.default_rng([seed, n, len(results) // len(folds)]))
            reps = [r for r in f.rec.repetitions if t[0] <= r.start_s and r.end_s <= t[-1] + 1e-9]
            if p.mirror:
                reps = [Repetition(_swap_side(r.label), r.start_s, r.end_s, r.recognisable_s) for r in reps]
            events = run_detector(GestureDetector(detectors[id(f)], settings), t, j)
            results.append({"recording": str(f.rec.path), "tested": f.name, "held_out": f.held_out, "span_s": [round(float(t[0]), 2), round(float(t[-1]), 2)],
                            "repetitions": [r.__dict__ for r in reps], "events": [e.to_json() for e in events],
                            "matches": _score_fold(reps, events)})
        report["perturbations"][p.name] = {**summarise(results), "runs": runs, "folds": results}
    return report


# ------------------------------------------------------------------ synthetic scenes

# The issue's three scenes first (standing, walking, turning), then the other everyday movements.
NEGATIVE_SCENES = ("stand", "walk", "walk_towards", "turn", "scratch_head", "point", "cross_arms", "drink", "phone", "sit_down")
EVALUATION_SEED = 2000  # synthetic test data use seeds from here on; never train on them


def _synthetic_seed(label: str, k: int) -> int:
    """The k-th evaluation seed of a gesture or scene: each its own timings and noise."""
    names = (*GESTURE_NAMES, *NEGATIVE_SCENES)
    return EVALUATION_SEED + 10 * names.index(label) + k


# Seeds 0 and 1 of every scene were looked at while the gesture structure
# checks (GestureClassifier::check_structure) were chosen, seeds 2-5 when the
# bow's neck-rise check was added: the scenes' figures come from the next four.
SCENE_SEEDS = (6, 7, 8, 9)


def synthetic_negatives(scenes=NEGATIVE_SCENES, minutes: float = 2.0, jitter_px: float = 3.0, seeds=SCENE_SEEDS,
                        bundle_path: str | Path | None = None, settings=None) -> dict:
    """False gestures per minute on non-gesture scenes (every event is false)."""
    from .. import synth
    from ..gestures import GestureDetector, GestureSettings

    settings = settings or GestureSettings()
    out = {}
    for name in scenes:
        events, total_min = [], 0.0
        for s in seeds:
            seq = synth.scene(name, minutes * 60.0, capture=synth.Capture(jitter_px=jitter_px, seed=_synthetic_seed(name, s)))
            ev = run_detector(GestureDetector(bundle_path, settings), seq.time_s, seq.joints)
            events += [e.label for e in ev]
            total_min += (seq.time_s[-1] - seq.time_s[0]) / 60.0
        out[name] = {"minutes": round(total_min, 2), "false_gestures": len(events),
                     "per_minute": len(events) / total_min, "labels": sorted(set(events))}
    return out


def synthetic_held_out(labels=("pray", "bow"), repetitions: int = 10, jitter_px: float = 3.0, crop_hips: bool = True,
                       seeds=(0, 1), bundle_path: str | Path | None = None, settings=None) -> dict:
    """Recall / precision on synthetic gestures (seeds from EVALUATION_SEED)
    with the hips out of view and jitter."""
    from .. import synth
    from ..gestures import GestureDetector, GestureSettings

    settings = settings or GestureSettings()
    results = []
    for lab in labels:
        for s in seeds:
            seed = _synthetic_seed(lab, s)
            seq = synth.gesture(lab, repetitions, capture=synth.Capture(jitter_px=jitter_px, crop_hips=crop_hips, seed=seed))
            ev = run_detector(GestureDetector(bundle_path, settings), seq.time_s, seq.joints)
            results.append({"recording": f"synthetic {lab} seed {seed}", "matches": _score_fold(seq.repetitions, ev)})
    return summarise(results)


def synthetic_long_waves(repetitions: int = 5, cycles: int = 6, jitter_px: float = 3.0, seeds=(0, 1),
                         bundle_path: str | Path | None = None, settings=None) -> dict:
    """Waves that go on (``cycles`` full swings, ~1.4 s each): how soon after
    the raise and two swings they are reported (the issue's target: 2 s)."""
    from .. import synth
    from ..gestures import GestureDetector, GestureSettings

    settings = settings or GestureSettings()
    results = []
    for lab in ("wave_right", "wave_left"):
        for s in seeds:
            seed = _synthetic_seed(lab, s) + 5
            seq = synth.gesture(lab, repetitions, wave_cycles=cycles, capture=synth.Capture(jitter_px=jitter_px, seed=seed))
            ev = run_detector(GestureDetector(bundle_path, settings), seq.time_s, seq.joints)
            results.append({"recording": f"synthetic long {lab} seed {seed}", "matches": _score_fold(seq.repetitions, ev)})
    return summarise(results)


def synthetic_recordings(labels=GESTURE_NAMES, repetitions: int = 10, seeds=(0, 1)) -> list[LabelledRecording]:
    """Noise-free synthetic recordings of every gesture (seeds from
    EVALUATION_SEED; the generator's own repetitions as ground truth), to
    evaluate like real ones (:func:`evaluate_recordings` adds the perturbations)."""
    from .. import synth

    out = []
    for lab in labels:
        for s in seeds:
            seed = _synthetic_seed(lab, s)
            seq = synth.gesture(lab, repetitions, capture=synth.Capture(seed=seed))
            out.append(LabelledRecording(Path("synthetic") / f"{lab}_seed{seed}.csv", lab, seq.time_s,
                                         seq.joints, list(seq.repetitions), located=False))
    return out


# ------------------------------------------------------------------ output


def _fmt(v, pct=False):
    if v is None:
        return "-"
    return f"{v:.2f}" if not pct else f"{v:.0%}"


def format_table(report: dict) -> str:
    """Recall / precision per gesture (rows, as recorded) and perturbation
    (columns); in a mirrored column the row's gesture is seen with the other
    arm, so the cell is the other side's figure (wave_right row: wave_left)."""
    perts = list(report["perturbations"])

    def cell(p, g):
        mirrored = "mirror" in p.split(",")
        return report["perturbations"][p]["per_gesture"][_swap_side(g) if mirrored else g]

    present_g = [g for g in GESTURE_NAMES if any(cell(p, g)["repetitions"] for p in perts)]
    lines = ["| gesture | reps | " + " | ".join(perts) + " |", "|---|---|" + "---|" * len(perts)]
    for g in present_g:
        reps = max(cell(p, g)["repetitions"] // report["perturbations"][p].get("runs", 1) for p in perts)
        cells = [f"{_fmt(cell(p, g)['recall'])} / {_fmt(cell(p, g)['precision'])}" for p in perts]
        lines.append(f"| {g} | {reps} | " + " | ".join(cells) + " |")
    fp = [sum(c for c in report["perturbations"][p]["confusion"]["counts"][-1]) for p in perts]
    lines.append("| false events (no repetition) | | " + " | ".join(str(v) for v in fp) + " |")
    return "\n".join(lines)


def format_latency(report: dict) -> str:
    """Per gesture and perturbation: latency (s) of the right events from the
    repetition's end (median / max) and from its recognisable point (median)."""
    perts = list(report["perturbations"])

    def cell(p, g):
        return report["perturbations"][p]["per_gesture"][_swap_side(g) if "mirror" in p.split(",") else g]

    rows = [g for g in GESTURE_NAMES if any(cell(p, g)["repetitions"] for p in perts)]
    lines = ["| latency (s): end med / max, recognisable med | " + " | ".join(perts) + " |", "|---|" + "---|" * len(perts)]
    for g in rows:
        cells = []
        for p in perts:
            m = cell(p, g)
            cells.append(f"{_fmt(m['latency_end_s_median'])} / {_fmt(m['latency_end_s_max'])}, {_fmt(m['latency_recognisable_s_median'])}")
        lines.append(f"| {g} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
