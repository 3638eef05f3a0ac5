"""The shipped bundle's default-mode intent model as plain numbers for intent_frame.cpp.

Line 1: gaze_threshold_m intent_threshold w_gaze w_posture w_head eye_gaze_max_distance_m
min_joint_confidence use_eye_gaze; then the head-pose SVC (face_direction) and the
posture SVC (shoulder_width_ratio), each as: n_classes n_sv n_features n_pairs gamma,
classes, n_support, support vectors (row-major), dual coefficients (row-major),
intercepts, Platt A, Platt B (libsvm's internal convention, as in the bundle).
"""

from __future__ import annotations

import sys

from hri_intent import PotentialIntentDetector


def svc_lines(c: dict) -> list[str]:
    nc, sv = len(c["classes"]), c["support_vectors"]
    npair = nc * (nc - 1) // 2
    flat = lambda rows: " ".join(repr(float(v)) for r in rows for v in r)  # noqa: E731
    return [
        f"{nc} {len(sv)} {len(sv[0])} {npair} {float(c['gamma'])!r}",
        " ".join(str(int(v)) for v in c["classes"]),
        " ".join(str(int(v)) for v in c["n_support"]),
        flat(sv),
        flat(c["dual_coef"]),
        flat([c["intercept"]]),
        flat([c["prob_a"]]),
        flat([c["prob_b"]]),
    ]


def main() -> int:
    d = PotentialIntentDetector()  # default mode
    cfg = d.config
    assert (cfg.head_pose.representation, cfg.head_pose.alignment, cfg.posture.feature) == (
        "face_direction",
        "look_at",
        "shoulder_width_ratio",
    ), "intent_frame.cpp builds the default mode"
    f, models = cfg.fusion, d.bundle["raw"]["models"]
    out = [
        " ".join(
            map(
                repr,
                [
                    float(d.gaze_threshold_m),
                    float(d.intent_threshold),
                    f.w_gaze,
                    f.w_posture,
                    f.w_head,
                    cfg.gaze.eye_max_distance_m,
                    cfg.posture.min_joint_confidence,
                ],
            )
        )
        + f" {int(cfg.gaze.use_eye_gaze)}"
    ]
    for part, key in (("head_pose", "face_direction"), ("posture", "shoulder_width_ratio")):
        c = models[part][key]["classifier"]
        assert c["type"] == "svc", f"{part}/{key}: intent_frame.cpp reads SVCs only"
        out += svc_lines(c)
    sys.stdout.write("\n".join(out) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
