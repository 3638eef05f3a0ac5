"""Training of the gesture models (thesis Sec. 3.4.2, Experiences 6-7).

* Segment classifier: 5-fold CV over the thesis grid (SVC C, gamma in
  {0.01, ..., 100}, KNN k 1..10) on ``gestures_detection/data.csv``
  (thesis choice: KNN k = 2).
* One discrete HMM per gesture plus a no-gesture model, hmmlearn's
  CategoricalHMM with 11 hidden states (as the published code) over the 11
  segment labels and an end symbol, fitted on the ``*_sequences.csv`` files
  with fixed seeds. Each file holds one extra column listing every label once
  (the original author's way to give every symbol an emission probability);
  it is dropped here, because it also teaches e.g. the right-handshake model
  that a lone forearm swing is a handshake; the uniform smoothing below gives
  every symbol its small probability instead.
"""

from __future__ import annotations

import csv
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from .. import _core
from ..bundle import GESTURE_LABELS as GESTURES  # one list of gesture names
from ..gestures import END_SYMBOL, N_SYMBOLS
from ..io.recordings import csv_files, open_text
from .export import classifier_to_json, hmm_to_json
from .model_selection import select_model, selection_report

__all__ = [
    "GESTURES",
    "SEQUENCE_FILES",
    "N_SYMBOLS",
    "read_sequences",
    "load_gesture_sequences",
    "fit_hmm",
    "hmm_to_json",
    "train_gesture_models",
]

NO_GESTURE = "none"
SEQUENCE_FILES = {
    "handshake_right": "handshake_rigth_gesture/handshake_r_sequences.csv",
    "handshake_left": "handshake_left_gesture/handshake_l_sequences.csv",
    "wave_right": "hi_rigth_gesture/hi_r_sequences.csv",
    "wave_left": "hi_left_gesture/hi_l_sequences.csv",
    "bow": "bow_gesture/bow_sequences.csv",
    "pray": "pray_gesture/pray_sequences.csv",
    NO_GESTURE: "gestures_detection/nogest_sequences.csv",
}
N_SEGMENT_LABELS = 11  # segment labels 0..10 (3 is unused)
N_STATES = 11


def read_sequences(path: str | Path) -> list[list[int]]:
    """Each column is one sequence read top to bottom; an empty cell ends it."""
    p = Path(path)
    with open_text(p) as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ValueError(f"{p}: no sequences")
    width = len(rows[0])
    seqs: list[list[int]] = [[] for _ in range(width)]
    ended = [False] * width
    for line_no, row in enumerate(rows[1:], start=2):
        for c in range(width):
            cell = row[c].strip() if c < len(row) else ""
            if not cell:
                ended[c] = True
                continue
            if ended[c]:
                raise ValueError(f"{p}:{line_no}: sequence {c + 1} continues after an empty cell")
            try:
                v = int(float(cell))
            except ValueError:
                raise ValueError(f"{p}:{line_no}: not a segment label: {cell!r}") from None
            if not 0 <= v < N_SEGMENT_LABELS:
                raise ValueError(f"{p}:{line_no}: segment label {v} outside 0..{N_SEGMENT_LABELS - 1}")
            seqs[c].append(v)
    return [s for s in seqs if s]


def load_gesture_sequences(data_dir: str | Path) -> tuple[dict[str, list[list[int]]], dict[str, str]]:
    """Sequences per gesture (+ "none") and where each set came from."""
    root = Path(data_dir)
    out, source = {}, {}
    for name, rel in SEQUENCE_FILES.items():
        f = root / rel
        if not csv_files(root, rel):
            raise FileNotFoundError(f"missing HMM training sequences: {f}")
        seqs = read_sequences(f)
        out[name] = [s for s in seqs if s != list(range(N_SEGMENT_LABELS))]
        source[name] = rel
    return out, source


# Probability mass mixed uniformly into every HMM distribution after fitting:
# the training sequences are few and nearly identical, so EM leaves exact
# zeros (unseen transitions, a state with an all-zero row) that make any
# slightly different real sequence impossible (-inf) under every model.
HMM_SMOOTHING = 1e-3


def collapse_repeats(seq: list[int]) -> list[int]:
    """One raise split by a dip in speed is still one raise: drop immediate repeats."""
    return [v for i, v in enumerate(seq) if i == 0 or v != seq[i - 1]]


