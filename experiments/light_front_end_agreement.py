"""How far the other front-end settings (VisionConfig: refine_landmarks, pose_every; bench_onecore's
SETTINGS) move the measurements from the default one, on videos made from skimage's astronaut.

    python experiments/light_front_end_agreement.py [--frames 90] [--settings pose_every_1 pose_every_3 no_iris ...]

Videos (30 FPS, in memory): the photo still; panning +-24 px; approaching (the
person grows from 0.45 to 0.9 of the frame's height); rolling the head +-15
degrees; far (the person 0.45 of the frame's height, a face of about 60 px,
panning); two people side by side (the several-people path). The head's true
angles are the same in every frame of a video (one photo, moved, scaled or
turned in the image plane), so their spread over the frames is the
measurement's own jitter. Per setting: the faces per frame, the standard
deviation of yaw and pitch over the frames (degrees, the first person); and
against the default on the same frames, person by person (left to right):
|d yaw| and |d pitch| (degrees, median and max), |d fused| (the
potential-intent score), the share of frames whose per-frame potential-intent
decision agrees, and the time each person became engaged.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from bench_onecore import SETTINGS  # noqa: E402


def videos(n: int) -> dict[str, list[np.ndarray]]:
    import cv2
    from skimage import data

    astro = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)  # 512 x 512

    def placed(scale: float, dx: float = 0.0, angle_deg: float = 0.0) -> np.ndarray:
        """The photo scaled to `scale` of a 640x480 frame's height, centred, shifted dx px, rotated about the face."""
        side = 480 * scale
        m = cv2.getRotationMatrix2D((256.0, 170.0), angle_deg, side / 512)  # rotation about the face, then scale
        m[:, 2] += (320 - side / 2 + dx, 480 - side)  # standing on the frame's bottom edge
        return cv2.warpAffine(astro, m, (640, 480), borderMode=cv2.BORDER_CONSTANT, borderValue=(128, 128, 128))

    t = np.arange(n) / 30
    return {
        "still": [astro] * n,
        "pan": [placed(1.0, 24 * np.sin(2 * np.pi * s / 2)) for s in t],
        "approach": [placed(0.45 + 0.45 * i / max(n - 1, 1)) for i in range(n)],
        "roll": [placed(1.0, 0, 15 * np.sin(2 * np.pi * s / 3)) for s in t],
        "far": [placed(0.45, 8 * np.sin(2 * np.pi * s / 2)) for s in t],
        "two": [np.ascontiguousarray(np.hstack([astro, astro[:, ::-1]]))] * n,
    }


def measure(frames: list[np.ndarray], light: dict) -> dict:
    from hri_intent import _core
    from hri_intent.config import VisionConfig
    from hri_intent.detector import PotentialIntentDetector
    from hri_intent.live.robot import RecordingRobot
    from hri_intent.live.system import InteractionSystem
    from hri_intent.vision import MediaPipeFrontEnd

    v = VisionConfig(**light, workers=1).validate()
    det = PotentialIntentDetector()
    sys_ = InteractionSystem(robot=RecordingRobot())
    per_frame, events = [], []
    with MediaPipeFrontEnd(v) as fe:
        for i, img in enumerate(frames):
            f = fe.process(img, i / 30, i)
            rows = []
            for p, r in zip(f.people, det.score(f.people)):
                yaw = pitch = np.nan
                if p.face is not None:
                    yaw, pitch, _ = np.degrees(
                        _core.face_direction_angles(p.face.head_position_m, p.face.head_rotation)
                    )
                rows.append((p.face is not None, yaw, pitch, r.fused, r.potential_intent))
            per_frame.append(rows)
            events += sys_.step(f)
    engaged = {}
    for e in events:
        if e["type"] == "intent_changed" and e["intent"]:
            engaged.setdefault(e["person"], round(e["t"], 2))
    return {"frames": per_frame, "engaged": engaged}


def own(m: dict) -> str:
    """Faces per frame; the spread (std, degrees) of the first person's yaw and pitch over the frames."""
    faces = sum(sum(x[0] for x in fr) for fr in m["frames"]) / len(m["frames"])
    a = np.array([fr[0][1:3] for fr in m["frames"] if fr and fr[0][0]]).reshape(-1, 2)
    spread = f"{a[:, 0].std():4.2f} {a[:, 1].std():4.2f}" if len(a) > 1 else "   -    -"
    return f"{faces:4.2f}  {spread}"


def compare(ref: dict, other: dict) -> str:
    dyaw, dpitch, dfused, agree, total = [], [], [], 0, 0
    for a, b in zip(ref["frames"], other["frames"]):
        for pa, pb in zip(a, b):
            if pa[0] and pb[0]:
                dyaw.append(abs(pa[1] - pb[1]))
                dpitch.append(abs(pa[2] - pb[2]))
            if np.isfinite(pa[3]) and np.isfinite(pb[3]):
                dfused.append(abs(pa[3] - pb[3]))
            agree += pa[4] == pb[4]
            total += 1
        total += abs(len(a) - len(b))  # a person one setting found and the other did not: a disagreement

    def stat(x):
        return f"{np.median(x):5.2f} {np.max(x):5.2f}" if x else "    -     -"

    return (
        f"{own(other)}  {stat(dyaw)}  {stat(dpitch)}  {stat(dfused)}  {agree / max(total, 1):6.1%}  {other['engaged']}"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=90, help="frames per video (30 FPS)")
    ap.add_argument("--settings", nargs="+", default=[s for s in SETTINGS if s != "default"], choices=tuple(SETTINGS))
    args = ap.parse_args()
    print(
        "faces/frame, std yaw pitch (deg); against the default: |d yaw| deg (median max), |d pitch| deg, "
        "|d fused|, per-frame decision agreement; engaged at (s)"
    )
    for name, frames in videos(args.frames).items():
        ref = measure(frames, SETTINGS["default"])
        print(f"{name}:\n  {'default':20s} {own(ref)}  {'':38s}  {ref['engaged']}")
        for s in args.settings:
            print(f"  {s:20s} {compare(ref, measure(frames, SETTINGS[s]))}")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
