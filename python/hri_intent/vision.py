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

import json
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np

from .detector import FaceObservation, PersonObservation
from .recordings import RecordingError
from .sources import IMAGE_SUFFIXES, Frame, SourceStats

__all__ = ["VisionUnavailable", "to_body25", "camera_matrix", "load_camera_calib", "head_pose_from_points",
           "eye_gaze", "FACE_MODEL_MM", "FACE_MESH_IDS", "MediaPipeFrontEnd", "ParallelFrontEnd", "video_frames", "camera_frames",
           "image_folder_frames"]


class VisionUnavailable(RuntimeError):
    """The vision extra is not installed."""


def _mediapipe():
    try:
        import cv2  # noqa: F401
        import mediapipe as mp
    except ImportError as e:
        raise VisionUnavailable("the camera / video front end needs the vision extra: "
                                "pip install 'hri_intent[vision]' (mediapipe 0.10.21, OpenCV)") from e
    return mp


# ---------------------------------------------------------------- body

# BODY_25 index <- MediaPipe pose landmark index (-1: none; Neck and MidHip are midpoints).
_MP_OF_BODY25 = [0, -1, 12, 14, 16, 11, 13, 15, -1, 24, 26, 28, 23, 25, 27, 5, 2, 8, 7, 31, -1, 29, 32, -1, 30]


def to_body25(landmarks_px: np.ndarray, visibility: np.ndarray, image_size: tuple[int, int],
              min_visibility: float = 0.5) -> np.ndarray:
    """MediaPipe's 33 pose landmarks (pixels, (33, 2)) and visibilities -> BODY_25 (25, 3).

    A landmark below ``min_visibility`` or outside the image is missing
    (0, 0, 0); Neck is the shoulders' midpoint, MidHip the hips', each
    present only when both ends are. Confidence = visibility.
    """
    lm = np.asarray(landmarks_px, float).reshape(33, 2)
    vis = np.asarray(visibility, float).reshape(33)
    w, h = image_size
    ok = (vis >= min_visibility) & np.isfinite(lm).all(axis=1) & (lm[:, 0] >= 0) & (lm[:, 0] < w) & (lm[:, 1] >= 0) & (lm[:, 1] < h)
    out = np.zeros((25, 3))
    for b, m in enumerate(_MP_OF_BODY25):
        if m >= 0 and ok[m]:
            out[b] = (lm[m, 0], lm[m, 1], vis[m])
    for b, (i, j) in ((1, (11, 12)), (8, (23, 24))):
        if ok[i] and ok[j]:
            out[b] = ((lm[i, 0] + lm[j, 0]) / 2, (lm[i, 1] + lm[j, 1]) / 2, min(vis[i], vis[j]))
    return out


# ---------------------------------------------------------------- camera

def camera_matrix(image_size: tuple[int, int], fov_deg: float = 60.0) -> np.ndarray:
    """Pinhole intrinsics from a horizontal field of view (square pixels, centred)."""
    w, h = image_size
    if not (0 < fov_deg < 180):
        raise ValueError(f"field of view must be in (0, 180) degrees, got {fov_deg}")
    f = (w / 2) / np.tan(np.radians(fov_deg) / 2)
    return np.array([[f, 0, w / 2], [0, f, h / 2], [0, 0, 1.0]])


def load_camera_calib(path: str | Path) -> np.ndarray:
    """``camera_matrix`` (3x3) from an OpenCV YAML/XML calibration or a JSON file
    (``{"camera_matrix": [[...], ...]}`` or ``{"camera_matrix": {"data": [9 numbers]}}``)."""
    p = Path(path)
    if not p.is_file():
        raise RecordingError(f"camera calibration not found: {p}")
    K = None
    if p.suffix.lower() == ".json":
        try:
            d = json.loads(p.read_text(encoding="utf-8"))
            m = d["camera_matrix"]
            K = np.asarray(m["data"] if isinstance(m, dict) else m, float).reshape(3, 3)
        except (ValueError, KeyError, TypeError) as e:
            raise RecordingError(f"{p}: expected a JSON object with camera_matrix (3x3): {e}") from None
    else:
        import cv2

        fs = cv2.FileStorage(str(p), cv2.FILE_STORAGE_READ)
        node = fs.getNode("camera_matrix") if fs.isOpened() else None
        K = node.mat() if node is not None and not node.empty() else None
        fs.release()
        if K is None:
            raise RecordingError(f"{p}: no camera_matrix in this OpenCV calibration file")
    K = np.asarray(K, float)
    if K.shape != (3, 3) or not np.all(np.isfinite(K)) or not (K[0, 0] > 0 and K[1, 1] > 0):
        raise RecordingError(f"{p}: camera_matrix must be a finite 3x3 matrix with positive focal lengths")
    return K