def with_end(seq: list[int]) -> list[int]:
    return [*collapse_repeats(seq), END_SYMBOL]


def _smooth_rows(p: np.ndarray, eps: float) -> np.ndarray:
    p = np.atleast_2d(np.asarray(p, float)).copy()
    sums = p.sum(axis=1, keepdims=True)
    p = np.where(sums > 0, p / np.where(sums > 0, sums, 1), 1.0 / p.shape[1])
    return (1 - eps) * p + eps / p.shape[1]


def fit_hmm(
    seqs: list[list[int]], seed: int = 0, n_states: int = N_STATES, collapse: bool = True, end: bool = True
) -> Any:
    """CategoricalHMM over the segment labels plus the end symbol (the
    shipped design: repeats collapsed, end symbol appended; ``collapse`` /
    ``end`` False for the design variants of the README's comparison)."""
    import logging

    from hmmlearn.hmm import CategoricalHMM

    ended = [(collapse_repeats(s) if collapse else list(s)) + ([END_SYMBOL] if end else []) for s in seqs]
    X = np.concatenate(ended)[:, None]
    lengths = [len(s) for s in ended]
    m = CategoricalHMM(
        n_components=n_states,
        n_features=N_SYMBOLS if end else N_SEGMENT_LABELS,
        n_iter=100,
        tol=1e-4,
        random_state=seed,
    )
    log = logging.getLogger("hmmlearn")
    level = log.level
    log.setLevel(logging.ERROR)  # "degenerate solution" / "zero-sum rows" chatter on tiny data
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            m.fit(X, lengths)
    finally:
        log.setLevel(level)
    m.startprob_ = _smooth_rows(m.startprob_, HMM_SMOOTHING)[0]
    m.transmat_ = _smooth_rows(m.transmat_, HMM_SMOOTHING)
    m.emissionprob_ = _smooth_rows(m.emissionprob_, HMM_SMOOTHING)
    return m


def _core_hmm(m: Any) -> Any:
    return _core.DiscreteHmm(list(m.startprob_), m.transmat_, m.emissionprob_)


def _bank_predict(bank: dict[str, Any], seq: list[int]) -> str:
    """The model (core HMMs) with the highest forward log-likelihood."""
    best, best_ll = None, -np.inf
    obs = np.asarray(with_end(seq))
    for name, h in bank.items():
        ll = h.score(obs)
        if ll > best_ll:
            best, best_ll = name, ll
    return best if best is not None else NO_GESTURE


def hmm_cross_validation(seqs: dict[str, list[list[int]]], folds: int = 5, seed: int = 0) -> dict[str, Any]:
    """k-fold over each gesture's sequences: fit the bank on the rest, classify the held-out ones."""
    rng = np.random.default_rng(seed)
    fold_of = {name: rng.permutation(len(s)) % folds for name, s in seqs.items()}
    correct = total = 0
    names = list(seqs)
    confusion = np.zeros((len(names), len(names)), dtype=int)  # rows: true gesture, columns: the bank's answer
    per: dict[str, list[int]] = {name: [0, 0] for name in seqs}
    for k in range(folds):
        bank = {
            name: _core_hmm(fit_hmm([s for s, f in zip(ss, fold_of[name]) if f != k], seed))
            for name, ss in seqs.items()
        }
        for name, ss in seqs.items():
            for s, f in zip(ss, fold_of[name]):
                if f == k:
                    guess = _bank_predict(bank, s)
                    confusion[names.index(name), names.index(guess)] += 1
                    ok = guess == name
                    correct += ok
                    total += 1
                    per[name][0] += ok
                    per[name][1] += 1
    return {
        "cv_accuracy": correct / total,
        "folds": folds,
        "per_gesture": {n: c / t for n, (c, t) in per.items()},
        "confusion": {"labels": names, "matrix": confusion.tolist()},
    }


def _segment_confusion(chosen: dict, X: np.ndarray, y: np.ndarray, n_jobs: int | None) -> dict[str, Any]:
    """Confusion of the chosen segment classifier over the same 5 folds as its CV accuracy."""
    from sklearn.metrics import confusion_matrix
    from sklearn.model_selection import cross_val_predict
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    est = SVC(C=chosen["C"], gamma=chosen["gamma"]) if chosen["model"] == "svc" else KNeighborsClassifier(chosen["k"])
    labels = np.unique(y)
    pred = cross_val_predict(est, X, y, cv=5, n_jobs=n_jobs)
    return {"labels": labels.astype(int).tolist(), "matrix": confusion_matrix(y, pred, labels=labels).tolist()}


