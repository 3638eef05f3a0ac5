"""The built-in camera / video / image front end: MediaPipe 0.10.21 (the
newest release whose wheel ships its models, so it runs offline), installed
with ``pip install hri_intent[vision]``.

Per frame: the face mesh with iris (``refine_landmarks=True``) finds up to
``max_faces`` faces; the legacy pose model (``model_complexity=1``) finds a
body, on the whole frame for one person or on a crop around each face found
by the face detector for several (the legacy pose model is single-person);
the face detector's boxes of the frame processed before place this frame's
crops (the first frame and a scene cut wait for their own), and it runs
beside the frame's graphs: on every frame while several faces are seen, on
every 3rd while one or none is. Face mesh, pose and face detector of one
frame run side by side on ``workers`` threads; each graph sees its frames in
the same order whatever ``workers`` (a mirror mesh right after its slot's
mesh), so results do not depend on it. At a scene cut (``scene``) nothing of
the frame before carries over: held bodies, followed bodies, face boxes.
With several people, bodies are found too (``people_detector``: OpenCV's HOG
people detector, and faces too small for the whole-frame face detector found
on tiles of the frame, ``face_tiles``), every ``body_every``-th frame, and
followed by their skeletons between; a body whose face no mesh found gets the
face mesh on its head region.
A face goes with a body only when it lies in that body's head region; a face
without a body is a person with a face (BODY_25 head joints from the mesh), a
body without a face is a person without one. Then, per person:

* body: the 33 pose landmarks mapped to BODY_25 in pixels (``to_body25``);
* the mesh points used below are averaged with those of the same face's
  mirror image (``mirror_mesh``, one more mesh per face: ``symmetrized``);
* head pose: for faces whose mesh spans at least ``face_min_size_px`` (a
  smaller one reads as frontal whatever its direction; down to
  ``far_face_min_size_px`` it gets a coarse face direction from the face
  detector's keypoints instead, ``far_face``, as does a body whose face no
  mesh found); ``solvePnP`` of eight face-mesh points against a generic 3D
  face (``FACE_MODEL_MM``), giving R, t in the camera frame (x right, y down,
  z forward; OpenFace's convention: a frontal head has R = I);
* eye gaze: an eyeball placed by the eye's corners and R (``eye_gaze``): the
  camera ray through the iris centre meets it where the eye looks (camera
  frame; -t / |t| looks at the camera). Only for two open eyes at least ``eye_min_width_px``
  wide; the frames say so (``Frame.eyes_checked``), and the intent step then
  uses these vectors at any distance (OpenFace's are limited to
  ``gaze.eye_max_distance_m``);
* distance: the model's metric pose (|t|).

``pose_every=n`` runs the pose graph (three quarters of a frame's CPU) on
every n-th frame and holds each slot's last body on the frames between (a
new pose runs at once when the person slots change: their number, or a face
box whose centre left the box it had at the last pose frame, or a body's
hand is raised: a wave's swing needs every frame); the default 2 keeps one
person at 30 FPS on two cores, 1 poses every frame. Bodies followed
from the body detector are posed on every frame.

The settings are a :class:`~hri_intent.vision.config.VisionConfig` (the
``[vision]`` section), which checks them. Lighter settings for one weak core
(README: Weak hardware):
``refine_landmarks=False`` runs the face mesh without its iris model, so
there is no eye gaze and the potential-intent step looks along the head's
direction instead (its fallback for a face without usable eyes);
``pose_every=3`` (a body up to two frames old). For a small memory,
``low_memory=True`` poses the bodies followed from the body detector on one
static-mode pose graph instead of a tracking graph each (docs/reliability.md:
Memory).

Camera intrinsics come from ``--camera-calib`` (OpenCV YAML / JSON holding
``camera_matrix``) or from an assumed horizontal field of view.
"""

from __future__ import annotations

import dataclasses
import logging
import os
import threading
import time
import warnings
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..body25 import HEAD_JOINTS, Joint, present, shoulder_width
from ..extras import ExtraUnavailable, require
from ..observations import FaceObservation, Frame, PersonObservation, RecordingError
from .calibration import camera_matrix, load_camera_calib
from .config import VisionConfig
from .far_face import FarFaceKeypoints, keypoint_head_pose, widened_turn
from .geometry import EYE_IDS, FACE_MESH_IDS, eye_gaze, head_pose_from_points, to_body25
from .hands import HandReader, raised_wrists
from .people_detector import BodySlots, FaceTilesDetector, HogPeopleDetector, body_box_of_face, pose_crop, skeleton_box
from .scene import is_scene_cut, scene_signature

