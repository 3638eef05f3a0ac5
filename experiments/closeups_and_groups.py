"""The live system on people close to the camera and on groups, from photos
of people who look into the camera (the README's "The live detector on real
footage"): each photo's best-scored face is cropped so that it fills 30, 45 and
60 % of a 640x480 frame (the body cut at the chest or the shoulders), and
skimage's astronaut is placed 2, 3 and 4 times side by side on a 1280x720
frame, seen at ``--max-faces`` 2 and 4. A still plays as 3 s at 30 FPS.

    python experiments/closeups_and_groups.py [PHOTO ...]

Per run: when the first engagement came (s; the hysteresis alone takes
1.0 s), the scores of the engaged person at 1.5 s (gaze, head, posture,
fused; NaN = not measured), and for groups how many ids are engaged at
the end (an id that passed from body to body cannot count twice). Needs the
vision extra; the photos beside the astronaut are optional (e.g. the
development footage's COCO 294).
"""

from __future__ import annotations

import sys
from pathlib import Path

import cv2
import numpy as np

from hri_intent.live.robot import RecordingRobot
from hri_intent.live.system import InteractionSystem
from hri_intent.vision.config import VisionConfig
from hri_intent.vision.front_end import MediaPipeFrontEnd

STILL_FPS, STILL_FRAMES = 30.0, 90  # 3 s
FRAME_W, FRAME_H = 640, 480
GROUP_W, GROUP_H = 1280, 720


def _best_face(image_bgr: np.ndarray) -> tuple[float, float, float, float]:
    """(x, y, w, h) px of the face MediaPipe's full-range face detector scores highest."""
    import mediapipe as mp

    with mp.solutions.face_detection.FaceDetection(model_selection=1, min_detection_confidence=0.5) as det:
        found = det.process(np.ascontiguousarray(image_bgr[..., ::-1])).detections
    if not found:
        raise SystemExit("no face found in a photo: give photos of people who look into the camera")
    b = max(found, key=lambda d: d.score[0]).location_data.relative_bounding_box
    h, w = image_bgr.shape[:2]
    return b.xmin * w, b.ymin * h, b.width * w, b.height * h


def close_up(image_bgr: np.ndarray, face_frac: float) -> np.ndarray:
    """A 640x480 frame in which the face is ``face_frac`` of the height, a little above the middle
    (edges replicated where the crop leaves the photo)."""
    fx, fy, fw, fh = _best_face(image_bgr)
    ch = fh / face_frac
    cw = ch * FRAME_W / FRAME_H
    x0, y0 = int(round(fx + fw / 2 - cw / 2)), int(round(fy + fh / 2 + 0.1 * ch - ch / 2))
    pad = int(max(cw, ch))
    padded = cv2.copyMakeBorder(image_bgr, pad, pad, pad, pad, cv2.BORDER_REPLICATE)
    crop = padded[y0 + pad : y0 + pad + int(ch), x0 + pad : x0 + pad + int(cw)]
    return cv2.resize(crop, (FRAME_W, FRAME_H), interpolation=cv2.INTER_CUBIC)


def group(image_bgr: np.ndarray, n: int) -> np.ndarray:
    """``n`` copies side by side, scaled to the frame's width, standing on its bottom edge."""
    row = cv2.hconcat([image_bgr] * n)
    h = int(round(GROUP_W * row.shape[0] / row.shape[1]))
    canvas = np.full((GROUP_H, GROUP_W, 3), 90, np.uint8)
    canvas[GROUP_H - min(h, GROUP_H) :] = cv2.resize(row, (GROUP_W, h), interpolation=cv2.INTER_AREA)[-GROUP_H:]
    return canvas


def run(image_bgr: np.ndarray, max_faces: int) -> tuple[float | None, int, tuple[float, ...] | None]:
    """(first engagement s, people engaged at the end, scores of the first engaged person at 1.5 s)."""
    system = InteractionSystem(robot=RecordingRobot())
    first, engaged, scores = None, set(), None
    with MediaPipeFrontEnd(VisionConfig(max_faces=max_faces)) as fe:
        for i in range(STILL_FRAMES):  # the still played as a video (what still_frames does with a file)
            frame = fe.process(image_bgr, i / STILL_FPS, i)
            for e in system.step(frame):
                if e["type"] == "intent_changed" and e["intent"]:
                    first = e["t"] if first is None else first
                    engaged.add(e["person"])
            if frame.index == 45 and engaged:
                r = system.people[min(engaged)].intent
                scores = tuple(round(float(v), 2) for v in (r.gaze, r.head, r.posture, r.fused))
    return first, sum(st.engaged for st in system.people.values()), scores


def main(photos: list[str]) -> None:
    from skimage import data

    astronaut = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    sources = {"astronaut": astronaut}
    for p in photos:
        img = cv2.imread(p)
        if img is None:
            raise SystemExit(f"{p}: not a readable image")
        sources[Path(p).name] = img
    print("close-ups (640x480, --max-faces 2): engaged at s; gaze, head, posture, fused at 1.5 s")
    for name, img in sources.items():
        for frac in (0.30, 0.45, 0.60):
            first, _, scores = run(close_up(img, frac), 2)
            print(f"  {name:24s} face {frac:.0%} of the height: {first}; {scores}")
    print("groups (the astronaut side by side, 1280x720): people engaged")
    for n in (2, 3, 4):
        for max_faces in (2, 4):
            first, count, _ = run(group(astronaut, n), max_faces)
            print(f"  {n} people, --max-faces {max_faces}: {count} engaged (first at {first} s)")


if __name__ == "__main__":
    main(sys.argv[1:])
