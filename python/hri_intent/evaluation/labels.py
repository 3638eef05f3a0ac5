"""Ground truth of the gesture evaluation: the labelled recordings and their repetitions.

Labels come from the thesis folder names (:data:`FOLDER_LABELS`) or from an
annotation file (JSON)::

    {"recordings": [{"path": "hi_rigth_gesture/hi_r1.csv", "label": "wave_right",
                     "repetitions": [[2.5, 10.6]]}]}

(paths relative to the annotation file; ``repetitions`` optional, each
[start_s, end_s] or [start_s, end_s, recognisable_s]; without the third the
recognisable point is the end). Without annotated repetitions they are
located from the kinematics (:func:`.repetitions.locate_repetitions`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.recordings import csv_files, read_thesis_recording
from .repetitions import locate_repetitions
from .synth import Repetition

__all__ = [
    "FOLDER_LABELS",
    "GESTURE_NAMES",
    "NONE",
    "MISSED",
    "LabelledRecording",
    "find_recordings",
    "read_annotations",
    "load_labelled",
    "swap_side",
]

FOLDER_LABELS = {
    "hi_rigth_gesture": "wave_right",
    "hi_left_gesture": "wave_left",
    "handshake_rigth_gesture": "handshake_right",
    "handshake_left_gesture": "handshake_left",
    "bow_gesture": "bow",
    "pray_gesture": "pray",
}
GESTURE_NAMES = ("handshake_right", "handshake_left", "wave_right", "wave_left", "bow", "pray")
NONE, MISSED = "none", "missed"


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
            files, single = (
                [f for d in (p, *sorted(q for q in p.rglob("*") if q.is_dir())) for f in csv_files(d, "*.csv")],
                False,
            )
        else:
            raise FileNotFoundError(f"no such file or folder: {p}")
        for f in files:
            if f.name.endswith("_sequences.csv"):
                continue
            label = FOLDER_LABELS.get(f.parent.name)
            if label is None:
                if single:
                    raise ValueError(
                        f"{f}: no label (folder {f.parent.name!r} is not a thesis gesture folder; use --annotations)"
                    )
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
        raise ValueError(f'{p}: expected {{"recordings": [{{"path", "label", "repetitions"}}, ...]}}')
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
                raise ValueError(
                    f"{where}: each repetition needs finite start_s < end_s (and recognisable_s between them)"
                )
        out.append(((p.parent / r["path"]).resolve(), r["label"], reps))
    return out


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


def swap_side(label: str) -> str:
    """A label seen in a mirror: its _right / _left swapped."""
    for a, b in (("_right", "_left"), ("_left", "_right")):
        if label.endswith(a):
            return label[: -len(a)] + b
    return label