# ---------------------------------------------------------------- head pose

# A generic adult face (mm) in the head frame: x toward the image right of a
# frontal face (the subject's left), y down, z away from the camera; origin
# between the inner eye corners. Rounded anthropometric averages (eye line to
# nose tip ~38 mm, to mouth corners ~62, to chin ~105). Checked on a frontal
# photo (skimage's astronaut): a model with the lower face ~15 % taller
# reads it ~20 degrees face-up, this one within 5 degrees of frontal.
FACE_MESH_IDS = (1, 152, 33, 263, 133, 362, 61, 291)  # nose tip, chin, eye outer R/L, eye inner R/L, mouth R/L
FACE_MODEL_MM = np.array([
    [0.0, 38.0, -32.0],     # nose tip
    [0.0, 105.0, -5.0],     # chin
    [-45.0, 2.0, 10.0],     # right eye, outer corner (subject's right: image left)
    [45.0, 2.0, 10.0],      # left eye, outer corner
    [-15.0, 0.0, 0.0],      # right eye, inner corner
    [15.0, 0.0, 0.0],       # left eye, inner corner
    [-25.0, 62.0, -10.0],   # mouth, right corner
    [25.0, 62.0, -10.0],    # mouth, left corner
])


def head_pose_from_points(points_px: np.ndarray, K: np.ndarray, model_mm: np.ndarray = FACE_MODEL_MM) -> tuple[np.ndarray, np.ndarray]:
    """(R, t_m): X_cam = R X_head + t, from the 2D points matching ``model_mm`` rows."""
    import cv2

    pts = np.ascontiguousarray(np.asarray(points_px, float).reshape(-1, 1, 2))
    obj = np.ascontiguousarray(np.asarray(model_mm, float).reshape(-1, 1, 3))
    ok, rvec, tvec = cv2.solvePnP(obj, pts, np.asarray(K, float), None, flags=cv2.SOLVEPNP_SQPNP)
    if not ok:
        raise ValueError("solvePnP failed")
    ok, rvec, tvec = cv2.solvePnP(obj, pts, np.asarray(K, float), None, rvec, tvec, True, cv2.SOLVEPNP_ITERATIVE)
    R, _ = cv2.Rodrigues(rvec)
    return R, tvec.reshape(3) / 1000.0


# ---------------------------------------------------------------- gaze

EYEBALL_RADIUS_MM = 12.0
EYE_WIDTH_MM = 28.0  # corner to corner
EYE_OPENING_MM = 10.0  # lid to lid
# per eye: (image-left corner, image-right corner, upper lid, lower lid, iris centre) for a frontal face
EYE_IDS = {"right": (33, 133, 159, 145, 468), "left": (362, 263, 386, 374, 473)}


def eye_gaze(corner_a: np.ndarray, corner_b: np.ndarray, lid_up: np.ndarray, lid_down: np.ndarray, iris: np.ndarray,
             R_head: np.ndarray) -> np.ndarray:
    """Unit gaze vector in the camera frame from one eye's 2D landmarks (px).

    The iris's place between the corners (0..1, 0.5 centred) and between the
    lids gives the eye's yaw / pitch in the head: offset (mm, from the eye's
    size) over the eyeball radius. The head frame's forward is -z.
    """
    a, b = np.asarray(corner_a, float), np.asarray(corner_b, float)
    ab = b - a
    L2 = float(ab @ ab)
    if L2 <= 1e-9:
        return np.full(3, np.nan)
    rx = float((np.asarray(iris, float) - a) @ ab / L2)
    up, down = np.asarray(lid_up, float), np.asarray(lid_down, float)
    span = float(np.linalg.norm(down - up))
    # vertical: along the eye's own down direction (perpendicular to the corner line)
    n = np.array([-ab[1], ab[0]]) / np.sqrt(L2)
    mid = (up + down) / 2
    ry = float((np.asarray(iris, float) - mid) @ n / span) if span > 1e-6 else 0.0
    sx = np.clip((rx - 0.5) * EYE_WIDTH_MM / EYEBALL_RADIUS_MM, -0.95, 0.95)
    sy = np.clip(ry * EYE_OPENING_MM / EYEBALL_RADIUS_MM, -0.95, 0.95)
    g_head = np.array([sx, sy, -np.sqrt(max(1 - sx * sx - sy * sy, 0.05))])
    g = np.asarray(R_head, float) @ g_head
    return g / np.linalg.norm(g)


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


