"""The camera front end's eye vectors on a face that looks into the camera,
from large to too small to measure: skimage's astronaut scaled into a 640x480
frame (her eyes 18 down to 4 px wide, corner to corner) and rolled in the
image plane.

    python experiments/eye_gaze_scale.py [OUT.png]

First, for scale, the error of the eye vector of a synthetic eye (the
model's own) when every landmark carries 0.3 px of Gaussian noise.

Per setting, 6 placements shifted by fractions of a pixel (the landmarks'
own jitter): the eye width (px; her 18.4 px times the scale), the angle
between the mean eye vector and the line from her head to the camera, split
into horizontal and vertical (degrees; + = to the image right / down), its
spread, and the same for the face's direction. The front end runs here
without its width gate, to show what lies behind it: "eyes" counts the
placements with eye vectors, "gated" marks the eyes narrower than
vision.eye_min_width_px, which the shipped front end gives none. Pass
OUT.png to draw it (needs matplotlib). The astronaut's true gaze is not known to the
degree: the figure shows the bias and jitter that scale and roll add.
"""

from __future__ import annotations

import sys

import numpy as np

# her narrower eye, corner to corner, in the unscaled photo (face mesh points 33-133 / 362-263)
EYE_WIDTH_AT_FULL_SCALE_PX = 18.4


def _angles_deg(direction: np.ndarray, head_m: np.ndarray) -> tuple[float, float]:
    """(horizontal, vertical) degrees of a camera-frame direction from the head-to-camera line."""
    to_camera = -head_m / np.linalg.norm(head_m)
    yaw = np.arctan2(direction[0], -direction[2]) - np.arctan2(to_camera[0], -to_camera[2])
    pitch = np.arcsin(np.clip(direction[1], -1, 1)) - np.arcsin(to_camera[1])
    return float(np.degrees(yaw)), float(np.degrees(pitch))


