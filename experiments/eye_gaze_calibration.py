"""The eye-contact score calibrated on eyes of known gaze, and its reliability plot.

    python experiments/eye_gaze_calibration.py [OUT.png] [--manifest INTENT_MANIFEST.json]

Synthetic eyes (the model of ``eye_gaze`` itself: both eyeballs placed by the face model's
corners, turned by a known angle) under the conventions of the Columbia Gaze data set (Smith et
al., UIST 2013): the gaze turned horizontally by 0, 5, 10, 15, 20 or 30 degrees to either side of
the line to the camera, the head turned by 0 or +-15 degrees, ``DISTANCES_M`` from a 640x480
60-degree camera, the eyes gated as the front end gates them (vision.eye_min_width_px), with the
face mesh's landmark noise: Gaussian, ``NOISE_OF_WIDTH`` of the eye's width on every point, the
level at which eyes looking into the camera measure as the development set's frontal lookers do
(median about 7 degrees off). A person "looks into the camera" within ``CONTACT_CONE_DEG`` of it
(people judge eye contact within a cone of about +-5 degrees; Columbia's 0 and 5 degrees). Half
the synthetic faces are the calibration half (odd seeds), half the check: the eye-contact score
``1 / (1 + exp((angle - a) / w))`` of the measured angle is fitted by logistic regression on the
first half and its reliability (binned score vs the fraction that truly look) shown on the second
half. The angle ``KEEP_LOOKERS`` of the calibration half's lookers stay below is printed beside
the fusion's veto angle (intent.gaze.eye_aside_deg, the shipped default: chosen on the development
sets, at or beyond that angle so that only eyes clearly aside veto), and the fraction of each true
angle the veto catches; the score's scale w is intent.gaze.eye_contact_width_deg.

With ``--manifest``, the same angle measured by the MediaPipe front end on the stills of an
``evaluate-footage`` manifest whose persons carry a ``category`` (the development set's:
look_frontal, look_small, eyes_aside, ...), printed per person: numbers only, nothing of the
pictures is kept.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

CONTACT_CONE_DEG = 5.0
KEEP_LOOKERS = 0.95
ANGLES_DEG = (0.0, 5.0, 10.0, 15.0, 20.0, 30.0)
HEAD_YAWS_DEG = (-15.0, 0.0, 15.0)
NOISE_OF_WIDTH = 0.04
DISTANCES_M = (0.6, 2.0)  # eyes 8-28 px wide: the ones the front end reads
LID_HALF_OPENING_MM = 4.5


def _yaw(deg: float) -> np.ndarray:
    a = math.radians(deg)
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


def synthetic_eyes(
    gaze_deg: float, head_yaw_deg: float, distance_m: float, rng: np.random.Generator, noise_of_width: float
) -> tuple[dict[str, tuple[np.ndarray, ...]], np.ndarray, np.ndarray, np.ndarray]:
    """Both eyes' landmarks (px: image-left corner, image-right corner, upper lid, lower lid, iris) of a
    head ``distance_m`` in front of the camera turned by ``head_yaw_deg``, the eyes looking
    ``gaze_deg`` horizontally off the line to the camera (+ = to the image right); with the head's
    rotation R (OpenFace convention, as the front end gives it), its position t (m) and K."""
    from hri_intent.vision.calibration import camera_matrix
    from hri_intent.vision.geometry import EYE_CENTRE_MM, EYE_RADIUS_MM, EYE_SPAN_MM

    K = camera_matrix((640, 480), 60.0)
    t = np.array([0.0, 0.0, distance_m * 1000.0])
    R = _yaw(head_yaw_deg)
    to_camera = -t / np.linalg.norm(t)
    look = _yaw(gaze_deg) @ to_camera
    out = {}
    for side, mid_head in (("right", np.array([-30.0, 1.0, 5.0])), ("left", np.array([30.0, 1.0, 5.0]))):
        m = t + R @ mid_head
        span = R @ EYE_SPAN_MM[side]
        a, b = m - span / 2, m + span / 2
        centre = m + R @ EYE_CENTRE_MM
        iris = centre + EYE_RADIUS_MM * look
        lids = m + R @ [0, -LID_HALF_OPENING_MM, 0], m + R @ [0, LID_HALF_OPENING_MM, 0]
        uv = [(K @ q)[:2] / (K @ q)[2] for q in (a, b, *lids, iris)]
        width = float(np.linalg.norm(uv[1] - uv[0]))
        out[side] = tuple(p + rng.normal(0, noise_of_width * width, 2) for p in uv)
    return out, R, t / 1000.0, K


def off_camera_deg(head_m: np.ndarray, gaze_left: np.ndarray, gaze_right: np.ndarray) -> float:
    """The angle (degrees) between the mean of the two eye vectors and the line from the head to the
    camera (the core's eye_off_camera_rad, which the fusion's veto reads)."""
    g = gaze_left / np.linalg.norm(gaze_left) + gaze_right / np.linalg.norm(gaze_right)
    to_camera = -np.asarray(head_m, float) / np.linalg.norm(head_m)
    return math.degrees(math.atan2(float(np.linalg.norm(np.cross(g, to_camera))), float(g @ to_camera)))


def measured_angle_deg(eyes: dict, R: np.ndarray, t_m: np.ndarray, K: np.ndarray) -> float:
    """``off_camera_deg`` of the eye vectors ``eye_gaze`` reads from the landmarks; NaN without eyes."""
    from hri_intent.vision.config import VisionConfig
    from hri_intent.vision.geometry import eye_gaze

    g = {side: eye_gaze(*pts, R, K, side, VisionConfig().eye_min_width_px) for side, pts in eyes.items()}
    if not all(np.all(np.isfinite(v)) for v in g.values()):
        return math.nan
    return off_camera_deg(t_m, g["left"], g["right"])


def synthetic_set(
    seeds: range, noise_of_width: float = None, per_cell: int = 20
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(true angle deg, measured angle deg, looks) over the Columbia-style grid, ``per_cell`` faces
    per (angle, side, head yaw) and seed, at random distances of DISTANCES_M, the eyes gated as the
    front end gates them (vision.eye_min_width_px)."""
    noise_of_width = NOISE_OF_WIDTH if noise_of_width is None else noise_of_width
    true, measured = [], []
    for seed in seeds:
        rng = np.random.default_rng(seed)
        for angle in ANGLES_DEG:
            for sign in (-1.0, 1.0) if angle else (1.0,):
                for yaw in HEAD_YAWS_DEG:
                    for _ in range(per_cell * (2 if angle == 0 else 1)):  # as many at 0 as at +-5 etc.
                        eyes, R, t, K = synthetic_eyes(
                            sign * angle, yaw, rng.uniform(*DISTANCES_M), rng, noise_of_width
                        )
                        true.append(angle)
                        measured.append(measured_angle_deg(eyes, R, t, K))
    true_a, meas_a = np.array(true), np.array(measured)
    ok = np.isfinite(meas_a)
    return true_a[ok], meas_a[ok], true_a[ok] <= CONTACT_CONE_DEG


