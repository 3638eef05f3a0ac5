"""Feature tables from the thesis datasets (the repository's ``data/thesis``).

:func:`extract_feature_tables` reads the thesis folder once into compact
arrays; :mod:`hri_intent.io.feature_tables` keeps them as an ``.npz`` (no
pickle). The package ships such a file so the default bundle can be retrained
without the thesis folder.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .. import _core
from ..io.recordings import csv_files, open_text, read_thesis_recording
from .gestures import load_gesture_sequences, pack_sequences
from .segment_annotation import annotated_segment_table, segmentation_only

__all__ = [
    "THESIS_HEAD_SESSION",
    "THESIS_POSTURE_SESSIONS",
    "THESIS_GAZE_SESSION",
    "THESIS_INTENT_SESSION",
    "extract_feature_tables",
]

# The sessions the published training scripts used.
THESIS_HEAD_SESSION = "fit_headpose15"
THESIS_POSTURE_SESSIONS = ("posture1", "posture2", "pose3", "posture4", "posture5")
THESIS_GAZE_SESSION = "12"
THESIS_INTENT_SESSION = "3"


def _read_columns(path: Path, names: list[str]) -> list[np.ndarray]:
    with open_text(path) as f:
        reader = csv.DictReader(f)
        missing = [n for n in names if reader.fieldnames is None or n not in reader.fieldnames]
        if missing:
            raise ValueError(f"{path}: missing columns {missing}")
        cols: list[list[float]] = [[] for _ in names]
        for line_no, row in enumerate(reader, start=2):
            try:
                for c, n in zip(cols, names):
                    c.append(float(row[n]))
            except (TypeError, ValueError) as e:
                raise ValueError(f"{path}:{line_no}: bad value: {e}") from None
    return [np.asarray(c, dtype=np.float64) for c in cols]


def _sessions(folder: Path, pattern: str) -> list[Path]:
    files = csv_files(folder, pattern)
    if not files:
        raise FileNotFoundError(f"no files {pattern} in {folder}")
    return files


def extract_feature_tables(data_dir: str | Path) -> dict[str, np.ndarray]:
    """Read every labelled thesis table/recording into flat arrays.

    Keys: ``head_angles`` (n, 3) rad, ``head_label``, ``head_session``;
    ``posture_width_px``, ``posture_ratio``, ``posture_label``, ``posture_session``;
    ``gaze_distance_m``, ``gaze_label``, ``gaze_session``; ``intent_score``,
    ``intent_label``, ``intent_session``; ``segment_angles_deg`` (n, 5) and
    ``segment_label`` (the published segment table); ``segment_geometric_*``
    (segments of the real recordings, annotated: see segment_annotation); ``hmm_seq_<gesture>`` (sequences, each
    ended by -1) and ``hmm_src_<gesture>``. Sessions are strings (file stems).
    """
    root = Path(data_dir)
    if not root.is_dir():
        raise FileNotFoundError(f"thesis data folder not found: {root}")
    t: dict[str, list] = {k: [] for k in ("head_angles", "head_label", "head_session")}

    for f in _sessions(root / "head_pose", "fit_headpose*.csv"):
        x, y, z, c = _read_columns(f, ["x_angle", "y_angle", "z_angle", "classification"])
        t["head_angles"].append(np.stack([x, y, z], axis=1))
        t["head_label"].append(c.astype(np.int64))
        t["head_session"].append(np.full(len(c), f.stem))

    posture: dict[str, list] = {
        k: [] for k in ("posture_width_px", "posture_ratio", "posture_label", "posture_session")
    }
    for f in _sessions(root / "pose", "*.csv"):
        rec = read_thesis_recording(f)
        if rec.target is None:
            continue
        width = np.asarray(_core.shoulder_width_px(rec.joints))
        ratio = np.asarray(_core.shoulder_width_ratio(rec.joints))
        keep = np.isfinite(width)
        posture["posture_width_px"].append(width[keep])
        posture["posture_ratio"].append(ratio[keep])
        posture["posture_label"].append(rec.target[keep])
        posture["posture_session"].append(np.full(int(keep.sum()), f.stem))

    gaze: dict[str, list] = {k: [] for k in ("gaze_distance_m", "gaze_label", "gaze_session")}
    for f in _sessions(root / "eye_gaze_distances", "distances*_yes.csv"):
        session = f.stem[len("distances") : -len("_yes")]
        for label, name in ((1, f), (0, f.with_name(f.name.replace("_yes", "_no")))):
            (d,) = _read_columns(name, ["Distances"])
            gaze["gaze_distance_m"].append(d)
            gaze["gaze_label"].append(np.full(len(d), label))
            gaze["gaze_session"].append(np.full(len(d), session))

    intent: dict[str, list] = {k: [] for k in ("intent_score", "intent_label", "intent_session")}
    for label, pattern in ((1, "intent_yes*.csv"), (0, "intent_no*.csv")):
        for f in _sessions(root / "intent_interaction", pattern):
            (s,) = _read_columns(f, ["Intent_prob"])
            intent["intent_score"].append(s)
            intent["intent_label"].append(np.full(len(s), label))
            intent["intent_session"].append(np.full(len(s), f.stem.split("_")[1][len("yes") if label else len("no") :]))

    out: dict[str, np.ndarray] = {}
    # Gesture tables: the segment features and the HMM training sequences.
    with open_text(root / "gestures_detection" / "data.csv") as f:
        seg = np.genfromtxt(f, delimiter=",", skip_header=1)
    if seg.ndim != 2 or seg.shape[1] != 6 or not np.all(np.isfinite(seg)):
        raise ValueError(f"{root / 'gestures_detection' / 'data.csv'}: expected 6 numeric columns")
    out["segment_angles_deg"] = seg[:, :5]
    out["segment_label"] = seg[:, 5].astype(np.int64)
    Xg, yg, src = annotated_segment_table(root, segmentation_only())
    out["segment_geometric_angles_deg"] = Xg
    out["segment_geometric_label"] = yg
    out["segment_geometric_source"] = np.asarray(src)
    seqs, source = load_gesture_sequences(root)
    for name, ss in seqs.items():
        out[f"hmm_seq_{name}"] = pack_sequences(ss)
        out[f"hmm_src_{name}"] = np.array(source[name])
    for group in (t, posture, gaze, intent):
        for k, parts in group.items():
            out[k] = np.concatenate(parts)
    for k in list(out):
        if k.endswith("_session"):
            out[k] = out[k].astype(str)
        elif k.endswith("_label"):
            out[k] = out[k].astype(np.int64)
    return out