__all__ = [
    "VisionUnavailable",
    "StageTimes",
    "MediaPipeFrontEnd",
    "pair_faces_and_bodies",
    "head_joints_from_mesh",
    "face_in_head_region",
]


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
        # mediapipe 0.10.21 reads neither: its lines are filtered off file descriptor 2 instead
        from ._native_logs import filter_native_logs

        filter_native_logs()
    try:
        _, mp = require("vision", "cv2", "mediapipe", what="the camera / video / image front end")
    except ExtraUnavailable as e:
        raise VisionUnavailable(str(e)) from None
    if not verbose:
        from absl import logging as absl_logging  # a mediapipe dependency

        absl_logging.set_verbosity(absl_logging.ERROR)
    return mp


def image_fault(image) -> str:
    """Why ``image`` is no BGR uint8 image (h, w, 3) the front end can use, or "" when it is one."""
    if not isinstance(image, np.ndarray):
        return "no image" if image is None else f"a {type(image).__name__}, not an image"
    if image.ndim != 3 or image.shape[2] != 3:
        return f"an array of shape {image.shape}, not (h, w, 3)"
    if image.shape[0] == 0 or image.shape[1] == 0:
        return f"an empty {image.shape[1]}x{image.shape[0]} image"
    if image.dtype != np.uint8:
        return f"a {image.dtype} image, not uint8"
    return ""


# ---------------------------------------------------------------- the front end


@dataclass
class StageTimes:
    """Accumulated wall time per stage (s) and the frame count."""

    frames: int = 0
    graphs_s: float = 0.0  # face detector, face meshes and poses (side by side with workers > 1)
    geometry_s: float = 0.0
    hands_s: float = 0.0  # the hand model on raised hands (hand_every)

    def per_frame_ms(self) -> dict[str, float]:
        n = max(self.frames, 1)
        return {
            "graphs": 1e3 * self.graphs_s / n,
            "geometry": 1e3 * self.geometry_s / n,
            "hands": 1e3 * self.hands_s / n,
        }


_FACE_SEARCH_EVERY = 3  # frames between the face detector's runs while one face (or none) is seen


