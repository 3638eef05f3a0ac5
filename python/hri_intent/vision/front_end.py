"""The built-in camera / video / image front end: MediaPipe 0.10.21 (the
newest release whose wheel ships its models, so it runs offline), installed
with ``pip install hri_intent[vision]``.

Per frame: the face mesh with iris (``refine_landmarks=True``) finds up to
``max_people`` faces; the legacy pose model (``model_complexity=1``) finds a
body, on the whole frame for one person or on a crop around each face for
several (the legacy pose model is single-person). Then, per person:

* body: the 33 pose landmarks mapped to BODY_25 in pixels (``to_body25``);
* head pose: ``solvePnP`` of eight face-mesh points against a generic 3D
  face (``FACE_MODEL_MM``), giving R, t in the camera frame (x right, y down,
  z forward; OpenFace's convention: a frontal head has R = I);
* eye gaze: the iris centre between the eye corners and lids gives the eye's
  yaw and pitch in the head (eyeball radius 12 mm), turned into the camera
  frame by R; (0, 0, -1) looks at the camera;
* distance: the model's metric pose (|t|).

Camera intrinsics come from ``--camera-calib`` (OpenCV YAML / JSON holding
``camera_matrix``) or from an assumed horizontal field of view.
"""

from __future__ import annotations

import logging
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np

from ..extras import ExtraUnavailable, require
from ..observations import FaceObservation, Frame, PersonObservation
from .calibration import camera_matrix, load_camera_calib
from .geometry import EYE_IDS, FACE_MESH_IDS, eye_gaze, head_pose_from_points, to_body25

__all__ = ["VisionUnavailable", "StageTimes", "MediaPipeFrontEnd", "ParallelFrontEnd"]


class VisionUnavailable(ExtraUnavailable):
    """The vision extra is not installed."""


def _mediapipe():
    verbose = logging.getLogger("hri_intent").isEnabledFor(logging.DEBUG)  # `hri-intent -v`
    if not verbose:
        # MediaPipe's C++ (glog) and TensorFlow Lite's own log lines ("Created
        # TensorFlow Lite XNNPACK delegate", feedback-manager warnings): errors
        # only. Read when mediapipe loads, so set before the import; a value the
        # user set wins.
        os.environ.setdefault("GLOG_minloglevel", "2")
        os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")
    try:
        _, mp = require("vision", "cv2", "mediapipe", what="the camera / video / image front end")
    except ExtraUnavailable as e:
        raise VisionUnavailable(str(e)) from None
    if not verbose:
        from absl import logging as absl_logging  # a mediapipe dependency

        absl_logging.set_verbosity(absl_logging.ERROR)
    return mp


# ---------------------------------------------------------------- the front end

@dataclass
class StageTimes:
    """Accumulated wall time per stage (s) and the frame count."""

    frames: int = 0
    face_s: float = 0.0
    pose_s: float = 0.0
    geometry_s: float = 0.0

    def per_frame_ms(self) -> dict[str, float]:
        n = max(self.frames, 1)
        return {"face_mesh": 1e3 * self.face_s / n, "pose": 1e3 * self.pose_s / n, "geometry": 1e3 * self.geometry_s / n}


