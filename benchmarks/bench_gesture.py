"""Classifying one finished gesture: the core against the same computation in
Python with numpy / scipy / scikit-learn / hmmlearn, measured in one run.

    python benchmarks/bench_gesture.py [--quick] [--json OUT.json]
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
from _timing import median_us, require_bench_hooks

from hri_intent import _core, load_bundle, read_thesis_recording
from hri_intent.gestures import GestureDetector
from hri_intent.training.gestures import with_end

THESIS = Path(__file__).resolve().parents[1] / "data" / "thesis"  # the repository's copy (data/thesis/README.md)


def reference_pipeline(t, joints, knn, hmms):
    """Right arm + trunk: gated speed, cookbook smoothing, argrelextrema, angles, KNN, hmmlearn."""
    from scipy.signal import argrelextrema

    scale = np.median(np.hypot(*(joints[:, 2, :2] - joints[:, 5, :2]).T))
    dt = np.diff(t)
    segs = []
    for a, b, gate, vertical in ((4, 2, 1.0, False), (0, 8, 0.3, True)):
        rel = joints[:, a, :2] - joints[:, b, :2]
        d = np.diff(rel, axis=0)
        if vertical:
            d[:, 0] = 0
        v = np.r_[0, np.hypot(*d.T) / scale / dt]
        v[v < gate] = 0
        n = 5
        s = np.r_[v[n - 1 : 0 : -1], v, v[-2 : -n - 1 : -1]]
        w = np.bartlett(n)
        sm = np.convolve(w / w.sum(), s, mode="valid")[2 : 2 + len(v)]
        mx, mn = argrelextrema(sm, np.greater)[0], argrelextrema(sm, np.less)[0]
        bounds = [0, *[m for m in mn if mx.size and mx[0] < m < mx[-1]], len(v) - 1]
        for i in range(len(bounds) - 1):
            segs.append((bounds[i], bounds[i + 1], vertical))
    labels = []
    for b0, b1, vertical in sorted(segs):
        p, q = joints[b0, 4, :2] - joints[b0, 2, :2], joints[b1, 4, :2] - joints[b1, 2, :2]
        th = math.degrees(math.atan(q[1] / abs(q[0])) - math.atan(p[1] / abs(p[0])))
        p, q = joints[b0, 4, :2] - joints[b0, 3, :2], joints[b1, 4, :2] - joints[b1, 3, :2]
        ph = math.degrees(math.atan2(abs(q[1]), q[0]) - math.atan2(abs(p[1]), p[0]))
        feat = [0, 0, 0, 0, 10.0] if vertical else [th, 0, ph, 0, 0]
        labels.append(int(knn.predict([feat])[0]))
    obs = np.asarray(with_end(labels))[:, None]
    return max(hmms, key=lambda name: hmms[name].score(obs))


def sklearn_models(bundle_raw):
    from hmmlearn.hmm import CategoricalHMM
    from sklearn.neighbors import KNeighborsClassifier

    g = bundle_raw["models"]["gestures"]
    c = g["segment_classifier_geometric"]["classifier"]
    knn = KNeighborsClassifier(c["k"]).fit(np.asarray(c["X"]), np.asarray(c["labels"]))
    hmms = {}
    for name, h in g["hmm"].items():
        m = CategoricalHMM(n_components=len(h["startprob"]), init_params="", params="")
        m.n_features = len(h["emissionprob"][0])
        m.startprob_, m.transmat_, m.emissionprob_ = (
            np.asarray(h[k]) for k in ("startprob", "transmat", "emissionprob")
        )
        hmms[name] = m
    return knn, hmms


def run(quick: bool) -> list[dict]:
    number, repeat = (20, 5) if quick else (100, 9)
    rec = read_thesis_recording(THESIS / "hi_rigth_gesture" / "hi_r2.csv")
    sel = (rec.time_s >= 1.8) & (rec.time_s <= 8.6)
    t, j = rec.time_s[sel].copy(), rec.joints[sel].copy()
    det = GestureDetector()
    knn, hmms = sklearn_models(load_bundle()["raw"])
    ours_py = median_us(lambda: det.classifier.classify(t, j), number, repeat)
    ours = _core._bench_gesture_classify(det.classifier, t, j, 200 if quick else 2000, repeat)
    ref = median_us(lambda: reference_pipeline(t, j, knn, hmms), max(1, number // 10), repeat)
    labels = tuple(s["label"] for s in det.classifier.classify(t, j)["segments"])
    seq = list(labels)
    bank_core = median_us(lambda: det.classifier.classify_labels(seq), number, repeat)
    obs = np.asarray(with_end(seq))[:, None]
    bank_ref = median_us(lambda: [m.score(obs) for m in hmms.values()], max(1, number // 10), repeat)
    return [
        {
            "name": "gesture_classify",
            "ours_us": ours,
            "reference_us": ref,
            "ratio": ref / ours,
            "reference": f"numpy/scipy segmentation + Python angles + sklearn KNN + hmmlearn score ({len(t)} frames, "
            f"{len(labels)} segments); ours timed in C++ (segments, angles, labels, 7 HMMs)",
        },
        {
            "name": "gesture_classify_python_call",
            "ours_us": ours_py,
            "reference_us": ref,
            "ratio": ref / ours_py,
            "reference": "the same; ours through one Python call (arrays in, result dict out)",
        },
        {
            "name": "hmm_bank_score",
            "ours_us": bank_core,
            "reference_us": bank_ref,
            "ratio": bank_ref / bank_core,
            "reference": f"hmmlearn CategoricalHMM.score x {len(hmms)} models",
        },
    ]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json")
    args = ap.parse_args()
    require_bench_hooks()
    rows = run(args.quick)
    for r in rows:
        print(
            f"{r['name']:22s} ours {r['ours_us']:9.1f} us  ref {r['reference_us']:9.1f} us  ratio {r['ratio']:7.1f}  "
            f"{r['reference']}"
        )
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