def measure(scale: float, roll_deg: float = 0.0, placements: int = 6) -> dict:
    import cv2
    from skimage import data

    from hri_intent.config import VisionConfig
    from hri_intent.vision.front_end import MediaPipeFrontEnd

    photo = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    small = cv2.resize(photo, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    rows = []
    for k in range(placements):
        canvas = np.full((480, 640, 3), 128, np.uint8)
        # her face (about (230, 160) in the photo) placed near the frame's centre, shifted by sub-pixels, rolled
        fx, fy = 230 * scale, 160 * scale
        M = cv2.getRotationMatrix2D((fx, fy), roll_deg, 1.0)
        M[:, 2] += (320 - fx + 0.37 * k, 200 - fy + 0.23 * k)
        cv2.warpAffine(small, M, (640, 480), dst=canvas, borderMode=cv2.BORDER_TRANSPARENT)
        with MediaPipeFrontEnd(
            VisionConfig(max_faces=1, workers=1, eye_min_width_px=0.0)
        ) as fe:  # every eye, to see the gate's reason
            frame = fe.process(canvas, 0.0, 0)
        face = frame.people[0].face if frame.people else None
        if face is None:
            continue
        head = _angles_deg(-face.head_rotation[:, 2], face.head_position_m)
        if face.gaze_left is None:
            rows.append((*head, np.nan, np.nan))
            continue
        g = face.gaze_left + face.gaze_right
        rows.append((*head, *_angles_deg(g / np.linalg.norm(g), face.head_position_m)))
    a = np.array(rows) if rows else np.full((0, 4), np.nan)
    eyes = int(np.sum(np.isfinite(a[:, 2]))) if len(a) else 0
    eye_width_px = EYE_WIDTH_AT_FULL_SCALE_PX * scale  # the photo is scaled as a whole

    def stat(col):
        v = a[np.isfinite(a[:, col]), col] if len(a) else np.array([])
        return (float(v.mean()), float(v.std())) if len(v) else (np.nan, np.nan)

    return {
        "scale": scale,
        "roll_deg": roll_deg,
        "faces": len(a),
        "eyes": eyes,
        "eye_width_px": eye_width_px,
        "gated": eye_width_px < VisionConfig().eye_min_width_px,
        "head_h": stat(0),
        "head_v": stat(1),
        "gaze_h": stat(2),
        "gaze_v": stat(3),
    }


def noise_study(
    widths_px=(19.0, 12.0, 8.0, 6.0, 5.0), noise_px: float = 0.3, trials: int = 2000, seed: int = 0
) -> list[tuple[float, float, float]]:
    """(eye width px, median, 90th percentile of the error in degrees): eyes of the
    model itself (``eye_gaze``'s figures), frontal, 2 m from a 640x480 60-degree
    camera scaled so the eye has the given width, looking at random within 20
    degrees of the camera, every landmark moved by Gaussian noise of ``noise_px``."""
    from hri_intent.vision.calibration import camera_matrix
    from hri_intent.vision.geometry import EYE_CENTRE_MM, EYE_RADIUS_MM, EYE_SPAN_MM, eye_gaze

    rng = np.random.default_rng(seed)
    head = np.array([0.0, 0.0, 2000.0])
    out = []
    for width in widths_px:
        K = camera_matrix((640, 480), 60.0)
        K[:2, :2] *= width / (K[0, 0] * np.linalg.norm(EYE_SPAN_MM["right"][:2]) / head[2])  # the eye `width` px wide
        errors = []
        for _ in range(trials):
            target = -head / np.linalg.norm(head) + rng.uniform(-0.35, 0.35, 3) * [1, 1, 0]
            target /= np.linalg.norm(target)
            a, b = head - EYE_SPAN_MM["right"] / 2, head + EYE_SPAN_MM["right"] / 2
            iris = head + EYE_CENTRE_MM + EYE_RADIUS_MM * target
            lids = [head + [0, -4.5, 0], head + [0, 4.5, 0]]
            uv = [(K @ q)[:2] / (K @ q)[2] + rng.normal(0, noise_px, 2) for q in (a, b, *lids, iris)]
            g = eye_gaze(*uv, np.eye(3), K, "right")
            if np.all(np.isfinite(g)):
                errors.append(np.degrees(np.arccos(np.clip(g @ target, -1, 1))))
        out.append((width, float(np.median(errors)), float(np.percentile(errors, 90))))
    return out


def main(argv: list[str]) -> int:
    print("one synthetic eye (the model's own), 0.3 px Gaussian noise on every landmark:")
    for width, median, p90 in noise_study():
        print(f"  eye {width:4.1f} px: error median {median:4.1f} deg, 90th percentile {p90:4.1f} deg")
    settings = [(s, 0.0) for s in (1.0, 0.8, 0.6, 0.5, 0.4, 0.33, 0.27, 0.22)] + [(0.6, r) for r in (-15.0, 15.0)]
    results = [measure(s, r) for s, r in settings]
    print("scale  roll  eye px  faces  eyes  gaze h (deg)   gaze v (deg)   head h (deg)   head v (deg)   gated")
    for r in results:
        cells = "  ".join(f"{r[k][0]:+6.1f} ±{r[k][1]:4.1f}" for k in ("gaze_h", "gaze_v", "head_h", "head_v"))
        print(
            f"{r['scale']:5.2f}  {r['roll_deg']:+4.0f}  {r['eye_width_px']:6.1f}  {r['faces']:5d}  {r['eyes']:4d}  "
            f"{cells}"
            f"   {'yes' if r['gated'] else 'no'}"
        )
    if len(argv) > 0:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from hri_intent.config import VisionConfig

        by_scale = [r for r in results if r["roll_deg"] == 0.0]
        w = np.array([r["eye_width_px"] for r in by_scale])
        fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
        for ax, (key, label) in zip(axes, (("h", "horizontal"), ("v", "vertical (+ = down)"))):
            for src, style, name in (("gaze", "o-", "eye vectors"), ("head", "s--", "face direction")):
                m = np.array([r[f"{src}_{key}"][0] for r in by_scale])
                sd = np.array([r[f"{src}_{key}"][1] for r in by_scale])
                ax.errorbar(w, m, yerr=sd, fmt=style, capsize=3, label=name)
            ax.axvline(VisionConfig().eye_min_width_px, color="grey", ls=":", label="eye_min_width_px")
            ax.axhline(0, color="black", lw=0.5)
            ax.set_xlabel("eye width, corner to corner (px)")
            ax.set_title(f"{label}: angle from the line to the camera")
            ax.grid(alpha=0.3)
        axes[0].set_ylabel("degrees (mean ± sd over 6 sub-pixel placements)")
        axes[0].legend()
        fig.suptitle("skimage's astronaut looking into the camera, scaled into a 640x480 frame")
        fig.tight_layout()
        fig.savefig(argv[0], dpi=110)
        print(f"wrote {argv[0]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