class MediaPipeFrontEnd:
    """BGR images in, :class:`Frame` out (people with body joints and faces)."""

    def __init__(self, max_people: int = 2, camera_calib: str | Path | None = None, fov_deg: float = 60.0,
                 min_visibility: float = 0.5):
        mp = _mediapipe()
        if not (1 <= max_people <= 8):
            raise ValueError("max_people must be in 1..8")
        self.max_people, self.fov_deg, self.min_visibility = max_people, fov_deg, min_visibility
        self.K_file = load_camera_calib(camera_calib) if camera_calib is not None else None
        self._mp = mp
        self._meshes = [self._new_mesh()]  # one face mesh per person slot
        self._poses = [self._new_pose()]
        # several people: the full-range face detector (faces up to ~5 m, any
        # image shape) finds them; mesh and pose then run on a crop per face
        self._detector = (mp.solutions.face_detection.FaceDetection(model_selection=1, min_detection_confidence=0.5)
                          if max_people > 1 else None)
        self.times = StageTimes()

    def _new_pose(self):
        return self._mp.solutions.pose.Pose(static_image_mode=False, model_complexity=1, min_detection_confidence=0.5)

    def _new_mesh(self):
        return self._mp.solutions.face_mesh.FaceMesh(static_image_mode=False, max_num_faces=1, refine_landmarks=True,
                                                     min_detection_confidence=0.5)

    def close(self) -> None:
        for m in (*self._meshes, *self._poses, *([self._detector] if self._detector else [])):
            m.close()

    def __enter__(self) -> MediaPipeFrontEnd:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def intrinsics(self, image_size: tuple[int, int]) -> np.ndarray:
        return self.K_file if self.K_file is not None else camera_matrix(image_size, self.fov_deg)

    def _pose(self, k: int, rgb: np.ndarray, x0: int, y0: int, size: tuple[int, int]) -> np.ndarray | None:
        while len(self._poses) <= k:
            self._poses.append(self._new_pose())
        h, w = rgb.shape[:2]
        r = self._poses[k].process(rgb)
        if r.pose_landmarks is None:
            return None
        lm = np.array([(p.x * w + x0, p.y * h + y0) for p in r.pose_landmarks.landmark])
        vis = np.array([p.visibility for p in r.pose_landmarks.landmark])
        return to_body25(lm, vis, size, self.min_visibility)

    def _face_boxes(self, rgb: np.ndarray) -> list[tuple[int, int, int, int]] | None:
        """Face crops (x0, y0, x1, y1) px, left to right, at most max_people;
        None when fewer than two faces (the one-person path is used)."""
        h, w = rgb.shape[:2]
        r = self._detector.process(rgb)
        boxes = []
        for d in r.detections or []:
            b = d.location_data.relative_bounding_box
            cx, cy = (b.xmin + b.width / 2) * w, (b.ymin + b.height / 2) * h
            half = 1.0 * max(b.width * w, b.height * h)  # a square twice the face's size
            box = (int(max(0, cx - half)), int(max(0, cy - half)), int(min(w, cx + half)), int(min(h, cy + half)))
            if box[2] - box[0] >= 16 and box[3] - box[1] >= 16:
                boxes.append((d.score[0] if d.score else 0.0, box))
        boxes = [b for _, b in sorted(boxes, reverse=True)[: self.max_people]]
        return sorted(boxes) if len(boxes) >= 2 else None

    def _mesh(self, k: int, rgb: np.ndarray, x0: int, y0: int) -> np.ndarray | None:
        while len(self._meshes) <= k:
            self._meshes.append(self._new_mesh())
        h, w = rgb.shape[:2]
        r = self._meshes[k].process(rgb)
        if not r.multi_face_landmarks:
            return None
        return np.array([(p.x * w + x0, p.y * h + y0) for p in r.multi_face_landmarks[0].landmark])

    def _face_obs(self, pts: np.ndarray, K: np.ndarray) -> FaceObservation | None:
        try:
            R, t = head_pose_from_points(pts[list(FACE_MESH_IDS)], K)
        except ValueError:
            return None
        if not (t[2] > 0):
            return None
        g = {side: eye_gaze(*(pts[i] for i in ids), R) for side, ids in EYE_IDS.items()}
        ok = all(np.all(np.isfinite(v)) for v in g.values())
        return FaceObservation(t, R, g["left"] if ok else None, g["right"] if ok else None)

    def process(self, image_bgr: np.ndarray, t_s: float, index: int = 0) -> Frame:
        import cv2

        if image_bgr is None or image_bgr.ndim != 3 or image_bgr.shape[2] != 3 or image_bgr.size == 0:
            raise ValueError("expected a BGR image (h, w, 3)")
        h, w = image_bgr.shape[:2]
        size = (w, h)
        rgb = cv2.cvtColor(image_bgr, cv2.COLOR_BGR2RGB)
        rgb.flags.writeable = False
        t0 = time.perf_counter()
        faces: list[np.ndarray] = []  # face-mesh points (px), left to right
        boxes = self._face_boxes(rgb) if self._detector is not None else None
        if boxes is None:  # one person: the face mesh on the whole frame
            faces = [f for f in [self._mesh(0, rgb, 0, 0)] if f is not None]
        else:
            for k, (x0, y0, x1, y1) in enumerate(boxes):
                f = self._mesh(k, np.ascontiguousarray(rgb[y0:y1, x0:x1]), x0, y0)
                if f is not None:
                    faces.append(f)
        t1 = time.perf_counter()
        bodies: list[np.ndarray | None] = []
        if len(faces) <= 1:
            bodies.append(self._pose(0, rgb, 0, 0, size))
        else:
            for k, pts in enumerate(faces):
                fx0, fy0 = pts.min(axis=0)
                fx1, fy1 = pts.max(axis=0)
                fw, fh = fx1 - fx0, fy1 - fy0
                x0, x1 = int(max(0, fx0 - 2.5 * fw)), int(min(w, fx1 + 2.5 * fw))
                y0, y1 = int(max(0, fy0 - 0.5 * fh)), int(min(h, fy1 + 6.0 * fh))
                crop = np.ascontiguousarray(rgb[y0:y1, x0:x1]) if x1 - x0 > 8 and y1 - y0 > 8 else None
                bodies.append(self._pose(k, crop, x0, y0, size) if crop is not None else None)
        t2 = time.perf_counter()
        K = self.intrinsics(size)
        people: list[PersonObservation] = []
        if len(faces) <= 1:
            face = self._face_obs(faces[0], K) if faces else None
            body = bodies[0]
            if face is not None or body is not None:
                people.append(PersonObservation(face=face, joints=body if body is not None else np.zeros((25, 3))))
        else:
            for pts, body in zip(faces, bodies):
                face = self._face_obs(pts, K)
                people.append(PersonObservation(face=face, joints=body if body is not None else np.zeros((25, 3))))
        t3 = time.perf_counter()
        self.times.frames += 1
        self.times.face_s += t1 - t0
        self.times.pose_s += t2 - t1
        self.times.geometry_s += t3 - t2
        return Frame(float(t_s), size, tuple(people), index, image_bgr)