def _front_end(max_people: int = 2, camera_calib=None, fov_deg: float = 60.0, workers: int = 1):
    if workers > 1:
        return ParallelFrontEnd(workers, max_people=max_people, camera_calib=camera_calib, fov_deg=fov_deg)
    return MediaPipeFrontEnd(max_people=max_people, camera_calib=camera_calib, fov_deg=fov_deg)


def _run(fe, images: Iterator[tuple[np.ndarray, float, int]]) -> Iterator[Frame]:
    if isinstance(fe, ParallelFrontEnd):
        yield from fe.map(images)
    else:
        for img, t, i in images:
            yield fe.process(img, t, i)


def video_frames(path: str | Path, stats: SourceStats | None = None, front_end=None, **options) -> Iterator[Frame]:
    """Every frame of a video file (or one image), time from the file's frame rate."""
    import cv2

    _mediapipe()
    p = Path(path)
    fe = front_end or _front_end(**options)
    if p.suffix.lower() in IMAGE_SUFFIXES:
        img = cv2.imread(str(p))
        if img is None:
            raise RecordingError(f"{p}: not a readable image")
        yield from _run(fe, iter([(img, 0.0, 0)]))
        return
    cap = cv2.VideoCapture(str(p))
    if not cap.isOpened():
        raise RecordingError(f"{p}: OpenCV cannot open this video")
    fps = cap.get(cv2.CAP_PROP_FPS) or 30.0
    if not (0 < fps < 1000):
        fps = 30.0
    read = [0]

    def images():
        while True:
            ok, img = cap.read()
            if not ok:
                return  # the end of the file (or a broken tail): stop cleanly
            if stats is not None:
                stats.frames += 1
            yield img, read[0] / fps, read[0]
            read[0] += 1

    try:
        yield from _run(fe, images())
    finally:
        cap.release()
    if read[0] == 0:
        raise RecordingError(f"{p}: the video has no readable frame")


def image_folder_frames(folder: str | Path, fps: float = 30.0, stats: SourceStats | None = None,
                        front_end=None, **options) -> Iterator[Frame]:
    """The images of a folder in name order, ``1 / fps`` seconds apart; unreadable ones skipped and counted."""
    import cv2

    _mediapipe()
    fe = front_end or _front_end(**options)
    files = sorted(f for f in Path(folder).iterdir() if f.suffix.lower() in IMAGE_SUFFIXES)

    def images():
        for i, f in enumerate(files):
            img = cv2.imread(str(f))
            if img is None:
                if stats is not None:
                    stats.skipped.append(f"{f}: not a readable image")
                continue
            if stats is not None:
                stats.frames += 1
            yield img, i / fps, i

    yield from _run(fe, images())


def camera_frames(index: int | str, stats: SourceStats | None = None, front_end=None,
                  max_s: float | None = None, **options) -> Iterator[Frame]:
    """A live camera (device index) or stream (an OpenCV URL such as rtsp://...).
    A grabber thread keeps only the newest image: when the processing falls
    behind, older images are dropped (counted in ``stats.dropped``), never
    queued. A camera that stops delivering for 2 s ends the source; time is
    seconds since the source opened."""
    import cv2

    _mediapipe()
    fe = front_end or _front_end(**options)
    cap = cv2.VideoCapture(index)
    if not cap.isOpened():
        raise RecordingError(f"camera {index}: cannot open it")
    lock = threading.Condition()
    slot: dict = {"img": None, "t": 0.0, "seq": 0, "alive": True}
    t_start = time.monotonic()

    def grab() -> None:
        while slot["alive"]:
            ok, img = cap.read()
            with lock:
                if not ok:
                    slot["alive"] = False
                else:
                    if slot["img"] is not None and stats is not None:
                        stats.dropped += 1
                    slot["img"], slot["t"], slot["seq"] = img, time.monotonic() - t_start, slot["seq"] + 1
                lock.notify()

    th = threading.Thread(target=grab, daemon=True)
    th.start()

    def images():
        i = 0
        while max_s is None or time.monotonic() - t_start < max_s:
            with lock:
                if slot["img"] is None and slot["alive"]:
                    lock.wait(timeout=2.0)
                img, t = slot["img"], slot["t"]
                slot["img"] = None
                if img is None:
                    return  # the camera disappeared or stalled
            if stats is not None:
                stats.frames += 1
            yield img, t, i
            i += 1

    try:
        yield from _run(fe, images())
    finally:
        slot["alive"] = False
        th.join(timeout=1.0)
        cap.release()
