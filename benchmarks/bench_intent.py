"""Potential-intent micro-benchmarks: the core against the scikit-learn /
scipy reference (the thesis's per-frame Python computation), same run.

    python benchmarks/bench_intent.py [--quick] [--json OUT.json]

Each row: median microseconds per call over repeats, for ours and the
reference, and ratio = reference / ours. Machines are shared and noisy:
quote ratios, not absolute times.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import time
import warnings

import numpy as np
from _timing import median_us, require_bench_hooks

from hri_intent import IntentConfig, PotentialIntentDetector, _core, load_bundle
from hri_intent.config import HeadPoseConfig
from hri_intent.io.feature_tables import (
    bundled_feature_tables_path,
    load_feature_tables,
)


def sklearn_models(tables):
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC

    sel = tables["head_session"] == "fit_headpose15"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)
        svc = SVC(C=1, gamma=10, probability=True, random_state=0).fit(
            tables["head_angles"][sel], tables["head_label"][sel]
        )
    ps = np.concatenate(
        [
            np.flatnonzero(tables["posture_session"] == s)
            for s in ("posture1", "posture2", "pose3", "posture4", "posture5")
        ]
    )
    knn = KNeighborsClassifier(9).fit(tables["posture_width_px"][ps, None], tables["posture_label"][ps])
    return svc, knn


def thesis_python_frame(svc, knn, T_mm, R_rad, shoulder_px):
    """The published per-frame computation, in Python with scipy and scikit-learn."""
    from scipy.spatial.transform import Rotation

    p = np.asarray(T_mm) / 1000.0
    alfa = math.atan(p[0] / p[2])
    RY = Rotation.from_euler("y", alfa).as_matrix()
    beta = math.atan(p[1] / (p[2] / math.cos(alfa)))
    RX = Rotation.from_euler("x", beta).as_matrix()
    Rh = (
        Rotation.from_euler("y", math.pi).as_matrix()
        @ Rotation.from_euler("ZYX", [-R_rad[2], R_rad[1], -R_rad[0]]).as_matrix()
    )
    z, y, x = Rotation.from_matrix(RY @ RX @ Rh).as_euler("ZYX")
    forward = Rh[:, 2]
    d = min(1.0, math.hypot(p[2] * forward[0] / -forward[2], p[2] * forward[1] / -forward[2]))
    eye = 0.5 + 0.5 * (0.37 - d) / 0.37 if d <= 0.37 else 0.5 * (1 - d) / 0.63
    head = svc.predict_proba([[x, y, z]])[0, 1]
    posture = knn.predict_proba([[shoulder_px]])[0, 1]
    p_int = 0.47 * eye + 0.38 * posture + 0.15 * head
    return p_int >= 0.45


def run(quick: bool) -> list[dict]:
    number, repeat = (50, 5) if quick else (200, 9)
    tables = load_feature_tables(bundled_feature_tables_path())
    svc, knn = sklearn_models(tables)
    b = load_bundle()
    core_svc = b["head_pose"]["thesis_euler"]
    core_knn = b["posture"]["shoulder_width_px"]
    x_head = tables["head_angles"][:1].copy()
    x_post = np.array([[170.0]])
    batch_head = tables["head_angles"][:1000].copy()
    batch_post = tables["posture_width_px"][:1000, None].copy()
    rows = []

    def add(name, ours, ref, reference, per=1):
        rows.append(
            {
                "name": name,
                "ours_us": ours / per,
                "reference_us": ref / per if ref is not None else None,
                "ratio": (ref / ours) if ref is not None else None,
                "reference": reference,
            }
        )

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)
        add(
            "head_svc_proba_1",
            median_us(lambda: core_svc.predict_proba(x_head), number, repeat),
            median_us(lambda: svc.predict_proba(x_head), number, repeat),
            "sklearn SVC.predict_proba, 1 sample",
        )
        add(
            "head_svc_proba_batch1000_per_sample",
            median_us(lambda: core_svc.predict_proba(batch_head), 3, repeat),
            median_us(lambda: svc.predict_proba(batch_head), 3, repeat),
            "sklearn SVC.predict_proba, 1000 samples",
            per=1000,
        )
        add(
            "posture_knn_proba_1",
            median_us(lambda: core_knn.predict_proba(x_post), number, repeat),
            median_us(lambda: knn.predict_proba(x_post), number, repeat),
            "sklearn KNeighborsClassifier.predict_proba, 1 sample",
        )
        add(
            "posture_knn_proba_batch1000_per_sample",
            median_us(lambda: core_knn.predict_proba(batch_post), 3, repeat),
            median_us(lambda: knn.predict_proba(batch_post), 3, repeat),
            "sklearn KNN.predict_proba, 1000 samples",
            per=1000,
        )

        det = PotentialIntentDetector(config=IntentConfig.thesis())
        T, R = np.array([40.0, -80.0, 1000.0]), np.array([0.05, -0.1, 0.02])
        face_rot = _core.openface_rotation(*R)[None]
        joints = np.zeros((1, 25, 3))
        joints[0, [1, 2, 5, 8]] = [[320, 200, 0.9], [235, 200, 0.9], [405, 200, 0.9], [320, 350, 0.9]]
        one = (
            np.ones(1, bool),
            T[None] / 1000,
            face_rot,
            np.zeros((1, 3)),
            np.zeros((1, 3)),
            np.zeros(1, bool),
            joints,
            np.ones(1, bool),
        )
        ref_frame = median_us(lambda: thesis_python_frame(svc, knn, T, R, 170.0), number, repeat)
        exact_head = PotentialIntentDetector(config=IntentConfig(head_pose=HeadPoseConfig(grid_step_rad=0.0)))
        for mode, d in (("", PotentialIntentDetector()), ("_exact_head", exact_head), ("_thesis_mode", det)):
            core = _core._bench_intent_person(
                d.model, T / 1000, face_rot[0], joints[0], 2000 if quick else 20000, repeat
            )
            add(
                f"intent_per_person_frame{mode}",
                core,
                ref_frame,
                f"thesis-style Python frame (scipy rotations + sklearn predict_proba), 1 person; ours timed in C++ "
                f"({'thesis' if mode == '_thesis_mode' else 'default'} mode"
                f"{', head model summed exactly' if mode == '_exact_head' else ''}: features, SVM/KNN scores, fusion)",
            )
        # The head model's table fills as faces visit it: a recording's head angles in their order,
        # through a fresh detector (every table node computed on the way), against the exact sum.
        seq = np.asarray(_core.face_direction_angles_from_thesis(tables["head_angles"][:2000]))
        nan = np.full(len(seq), np.nan)

        def first_pass_us():
            fresh = PotentialIntentDetector()  # built outside the timing (loading the bundle is not scoring)
            t0 = time.perf_counter()
            fresh.score_features(seq, nan, nan)
            return (time.perf_counter() - t0) * 1e6

        add(
            "head_grid_first_pass_per_frame",
            statistics.median(first_pass_us() for _ in range(repeat)),
            median_us(lambda: exact_head.score_features(seq, nan, nan), 1, 3),
            "the head model summed exactly; ours: a fresh detector's table filled on the way (2000 frames of "
            "the thesis recordings in order, one Python call)",
            per=len(seq),
        )
        # one frame's arrays into a PeopleBatch (checked once) and scored: the per-frame work of a Python caller
        fields = (
            "face_present",
            "head_position_m",
            "head_rotation",
            "gaze_left",
            "gaze_right",
            "eyes_valid",
            "joints",
            "body_present",
        )

        def batch(arrays):
            return _core.PeopleBatch(**dict(zip(fields, arrays)))

        add(
            "intent_per_person_frame_python_call",
            median_us(lambda: det.score_arrays(batch(one)), number, repeat),
            ref_frame,
            "the same; ours through one Python call (thesis mode)",
        )
        n = 16
        many = tuple(np.repeat(a, n, axis=0) for a in one)
        add(
            "intent_per_person_frame_batch16",
            median_us(lambda: det.score_arrays(batch(many)), number, repeat),
            ref_frame * n,
            "the same Python frame, 16 people",
            per=n,
        )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json", help="write the rows as JSON")
    args = ap.parse_args()
    require_bench_hooks()
    rows = run(args.quick)
    print(
        f"machine: {platform.machine()} {platform.processor() or ''} python {platform.python_version()}; "
        "one process, one thread"
    )
    print(f"{'name':42s} {'ours_us':>10s} {'ref_us':>10s} {'ratio':>8s}  reference")
    for r in rows:
        ref = f"{r['reference_us']:10.2f}" if r["reference_us"] is not None else f"{'-':>10s}"
        ratio = f"{r['ratio']:8.1f}" if r["ratio"] is not None else f"{'-':>8s}"
        print(f"{r['name']:42s} {r['ours_us']:10.2f} {ref} {ratio}  {r['reference']}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