class ParallelFrontEnd:
    """Frames round-robin over ``workers`` front ends, each run in its own
    thread (MediaPipe releases the GIL while its graph runs): on two cores
    close to twice the frame rate of one front end. Results come back in
    order, with at most ``workers`` frames in flight (never an unbounded
    queue). Each front end tracks its own every-``workers``-th frame."""

    def __init__(self, workers: int = 2, **options):
        from concurrent.futures import ThreadPoolExecutor

        if not (1 <= workers <= 8):
            raise ValueError("workers must be in 1..8")
        self.front_ends = [MediaPipeFrontEnd(**options) for _ in range(workers)]
        self._pool = ThreadPoolExecutor(workers, thread_name_prefix="hri-intent-vision")

    @property
    def times(self) -> StageTimes:
        """Stage times summed over the workers (CPU-side time per frame, not wall time)."""
        out = StageTimes()
        for fe in self.front_ends:
            out.frames += fe.times.frames
            out.face_s += fe.times.face_s
            out.pose_s += fe.times.pose_s
            out.geometry_s += fe.times.geometry_s
        return out

    def map(self, images: Iterator[tuple[np.ndarray, float, int]]) -> Iterator[Frame]:
        from collections import deque

        pending: deque = deque()
        n = len(self.front_ends)
        try:
            for k, (img, t, i) in enumerate(images):
                # frame k goes to front end k % n, whose previous frame (k - n) is already done
                pending.append(self._pool.submit(self.front_ends[k % n].process, img, t, i))
                if len(pending) >= n:
                    yield pending.popleft().result()
            while pending:
                yield pending.popleft().result()
        finally:
            for f in pending:
                f.cancel()

    def close(self) -> None:
        self._pool.shutdown(wait=True)
        for fe in self.front_ends:
            fe.close()

    def __enter__(self) -> ParallelFrontEnd:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _front_end(max_people: int = 2, camera_calib=None, fov_deg: float = 60.0, workers: int = 1):
    if workers > 1:
        return ParallelFrontEnd(workers, max_people=max_people, camera_calib=camera_calib, fov_deg=fov_deg)
    return MediaPipeFrontEnd(max_people=max_people, camera_calib=camera_calib, fov_deg=fov_deg)
