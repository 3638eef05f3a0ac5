"""The far faces' coarse direction (vision/far_face.py) against the face mesh's head pose: every face
of the given photos and videos (four frames per video) whose mesh spans at least 60 px, and its mirror
image, is measured by the front end's head pose at full size (the reference), then the image is scaled
so that the face spans SIZE px and the face detector's keypoints are measured there.

    python experiments/far_face_calibration.py SIZE_PX MEDIA... (photos, videos; e.g. a development set's)

Prints per face the two yaw and pitch readings (degrees, 0 = facing the camera), then the slope of the
keypoints' reading on the mesh's (through 0), the SD of their difference and their correlation, and per
gain how many heads turned 20 degrees or more read within 10 and how many within 5 read 10 or more
(docs/concepts.md, "Far faces"). Needs the vision extra (scikit-image adds its astronaut).
"""

from __future__ import annotations

import sys

import cv2
import mediapipe as mp
import numpy as np

from hri_intent import _core
from hri_intent.vision.calibration import camera_matrix
from hri_intent.vision.far_face import FarFaceKeypoints, keypoint_head_pose
from hri_intent.vision.geometry import FACE_MESH_IDS, head_pose_from_points

MIN_REFERENCE_PX = 60.0  # a mesh this large has a head pose to compare with


def images(paths: list[str]):
    for p in paths:
        im = cv2.imread(p)
        if im is not None:
            yield p, im
            continue
        cap = cv2.VideoCapture(p)
        n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
        for k in range(4):
            cap.set(cv2.CAP_PROP_POS_FRAMES, int(n * (k + 0.5) / 4))
            ok, im = cap.read()
            if ok:
                yield f"{p}#{k}", im
    from skimage import data

    yield "astronaut", cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)


def angles(t, R) -> np.ndarray:
    return np.degrees(np.asarray(_core.face_direction_angles(t, R), float).ravel())[:2]


def main(size_px: float, paths: list[str]) -> None:
    mesh = mp.solutions.face_mesh.FaceMesh(static_image_mode=True, max_num_faces=6, refine_landmarks=True)
    far = FarFaceKeypoints(mp.solutions.face_detection.FaceDetection(model_selection=0, min_detection_confidence=0.5))
    rows = []
    for name, im0 in images(paths):
        for mirrored in (False, True):
            im = np.ascontiguousarray(im0[:, ::-1]) if mirrored else im0
            h, w = im.shape[:2]
            for f in mesh.process(cv2.cvtColor(im, cv2.COLOR_BGR2RGB)).multi_face_landmarks or []:
                pts = np.array([(q.x * w, q.y * h) for q in f.landmark])
                span = max(np.ptp(pts[:468, 0]), np.ptp(pts[:468, 1]))
                if span < MIN_REFERENCE_PX:
                    continue
                R, t = head_pose_from_points(pts[list(FACE_MESH_IDS)], camera_matrix((w, h), 60.0))
                s = size_px / span
                small = cv2.resize(im, None, fx=s, fy=s, interpolation=cv2.INTER_AREA)
                found = far.keypoints(cv2.cvtColor(small, cv2.COLOR_BGR2RGB), pts[:468].mean(axis=0) * s, size_px)
                coarse = np.full(2, np.nan)
                if found is not None:
                    R2, t2 = keypoint_head_pose(found[0], camera_matrix(small.shape[1::-1], 60.0))
                    coarse = angles(t2, R2)
                rows.append((*angles(t, R), *coarse))
                print(
                    f"{name[-40:]:40s} mirrored={int(mirrored)} span={span:4.0f}  mesh yaw {rows[-1][0]:6.1f} "
                    f"pitch {rows[-1][1]:6.1f} | keypoints yaw {coarse[0]:6.1f} pitch {coarse[1]:6.1f}"
                )
    a = np.array(rows, float)
    a = a[np.isfinite(a[:, 2])]
    print(f"{len(rows)} faces, {len(a)} with keypoints at {size_px:g} px")
    for i, what in ((0, "yaw"), (1, "pitch")):
        x, y = a[:, i], a[:, 2 + i]
        print(
            f"{what}: slope {(x @ y) / (x @ x):.2f}, difference SD {np.std(y - x):.1f} deg, "
            f"correlation {np.corrcoef(x, y)[0, 1]:.2f}"
        )
    turned, frontal = np.abs(a[:, 0]) >= 20, np.abs(a[:, 0]) < 5
    for gain in (1.0, 1.5, 2.0):
        read = np.abs(gain * a[:, 2])
        print(
            f"gain {gain}: turned >= 20 deg read < 10: {int((turned & (read < 10)).sum())} of {int(turned.sum())}; "
            f"frontal < 5 deg read >= 10: {int((frontal & (read >= 10)).sum())} of {int(frontal.sum())}"
        )


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(float(sys.argv[1]), sys.argv[2:])