class MediaPipeFrontEnd:
    """BGR images in, :class:`Frame` out (people with body joints and faces).

    Parameters
    ----------
    config : VisionConfig, optional
        The settings (the ``[vision]`` section), checked here by :meth:`VisionConfig.validate`;
        default ``VisionConfig()``. The front end keeps it as ``config``.
    body_detector : object, optional
        What finds people by their bodies with several faces (``config.body_every > 0``): any object with
        ``detect(image_bgr) -> [(box px, score)]``; default OpenCV's HOG people detector.
    min_visibility : float, default 0.5
        Pose landmarks below this MediaPipe visibility count as missing joints.
    **keywords
        Deprecated (a DeprecationWarning): VisionConfig's fields as keywords, ``max_people`` for ``max_faces``;
        they replace those of ``config``.

    Raises
    ------
    ConfigError
        A setting out of range (one line naming its ``vision.`` key).
    VisionUnavailable
        The vision extra is not installed.
    """

    def __init__(
        self,
        config: VisionConfig | None = None,
        *,
        body_detector: Any = None,
        min_visibility: float = 0.5,
        **keywords: Any,
    ):
        config = (_with_old_keywords(config, keywords) if keywords else config or VisionConfig()).validate()
        mp = _mediapipe()
        self.config = config
        max_faces, workers, body_every = config.max_faces, config.workers, config.body_every
        self.refine_landmarks, self.pose_every = config.refine_landmarks, config.pose_every
        self.pose_min_confidence = float(config.pose_min_confidence)
        self.pose_smoothing = config.pose_smoothing
        self.eye_min_width_px = float(config.eye_min_width_px)
        self.face_min_size_px = float(config.face_min_size_px)
        self.far_face_min_size_px, self.far_face_angle_gain = config.far_face_min_size_px, config.far_face_angle_gain
        # far faces (between far_face_min_size_px and face_min_size_px): the short-range face detector on
        # the face's region enlarged to its input gives the keypoints of a coarse face direction; its graph
        # is made at the first far face (_far_face_finder), so a scene without one does not hold it
        self._far_faces_on = config.far_face_min_size_px < config.face_min_size_px
        self._far_faces: FarFaceKeypoints | None = None
        self._held_bodies: list | None = None  # per slot, the bodies of the last frame the pose graph ran
        self._held_boxes: list | None = None  # and that frame's face boxes (None: the one-person path)
        self._pose_age = 0  # frames since then
        # threads that run one frame's graphs side by side (MediaPipe releases the GIL)
        self._pool = ThreadPoolExecutor(workers, thread_name_prefix="hri-intent-vision") if workers > 1 else None
        self.max_faces, self.fov_deg, self.min_visibility = max_faces, config.fov_deg, min_visibility
        self.K_file = load_camera_calib(config.camera_calib) if config.camera_calib is not None else None
        self._mp = mp
        self._meshes = [self._new_mesh()]  # one face mesh per person slot
        self.mirror_mesh = config.mirror_mesh
        self._mirror_meshes = [self._new_mesh()] if self.mirror_mesh else []  # and one for its mirror image
        self._poses = [self._new_pose()]
        self._static_mesh = None  # the face mesh on head crops of bodies without a face (made when first needed)
        self.hand_every = config.hand_every
        self._hands = HandReader(mp) if config.hand_every > 0 else None  # raised hands' shape
        # several people: the full-range face detector (faces up to ~5 m, any
        # image shape) finds them; mesh and pose then run on a crop per face
        self._detector = _Serialized(self._new_face_detector()) if max_faces > 1 else None
        self._next_boxes: list | None = None  # its boxes on the last frame, this frame's person slots
        self.times = StageTimes()
        # several people: bodies found by a people detector too (people whose face the face detector
        # misses; default OpenCV's HOG, any object with detect(image_bgr) -> [(box px, score)]), run on
        # every body_every-th frame, its boxes used body_every frames later (meanwhile on a thread of its
        # own with workers > 1), each body followed by its skeleton between
        self._bodies = BodySlots(max_faces, body_every) if max_faces > 1 and body_every > 0 else None
        self._people_detector = (body_detector or HogPeopleDetector()) if self._bodies is not None else None
        # and, with face_tiles, by their faces on tiles of the frame (faces too small for the whole-frame
        # detector), at the same frames; these take only the body slots the people detector leaves free.
        # The tiles go through the frames' face detector graph, one image at a time (it keeps nothing from
        # one image to the next, so the same boxes come out; one graph less, ~20 MB)
        self._face_finder = (
            FaceTilesDetector(_Serialized(self._detector.graph, self._detector.lock))
            if self._bodies is not None and config.face_tiles
            else None
        )
        self._body_pool = (
            ThreadPoolExecutor(1, thread_name_prefix="hri-intent-bodies")
            if self._bodies is not None and workers > 1
            else None
        )
        self._pending_bodies = None  # the detection started body_every frames ago (a Future, or its result)
        self._body_poses: list = []  # one pose graph per followed body (BodySlots' graph index)
        self._found_boxes: list = []  # boxes of the last frame's people with a body found through a face (px)
        self._n = 0  # frames processed
        self._scene: np.ndarray | None = None  # the last frame's scene signature and size (scene cuts)
        self._size: tuple[int, int] | None = None

    @property
    def max_people(self) -> int:
        """Deprecated: ``max_faces``."""
        warnings.warn("MediaPipeFrontEnd.max_people is deprecated: use max_faces", DeprecationWarning, stacklevel=2)
        return self.max_faces

    def _new_face_detector(self):  # the full-range model: faces up to ~5 m, any image shape
        return self._mp.solutions.face_detection.FaceDetection(model_selection=1, min_detection_confidence=0.5)

    def _new_pose(self, smooth: bool = True, static: bool = False):  # smooth: vision.pose_smoothing applies
        return self._mp.solutions.pose.Pose(
            static_image_mode=static,
            model_complexity=1,
            smooth_landmarks=smooth and self.pose_smoothing,
            min_detection_confidence=self.pose_min_confidence,
        )

    def _new_mesh(self):
        return self._mp.solutions.face_mesh.FaceMesh(
            static_image_mode=False,
            max_num_faces=1,
            refine_landmarks=self.refine_landmarks,
            min_detection_confidence=0.5,
        )

    def _slot(self, k: int) -> None:
        while len(self._meshes) <= k:
            self._meshes.append(self._new_mesh())
        while self.mirror_mesh and len(self._mirror_meshes) <= k:
            self._mirror_meshes.append(self._new_mesh())
        while len(self._poses) <= k:
            self._poses.append(self._new_pose())

    def _far_face_finder(self) -> FarFaceKeypoints | None:
        """The far faces' keypoint finder, made when first needed (on the calling thread: the geometry
        step after the frame's graphs); None when far faces are off."""
        if self._far_faces is None and self._far_faces_on:
            self._far_faces = FarFaceKeypoints(
                self._mp.solutions.face_detection.FaceDetection(model_selection=0, min_detection_confidence=0.5)
            )
        return self._far_faces

    def _body_pose(self, g: int):
        if self.config.low_memory:  # one graph for every followed body, in static mode: nothing carries over
            if not self._body_poses:
                self._body_poses.append(_Serialized(self._new_pose(smooth=False, static=True)))
            return self._body_poses[0]
        # without MediaPipe's landmark smoothing: a graph passes from body to body as slots free up,
        # and its filter would carry the last body's joints and low visibilities onto the next one's
        # first frames (the new body loses its limbs, then itself); resetting the graph instead costs
        # ~200 ms. The graph still starts the next body from the last one's region of its crop (a crop
        # is placed around each body alike; where no pose is found there, its detector runs). The crop
        # moves with the body too.
        while len(self._body_poses) <= g:
            self._body_poses.append(self._new_pose(smooth=False))
        return self._body_poses[g]

    def close(self) -> None:
        for pool in (self._pool, self._body_pool):
            if pool is not None:
                pool.shutdown(wait=True)
        for m in (
            *self._meshes,
            *self._mirror_meshes,
            *self._poses,
            *self._body_poses,
            *(g for g in (self._detector, self._static_mesh) if g is not None),
            *((self._far_faces.graph,) if self._far_faces is not None else ()),
        ):
            m.close()
        if self._hands is not None:
            self._hands.close()

    def __enter__(self) -> MediaPipeFrontEnd:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def intrinsics(self, image_size: tuple[int, int]) -> np.ndarray:
        return self.K_file if self.K_file is not None else camera_matrix(image_size, self.fov_deg)

    def _pose(self, k: int, rgb: np.ndarray, x0: int, y0: int, size: tuple[int, int], graph=None) -> np.ndarray | None:
        h, w = rgb.shape[:2]
        if h < 8 or w < 8:
            return None
        r = (graph or self._poses[k]).process(rgb)
        if r.pose_landmarks is None:
            return None
        lm = np.array([(p.x * w + x0, p.y * h + y0) for p in r.pose_landmarks.landmark])
        vis = np.array([p.visibility for p in r.pose_landmarks.landmark])
        return to_body25(lm, vis, size, self.min_visibility)

    def _face_boxes(self, rgb: np.ndarray) -> list[tuple[int, int, int, int]] | None:
        """Face crops (x0, y0, x1, y1) px, left to right, at most max_faces;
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
        boxes = [b for _, b in sorted(boxes, reverse=True)[: self.max_faces]]
        return sorted(boxes) if len(boxes) >= 2 else None

    def _mesh(self, k: int, rgb: np.ndarray, x0: int, y0: int) -> np.ndarray | None:
        h, w = rgb.shape[:2]
        if h < 8 or w < 8:
            return None
        return self._mesh_points(
            self._meshes[k], self._mirror_meshes[k] if self.mirror_mesh else None, rgb, w, h, x0, y0
        )

    def _head_mesh(self, rgb: np.ndarray, body: np.ndarray) -> np.ndarray | None:
        """The face mesh (static mode) on a square around a body's head joints,
        enlarged to at least 256 px: faces of ~40-80 px that the whole-frame
        mesh misses. None without head joints or without a face there."""
        import cv2

        head = np.array([body[i, :2] for i in HEAD_JOINTS if present(body, i)])
        if len(head) < 2:
            return None
        sh = shoulder_width(body, min_confidence=0.0, missing=0.0)
        side = max(2.5 * float(np.ptp(head[:, 0])), 0.9 * sh, 40.0)
        cx, cy = head.mean(axis=0)
        h, w = rgb.shape[:2]
        x0, y0 = int(max(0, cx - side / 2)), int(max(0, cy - side / 2))
        x1, y1 = int(min(w, cx + side / 2)), int(min(h, cy + side / 2))
        if x1 - x0 < 16 or y1 - y0 < 16:
            return None
        crop = rgb[y0:y1, x0:x1]
        scale = max(1.0, 256.0 / max(crop.shape[:2]))
        if scale > 1:
            crop = cv2.resize(
                crop,
                (int(round(crop.shape[1] * scale)), int(round(crop.shape[0] * scale))),
                interpolation=cv2.INTER_LINEAR,
            )
        if self._static_mesh is None:
            self._static_mesh = self._mp.solutions.face_mesh.FaceMesh(
                static_image_mode=True,
                max_num_faces=1,
                refine_landmarks=self.refine_landmarks,
                min_detection_confidence=0.5,
            )
        # landmarks are relative to the crop, whatever its scale; static mode: one graph serves the mirror too
        return self._mesh_points(
            self._static_mesh,
            self._static_mesh if self.mirror_mesh else None,
            np.ascontiguousarray(crop),
            x1 - x0,
            y1 - y0,
            x0,
            y0,
        )

    @staticmethod
    def _mesh_points(graph, mirror_graph, image: np.ndarray, w: int, h: int, x0: int, y0: int) -> np.ndarray | None:
        """The face mesh's points (frame px) on an image that shows the frame's (w, h) region at (x0, y0);
        with ``mirror_graph``, averaged with those of the image mirrored when it finds the same face."""
        pts = _landmarks(graph.process(image), w, h, x0, y0)
        if pts is None or mirror_graph is None:
            return pts
        seen = _landmarks(mirror_graph.process(np.ascontiguousarray(image[:, ::-1])), w, h, x0, y0, mirrored=True)
        return symmetrized(pts, seen) if _same_face(pts, seen) else pts

    def _face_obs(self, pts: np.ndarray, K: np.ndarray, rgb: np.ndarray) -> FaceObservation | None:
        size = max(np.ptp(pts[:, 0]), np.ptp(pts[:, 1]))
        if size < self.face_min_size_px:  # the mesh regresses toward a frontal face: its head pose is no use
            return self._far_face_obs(pts, size, K, rgb)
        try:
            R, t = head_pose_from_points(pts[list(FACE_MESH_IDS)], K)
        except ValueError:
            return None
        if not (t[2] > 0):
            return None
        if len(pts) <= _IRIS_IDS_FROM:  # a mesh without iris (refine_landmarks off): no eye gaze
            return FaceObservation(t, R)
        # eye vectors only for two open eyes wide enough to measure
        g = {side: eye_gaze(*(pts[i] for i in ids), R, K, side, self.eye_min_width_px) for side, ids in EYE_IDS.items()}
        ok = all(np.all(np.isfinite(v)) for v in g.values())
        return FaceObservation(t, R, g["left"] if ok else None, g["right"] if ok else None)

    def _far_face_obs(self, pts: np.ndarray, size: float, K: np.ndarray, rgb: np.ndarray) -> FaceObservation | None:
        """A face too small for the mesh's head pose: the coarse direction of the face detector's keypoints
        (far_face.py), its turn from the camera line widened by far_face_angle_gain; no eye vectors (the
        face direction stands for the eyes). None below far_face_min_size_px or without a detection there."""
        if not self._far_faces_on or size < self.far_face_min_size_px:
            return None
        found = self._far_face_finder().keypoints(rgb, pts[:, :2].min(axis=0) / 2 + pts[:, :2].max(axis=0) / 2, size)
        return self._coarse_face(found[0], K) if found is not None else None

    def _far_face_of_body(self, body: np.ndarray, K: np.ndarray, rgb: np.ndarray) -> FaceObservation | None:
        """A body without a face mesh (a face too small for it): the coarse face the face detector finds
        on its head, when its box spans far_face_min_size_px up to face_min_size_px. Never a body seen
        from the back (what the detector finds there is not its face)."""
        from .. import _core

        head = np.array([body[i, :2] for i in HEAD_JOINTS if present(body, i)])
        if not self._far_faces_on or len(head) < 2 or _core.seen_from_back(np.ascontiguousarray(body, dtype=float)):
            return None
        # the face about as wide as the head joints' spread (ear to ear) or half the shoulders
        size = max(float(np.ptp(head[:, 0])), 0.5 * shoulder_width(body, min_confidence=0.0, missing=0.0), 8.0)
        found = self._far_face_finder().keypoints(rgb, head.mean(axis=0), size)
        if found is None or not (self.far_face_min_size_px <= found[1] < self.face_min_size_px):
            return None
        return self._coarse_face(found[0], K)

    def _coarse_face(self, kp: np.ndarray, K: np.ndarray) -> FaceObservation | None:
        """The coarse face of the detector's keypoints: its pose by solvePnP, its turn widened."""
        try:
            R, t = keypoint_head_pose(kp, K)
        except ValueError:
            return None
        if not (t[2] > 0):
            return None
        return FaceObservation(t, widened_turn(R, t, self.far_face_angle_gain), coarse=True)

    def process(self, image_bgr: np.ndarray, t_s: float, index: int = 0) -> Frame:
        import cv2

        fault = image_fault(image_bgr)
        if fault:  # the sources skip such frames (SourceStats.bad_frame) before they get here
            raise RecordingError(f"expected a BGR uint8 image (h, w, 3), got {fault}")
        h, w = image_bgr.shape[:2]
        size = (w, h)
        rgb = cv2.cvtColor(image_bgr, cv2.COLOR_BGR2RGB)
        rgb.flags.writeable = False
        t0 = time.perf_counter()
        # a scene cut (a video's edit, the next photo of a folder) or a new frame size: nothing of the
        # last frame holds, neither its bodies (pose_every) nor the bodies followed nor its face boxes
        scene = scene_signature(image_bgr)
        cut = self._n > 0 and (size != self._size or is_scene_cut(self._scene, scene))
        self._scene, self._size = scene, size
        if cut:
            self._held_bodies, self._pending_bodies = None, None
            if self._bodies is not None:
                self._bodies.clear()
        # several people: the person slots come from the face detector's boxes of the frame processed
        # before (a face moves a few px a frame at 30 FPS; its crops are twice its size), the detector of
        # this frame runs beside the slots' graphs; the first frame and a cut wait for their own
        first = self._detector is not None and (self._n == 0 or cut)
        if first:
            self._next_boxes = self._face_boxes(rgb)  # this frame's and the next one's
        boxes = self._next_boxes
        # The jobs of this frame: (face mesh, pose) per person slot. Each graph
        # sees its frames in the same order whatever the number of workers, so
        # the results do not depend on it; the workers only run graphs side by side.
        if boxes is None:  # one person: face mesh and pose on the whole frame
            jobs = [(lambda: self._mesh(0, rgb, 0, 0)), (lambda: self._pose(0, rgb, 0, 0, size))]
        else:
            jobs = []
            for k, (x0, y0, x1, y1) in enumerate(boxes):
                half = (x1 - x0) / 2  # the crop is a square twice the face's size
                cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
                bx0, bx1 = int(max(0, cx - 3 * half)), int(min(w, cx + 3 * half))
                by0, by1 = int(max(0, cy - half)), int(min(h, cy + 7 * half))
                jobs.append(
                    lambda k=k, b=(x0, y0, x1, y1): self._mesh(
                        k, np.ascontiguousarray(rgb[b[1] : b[3], b[0] : b[2]]), b[0], b[1]
                    )
                )
                jobs.append(
                    lambda k=k, b=(bx0, by0, bx1, by1): self._pose(
                        k, np.ascontiguousarray(rgb[b[1] : b[3], b[0] : b[2]]), b[0], b[1], size
                    )
                )
        # pose_every > 1: between pose frames each slot keeps its last body (same slots only)
        held = self._held_bodies
        hold = (
            held is not None
            and self._pose_age + 1 < self.pose_every
            and len(held) == len(jobs) // 2
            and _same_slots(self._held_boxes, boxes)
            and not any(_hand_raised(b) for b in held if b is not None)
        )
        if hold:
            jobs[1::2] = [(lambda b=b: b) for b in held]
        for k in range(len(jobs) // 2):  # graphs created here, not inside the worker threads
            self._slot(k)
        n_faces = len(jobs) // 2
        self._body_jobs(image_bgr, rgb, size, jobs)
        # the next frame's face boxes, last: on every frame while there are several faces, on every
        # _FACE_SEARCH_EVERY-th while there is one (a second face is used that many frames later at most)
        search = self._detector is not None and not first and (boxes is not None or self._n % _FACE_SEARCH_EVERY == 0)
        if search:
            jobs.append(lambda: self._face_boxes(rgb))
        results = list(self._pool.map(lambda f: f(), jobs)) if self._pool is not None else [f() for f in jobs]
        if search:
            self._next_boxes = results.pop()
        meshes, bodies = results[0 : 2 * n_faces : 2], results[1 : 2 * n_faces : 2]
        self._pose_age = self._pose_age + 1 if hold else 0
        if not hold:
            self._held_bodies, self._held_boxes = list(bodies), boxes
        followed = results[2 * n_faces :]  # the bodies found by the body detector, as followed
        if self._bodies is not None:
            others = [b for b in bodies if b is not None]
            kept = self._bodies.update(followed, others, size)
            followed = [b for b, k in zip(followed, kept) if k]
            self._found_boxes = [bx for bx in (skeleton_box(b, size) for b in others) if bx is not None]
        for body in followed:  # a followed body takes a face found without a body (its face, by geometry)
            k = next(
                (
                    i
                    for i, (pts, b) in enumerate(zip(meshes, bodies))
                    if b is None and pts is not None and face_in_head_region(pts, body)
                ),
                None,
            )
            if k is not None:
                bodies[k] = body
            else:
                meshes.append(None)
                bodies.append(body)
        for k, (pts, body) in enumerate(zip(meshes, bodies)):
            if pts is None and body is not None:  # a body whose face the mesh missed (small, far): look at its head
                meshes[k] = self._head_mesh(rgb, body)
        t1 = time.perf_counter()
        K = self.intrinsics(size)
        people = pair_faces_and_bodies(
            meshes,
            bodies,
            lambda pts: self._face_obs(pts, K, rgb),
            body_face=lambda body: self._far_face_of_body(body, K, rgb),
        )
        t2 = time.perf_counter()
        if self._hands is not None and self._n % self.hand_every == 0:
            people = [
                p if p.joints is None else dataclasses.replace(p, hands=self._hands.read(rgb, p.joints)) for p in people
            ]
        self.times.frames += 1
        self.times.graphs_s += t1 - t0
        self.times.geometry_s += t2 - t1
        self.times.hands_s += time.perf_counter() - t2
        self._n += 1
        return Frame(
            float(t_s), size, tuple(people), index, image_bgr, face_channel=True, eyes_checked=True, scene=scene
        )

    def _detect_people(self, image_bgr: np.ndarray) -> tuple[list, list]:
        """The people detector's body boxes, and (body box, face box) per face found on tiles (or none)."""
        size = (image_bgr.shape[1], image_bgr.shape[0])
        faces = self._face_finder.faces(image_bgr) if self._face_finder is not None else []
        return self._people_detector.detect(image_bgr), [(body_box_of_face(f, size), f) for f, _ in faces]

    def _body_jobs(self, image_bgr: np.ndarray, rgb: np.ndarray, size: tuple[int, int], jobs: list) -> None:
        """Appends a pose job per followed body to ``jobs`` (in slot order). On
        every body_every-th frame the detection started body_every frames ago
        adds bodies first and a new one starts on this frame."""
        if self._bodies is None:
            return
        if self._n % self._bodies.every == 0:
            if self._pending_bodies is not None:
                p = self._pending_bodies
                bodies, below_faces = p.result() if isinstance(p, Future) else p
                self._bodies.add_detections(bodies, self._found_boxes, below_faces=below_faces)
            image = image_bgr.copy()  # the caller may draw on its image while the detectors read this one
            self._pending_bodies = (
                self._body_pool.submit(self._detect_people, image)
                if self._body_pool is not None
                else self._detect_people(image)
            )
        for slot in self._bodies.slots:
            c = pose_crop(slot.box, size)
            graph = self._body_pose(slot.graph)  # made here, not inside the worker threads
            if c is None:
                jobs.append(lambda: None)
                continue
            jobs.append(
                lambda c=c, g=graph: self._pose(
                    -1, np.ascontiguousarray(rgb[c[1] : c[3], c[0] : c[2]]), c[0], c[1], size, graph=g
                )
            )


class _Serialized:
    """A graph that keeps no state between images (a static-mode graph, the face detector), shared by
    jobs that run side by side: one ``process`` at a time under ``lock`` (a MediaPipe graph takes one
    input at a time; without state, the order of the images changes nothing). Several wrappers of one
    graph share its lock."""

    def __init__(self, graph, lock: threading.Lock | None = None):
        self.graph, self.lock = graph, lock or threading.Lock()

    def process(self, image: np.ndarray):
        with self.lock:
            return self.graph.process(image)

    def close(self) -> None:
        self.graph.close()


def _hand_raised(body: np.ndarray) -> bool:
    """Is either wrist of a BODY_25 body raised (hands.RAISED_BELOW_SHOULDER_BW)?"""
    return any(raised_wrists(body))


def _same_slots(before: list | None, now: list | None) -> bool:
    """Do the person slots hold the same people as at the last pose frame? Both the one-person path,
    or as many face boxes with each one's centre inside the box the slot had then."""
    if before is None or now is None:
        return before is None and now is None
    return len(before) == len(now) and all(
        b[0] <= (n[0] + n[2]) / 2 <= b[2] and b[1] <= (n[1] + n[3]) / 2 <= b[3] for b, n in zip(before, now)
    )


# Face-mesh points that stand for BODY_25's nose, eyes and ears (a person found by the face alone);
# the eyes are the iris centres, or the midpoint of the eye's corners for a mesh without iris.
_HEAD_JOINTS_OF_MESH = {Joint.NOSE: 1, Joint.R_EYE: 468, Joint.L_EYE: 473, Joint.R_EAR: 234, Joint.L_EAR: 454}
_EYE_CORNERS_OF_MESH = {Joint.R_EYE: (33, 133), Joint.L_EYE: (362, 263)}
_IRIS_IDS_FROM = 468  # points 468..477 exist only with refine_landmarks


# Mesh points used for the head pose, the eyes and the head joints, with their mirror partners
# (the subject's right and left): nose tip, chin, eye corners, mouth corners, lids, iris centres, ears.
_MIRROR_PAIRS = ((1, 1), (152, 152), (33, 263), (133, 362), (61, 291), (159, 386), (145, 374), (468, 473), (234, 454))


def _landmarks(result, w: int, h: int, x0: int, y0: int, mirrored: bool = False) -> np.ndarray | None:
    """The first face's mesh points in frame px, from a mesh run on a (w, h) crop at (x0, y0);
    ``mirrored``: the crop was mirrored left-right, the points are put back where they are in the frame."""
    if not result.multi_face_landmarks:
        return None
    lm = result.multi_face_landmarks[0].landmark
    return np.array([((1.0 - p.x if mirrored else p.x) * w + x0, p.y * h + y0) for p in lm])


def _same_face(pts: np.ndarray, of_mirror: np.ndarray | None) -> bool:
    """Did the mesh on the mirror image find the same face? (Each mesh looks for one face: with two
    in view the mirror's may take the other.) Their noses within a fifth of the face's width."""
    if of_mirror is None:
        return False
    return float(np.linalg.norm(pts[1] - of_mirror[1])) < 0.2 * float(np.ptp(pts[:468, 0]))


def symmetrized(pts: np.ndarray, of_mirror: np.ndarray) -> np.ndarray:
    """The mesh points of a face averaged, at the points used (``_MIRROR_PAIRS``), with those of its
    mirror image (``of_mirror``: already put back in the frame, so its right eye is the face's left).
    MediaPipe's mesh is not mirror-symmetric (a mirrored face reads up to 7 degrees off in head yaw,
    6 in the eyes); the average is, so a mirrored scene gives mirrored measurements. The other
    points stay the face's own (nothing reads them but the mesh's extent)."""
    out = pts.copy()
    for a, b in _MIRROR_PAIRS:
        if max(a, b) < min(len(pts), len(of_mirror)):  # no iris points without refine_landmarks
            out[a], out[b] = (pts[a] + of_mirror[b]) / 2, (pts[b] + of_mirror[a]) / 2
    return out


def head_joints_from_mesh(pts: np.ndarray) -> np.ndarray:
    """BODY_25 with only the nose, eyes and ears filled from face-mesh points (px), confidence 0.9."""
    j = np.zeros((25, 3))
    for b, m in _HEAD_JOINTS_OF_MESH.items():
        xy = pts[m] if m < len(pts) else pts[list(_EYE_CORNERS_OF_MESH[b])].mean(axis=0)
        j[b] = (xy[0], xy[1], 0.9)
    return j


def face_in_head_region(mesh_pts: np.ndarray, body: np.ndarray) -> bool:
    """Does the face belong to this body? Its nose (mesh point 1) lies within
    half a reach of the body's nearest head joint (nose, eyes, ears), or within
    a reach of its neck when no head joint shows; reach = the larger of the
    shoulder width and three face widths (px). Never a body seen from the back
    (a face turned to the camera cannot be its face: a hug, a crowd)."""
    from .. import _core

    if _core.seen_from_back(np.ascontiguousarray(body, dtype=float)):
        return False

    face_w = float(np.ptp(mesh_pts[:, 0]))
    reach = max(shoulder_width(body, missing=0.0), 3 * face_w, 1.0)
    nose = mesh_pts[1]
    head = [body[i, :2] for i in HEAD_JOINTS if present(body, i)]
    if head:
        return min(float(np.hypot(*(nose - p))) for p in head) <= reach / 2
    return present(body, Joint.NECK) and float(np.hypot(*(nose - body[Joint.NECK, :2]))) <= reach


def pair_faces_and_bodies(meshes: list, bodies: list, face_obs, body_face=None) -> list[PersonObservation]:
    """People from the face meshes and bodies found per slot: a face goes with a
    body only when it lies in that body's head region; a face without a body is
    a person with a face (head joints from the mesh); a body without a face is a
    person with the face ``body_face(body)`` gives (a far face found on its
    head; default none), else without one."""
    people: list[PersonObservation] = []
    for pts, body in zip(meshes, bodies):
        face = face_obs(pts) if pts is not None else None
        if pts is not None and body is not None and face_in_head_region(pts, body):
            people.append(PersonObservation(face=face, joints=body))
            continue
        if pts is not None:
            people.append(PersonObservation(face=face, joints=head_joints_from_mesh(pts)))
        if body is not None:
            people.append(PersonObservation(face=body_face(body) if body_face is not None else None, joints=body))
    return people


def _with_old_keywords(config: VisionConfig | None, keywords: dict[str, Any]) -> VisionConfig:
    """``config`` (default VisionConfig()) with the front end's old keywords in, with a DeprecationWarning."""
    fields = {"max_faces" if k == "max_people" else k: v for k, v in keywords.items()}
    unknown = sorted(set(fields) - {f.name for f in dataclasses.fields(VisionConfig)})
    if unknown:
        raise TypeError(f"MediaPipeFrontEnd() got unexpected keyword arguments {unknown}")
    warnings.warn(
        f"MediaPipeFrontEnd({', '.join(f'{k}=' for k in keywords)}) is deprecated: pass a VisionConfig "
        "(max_people is its max_faces)",
        DeprecationWarning,
        stacklevel=3,
    )
    return dataclasses.replace(config or VisionConfig(), **fields)