def train_gesture_models(
    tables: dict[str, np.ndarray], n_jobs: int | None = -1, progress: Callable[[], None] | None = None
) -> tuple[dict, dict]:
    """Segment classifier + HMM bank from the feature tables (:mod:`.thesis_data`);
    returns (bundle section, report section). ``progress``: called once per cross-validation."""
    X, y = tables["segment_angles_deg"], tables["segment_label"]
    seqs = {name: _unpack(tables[f"hmm_seq_{name}"]) for name in (*GESTURES, NO_GESTURE)}
    source = {name: str(tables[f"hmm_src_{name}"]) for name in (*GESTURES, NO_GESTURE)}
    sel = select_model(X, y, n_jobs, progress)
    Xg, yg = tables["segment_geometric_angles_deg"], tables["segment_geometric_label"]
    sel_g = select_model(Xg, yg, n_jobs, progress)
    loro = _leave_one_recording_out(sel_g["chosen"], Xg, yg, tables["segment_geometric_source"])
    models = {name: fit_hmm(ss, seed=0) for name, ss in seqs.items()}
    cv = hmm_cross_validation(seqs)
    if progress:
        progress()
    section = {
        # thesis mode: the published segment table and angle convention
        "segment_classifier": {
            "classifier": classifier_to_json(sel["classifier"], sel["platt"]),
            "chosen": sel["chosen"],
            "cv_accuracy": sel["cv_accuracy"],
            "angles": "published",
        },
        # default mode: segments of the real recordings, geometric angles (segment_annotation)
        "segment_classifier_geometric": {
            "classifier": classifier_to_json(sel_g["classifier"], sel_g["platt"]),
            "chosen": sel_g["chosen"],
            "cv_accuracy": sel_g["cv_accuracy"],
            "angles": "geometric",
        },
        "hmm": {
            name: {**hmm_to_json(m), "source": source[name], "n_sequences": len(seqs[name])}
            for name, m in models.items()
        },
        "labels": list(GESTURES),
        "no_gesture": NO_GESTURE,
    }
    report = {
        "segments": {
            **selection_report(sel),
            "n_segments": int(len(y)),
            "confusion": _segment_confusion(sel["chosen"], X, y, n_jobs),
            "geometric": {
                **selection_report(sel_g),
                "confusion": _segment_confusion(sel_g["chosen"], Xg, yg, n_jobs),
                "cv_accuracy_leave_one_recording_out": loro,
                "n_segments": int(len(yg)),
                "label_counts": {int(k): int(v) for k, v in zip(*np.unique(yg, return_counts=True))},
            },
        },
        "hmm": {**cv, "n_states": N_STATES, "sources": source},
    }
    return section, report


def _leave_one_recording_out(chosen: dict, X: np.ndarray, y: np.ndarray, source: np.ndarray) -> float:
    """Accuracy on each wave / handshake recording (with its mirror image) of a
    model fitted on all the other segments. bow.csv is never held out: it is
    the only recording with trunk segments (labels 9, 10)."""
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    groups = np.array([str(s).replace(" (mirrored)", "") for s in source])
    right = total = 0
    for g in np.unique(groups):
        if "bow" in g:
            continue
        test = groups == g
        est = (
            SVC(C=chosen["C"], gamma=chosen["gamma"]) if chosen["model"] == "svc" else KNeighborsClassifier(chosen["k"])
        )
        est.fit(X[~test], y[~test])
        right += int(np.sum(est.predict(X[test]) == y[test]))
        total += int(test.sum())
    return right / total


def pack_sequences(seqs: list[list[int]]) -> np.ndarray:
    """Sequences as one int array: each followed by -1 (for the .npz tables)."""
    return np.concatenate([np.r_[np.asarray(s, np.int64), -1] for s in seqs])


def _unpack(a: np.ndarray) -> list[list[int]]:
    out, cur = [], []
    for v in a.tolist():
        if v < 0:
            out.append(cur)
            cur = []
        else:
            cur.append(int(v))
    return out