def fit_score(measured_deg: np.ndarray, looks: np.ndarray) -> tuple[float, float]:
    """(eye_aside_deg, eye_contact_width_deg) of the logistic score by maximum likelihood."""
    from sklearn.linear_model import LogisticRegression

    lr = LogisticRegression(C=1e6).fit(measured_deg.reshape(-1, 1), looks.astype(int))
    slope, intercept = float(lr.coef_[0, 0]), float(lr.intercept_[0])
    return -intercept / slope, -1.0 / slope


def score(angle_deg: np.ndarray, aside_deg: float, width_deg: float) -> np.ndarray:
    return 1.0 / (1.0 + np.exp((np.asarray(angle_deg) - aside_deg) / width_deg))


def reliability(scores: np.ndarray, looks: np.ndarray, bins: int = 10) -> list[tuple[float, float, int]]:
    """(mean score, fraction looking, count) per score bin with samples."""
    edges = np.linspace(0, 1, bins + 1)
    idx = np.clip(np.digitize(scores, edges) - 1, 0, bins - 1)
    return [
        (float(scores[idx == k].mean()), float(looks[idx == k].mean()), int(np.sum(idx == k)))
        for k in range(bins)
        if np.any(idx == k)
    ]


def development_angles(manifest: str) -> list[tuple[str, str, float, float]]:
    """(category, name, eye width px, eye angle deg) for every person of the manifest's stills whose
    face the front end finds in the person's box, with eye vectors (NaN angle: eyes gated)."""
    import json
    from pathlib import Path

    import cv2

    from hri_intent.vision.calibration import camera_matrix
    from hri_intent.vision.config import VisionConfig
    from hri_intent.vision.front_end import MediaPipeFrontEnd

    root = Path(manifest).parent
    rows = []
    for item in json.loads(Path(manifest).read_text())["items"]:
        if "still_s" not in item:
            continue
        img = cv2.imread(str(root / item["source"]))
        K = camera_matrix((img.shape[1], img.shape[0]), VisionConfig().fov_deg)
        with MediaPipeFrontEnd(VisionConfig(max_faces=6, workers=1)) as fe:
            frame = None
            for i in range(3):  # the still as a clip's first frames: its faces settle
                frame = fe.process(img, i / 30.0, i)
        for person in item["persons"]:
            x0, y0, x1, y1 = person["boxes"]["0"]
            for p in frame.people:
                f = p.face
                if f is None:
                    continue
                u, v, _ = K @ (f.head_position_m / f.head_position_m[2])
                if not (x0 <= u <= x1 and y0 <= v <= y1):
                    continue
                angle = math.nan
                if f.gaze_left is not None:
                    angle = off_camera_deg(f.head_position_m, f.gaze_left, f.gaze_right)
                head = math.degrees(
                    math.acos(
                        np.clip(
                            -f.head_rotation[:, 2] @ (-f.head_position_m / np.linalg.norm(f.head_position_m)), -1, 1
                        )
                    )
                )
                rows.append((person["category"], person.get("name", ""), head, angle))
                break
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", nargs="?", help="PNG to draw the reliability plot into")
    ap.add_argument("--manifest", help="evaluate-footage manifest with categories (stills measured)")
    args = ap.parse_args()

    true_fit, meas_fit, looks_fit = synthetic_set(range(1, 20, 2))
    aside, width = fit_score(meas_fit, looks_fit)
    true_chk, meas_chk, looks_chk = synthetic_set(range(0, 20, 2))
    s = score(meas_chk, aside, width)
    print(f"eye-contact score fitted on {len(meas_fit)} synthetic faces: 0.5 at {aside:.1f} deg, width {width:.2f} deg")
    print("true angle  measured (median, 90th pct)  mean score  (check half)")
    for a in ANGLES_DEG:
        m = meas_chk[true_chk == a]
        mean_score = score(m, aside, width).mean()
        print(f"  {a:4.0f} deg   {np.median(m):5.1f} {np.percentile(m, 90):5.1f} deg          {mean_score:.2f}")
    rel = reliability(s, looks_chk)
    print("reliability (check half): score bin mean -> fraction looking (n)")
    for ms, fl, n in rel:
        print(f"  {ms:.2f} -> {fl:.2f} ({n})")
    brier = float(np.mean((s - looks_chk) ** 2))
    print(f"Brier score {brier:.3f}; decisions at 0.5: accuracy {np.mean((s >= 0.5) == looks_chk):.3f}")
    # the veto (intent.gaze.eye_aside_deg, the shipped default) against the angle that KEEP_LOOKERS of the
    # calibration half's lookers stay below; what it catches is counted on the other half
    keep = float(np.percentile(meas_fit[looks_fit], 100 * KEEP_LOOKERS))
    from hri_intent.config import GazeConfig

    veto = float(GazeConfig().eye_aside_deg)
    print(
        f"{KEEP_LOOKERS:.0%} of the lookers measure below {keep:.1f} deg; the veto angle {veto:.1f} deg "
        f"(eye-contact score there {score(veto, aside, width):.2f}); vetoed on the check half:"
    )
    for a in ANGLES_DEG:
        print(f"  true {a:4.0f} deg: {np.mean(meas_chk[true_chk == a] > veto):.2f}")

    if args.manifest:
        rows = development_angles(args.manifest)
        print("development stills: category, head angle from the camera line, eye angle, score")
        for cat, name, head, angle in sorted(rows):
            sc = score(angle, aside, width) if math.isfinite(angle) else math.nan
            print(f"  {cat:13s} head {head:5.1f}  eyes {angle:5.1f} deg  score {sc:.2f}  {name}")

    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
        angles = np.array(ANGLES_DEG)
        per_angle = [score(meas_chk[true_chk == a], aside, width) for a in ANGLES_DEG]
        ax1.boxplot(per_angle, positions=angles, widths=2.0, showfliers=False, whis=(5, 95))
        vetoed = [np.mean(meas_chk[true_chk == a] > veto) for a in ANGLES_DEG]
        ax1.plot(angles, vetoed, "rs-", label=f"fraction vetoed (measured beyond {veto:.1f} deg)")
        ax1.axhline(0.5, color="grey", ls=":")
        ax1.set_xticks(angles, [f"{a:.0f}" for a in angles])
        ax1.set_xlabel("true angle of the eyes from the line to the camera (deg)")
        ax1.set_ylabel("eye-contact score (boxes: quartiles, 5-95 %)")
        ax1.set_title(f"eye-contact score 1/(1+exp((angle-{aside:.1f})/{width:.2f})) of the measured angle", fontsize=9)
        ax1.legend(fontsize=8)
        ax1.grid(alpha=0.3)
        ms, fl, n = (np.array(v) for v in zip(*rel))
        ax2.plot([0, 1], [0, 1], color="grey", ls="--", label="perfect calibration")
        ax2.scatter(ms, fl, s=10 + 60 * n / n.max(), label="check half (size: count)")
        ax2.plot(ms, fl, "o-", ms=3)
        ax2.set_xlabel("predicted eye-contact score (bin mean)")
        ax2.set_ylabel(f"observed fraction looking (within {CONTACT_CONE_DEG:.0f} deg)")
        ax2.set_title(f"reliability, Brier {brier:.3f}")
        ax2.legend(fontsize=8)
        ax2.grid(alpha=0.3)
        fig.suptitle("synthetic eyes at 0-30 deg (Columbia Gaze conventions), head 0/+-15 deg, 0.6-2 m, mesh noise")
        fig.tight_layout()
        fig.savefig(args.out, dpi=100)
        print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
