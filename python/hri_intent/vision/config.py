"""The ``[vision]`` section: the settings of the MediaPipe front end, checked here
(:meth:`VisionConfig.validate`) for the front end, the sources that open it and the CLI."""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass
from typing import Any

from .._config_base import documented, flag, number, path

__all__ = ["VisionConfig"]


@documented
@dataclass(frozen=True)
class VisionConfig:
    """The MediaPipe front end (camera, video and image sources; :class:`~hri_intent.vision.MediaPipeFrontEnd`)."""

    # faces (people) looked for per frame, 1..8: a group of six at 640x480. Each face found costs a face mesh,
    # its mirror's and a pose every frame, 40-50 ms of CPU at 640x480 (README: Live rate); a face not there
    # costs nothing, so one person runs as fast at 6 as at 2
    max_faces: int = 6
    # threads of the front end, 1..8: a frame's graphs run side by side on them, with the same results whatever
    # the number (beyond the machine's cores they only wait)
    workers: int = 2
    fov_deg: float = 60.0  # assumed horizontal field of view without a calibration (degrees)
    camera_calib: str | None = None  # OpenCV YAML / JSON file with camera_matrix; None: from fov_deg
    # The front end's cost (README: Weak hardware / aarch64; lighter for one weak core: no iris, pose_every 3):
    refine_landmarks: bool = True  # face mesh with iris (eye gaze); false: no iris, the gaze is the head's direction
    # run the pose landmarks on every n-th frame (1..4); between, the last body is held (2: a body at most
    # one frame old, ~12 ms less CPU a frame, one person at 30 FPS on 2 cores; 1: every frame)
    pose_every: int = 2
    # several faces: people found by their bodies too (OpenCV's HOG people detector), every n-th frame; 0: off
    body_every: int = 10
    # eye vectors only for open eyes at least this wide (corner to corner, px; about
    # 2 m from a 640-px-wide 60-degree camera); smaller eyes: the head's direction
    eye_min_width_px: float = 8.0
    # a face gives a head pose only if its mesh spans at least this many px (the larger side;
    # about 2.6 m from a 640-px-wide 60-degree camera): smaller meshes regress toward a frontal
    # face (a face looking down reads 10 degrees off the camera at 16-27 px), so they count as no face
    face_min_size_px: float = 32.0
    # a smaller face down to this size (the mesh's or the detector box's larger side, px; about 7 m
    # from a 640-px-wide 60-degree camera) gives a coarse face direction from the face detector's six
    # keypoints instead (docs: Far faces), the face marked coarse; below it no face, as before (at
    # face_min_size_px or more: no far faces at all)
    far_face_min_size_px: float = 12.0
    # a coarse face's measured turn away from the camera counts this many times (>= 1): the keypoints
    # read 0.54-0.71 of the mesh's yaw on the development sets' faces scaled to 15-30 px, and their
    # scatter is wider (docs: Far faces)
    far_face_angle_gain: float = 1.5
    # the face mesh also on each face's mirror image, the two averaged (MediaPipe's mesh is not
    # mirror-symmetric: a mirrored face reads up to 7 degrees off in head yaw); one more mesh per face
    mirror_mesh: bool = True
    # MediaPipe's pose detector keeps a person from this detection score on (between 0 and 1,
    # both excluded); its own default 0.5 misses small or dim people that 0.3 finds (README: real footage)
    pose_min_confidence: float = 0.3
    # MediaPipe's own smoothing of the tracked pose's landmarks (its one-euro filter): it damps a fast wave's
    # swing by a third to a half (a webcam wave's wrist 0.22 -> 0.17 shoulder widths a swing) and freezes a
    # wrist that pivots; the gesture stream filters the joints itself (its landmark filter). Off on the
    # greetings set: clear greetings 5/7 -> 6/7 (the close-up bow), wave_right precision 0.86 -> 1.00
    pose_smoothing: bool = False
    # several faces: people found by their faces on tiles of the frame too, at the body detector's
    # frames (the face detector sees a whole 640x480 frame at 0.30 of its size, a tile at 0.52)
    face_tiles: bool = True
    # the hand model on each raised hand (wrist above shoulder height) every n-th frame, for its shape
    # (an open hand waves; a fist or a sign does not: gestures.wave_min_open_hand_fraction); 0: off.
    # Costs one hand model run (palm detector and landmarks, ~10 ms) per raised hand on those frames
    hand_every: int = 2
    # a smaller memory (a 2 GB board; `run --low-memory`; docs: Memory): the bodies followed from the body
    # detector share one pose graph in static mode instead of one tracking graph each (a pose graph holds
    # ~110 MB once it ran), so each of their poses runs MediaPipe's pose detector too (no tracking between
    # frames). The faces' own poses keep their tracking graphs (the gestures need them)
    low_memory: bool = False

    def validate(self) -> VisionConfig:
        number("vision.max_faces", self.max_faces, 1, 8, integer=True)
        number("vision.workers", self.workers, 1, 8, integer=True)
        number("vision.fov_deg", self.fov_deg, 0, 180, lo_open=True, hi_open=True, unit="degrees")
        path("vision.camera_calib", self.camera_calib)
        flag("vision.refine_landmarks", self.refine_landmarks)
        number("vision.pose_every", self.pose_every, 1, 4, integer=True)
        number("vision.body_every", self.body_every, 0, 300, integer=True, unit="frames", note="0: no body detector")
        for name in ("eye_min_width_px", "face_min_size_px", "far_face_min_size_px"):
            number(f"vision.{name}", getattr(self, name), 0, 1000, hi_open=True, unit="pixels")
        number("vision.far_face_angle_gain", self.far_face_angle_gain, 1, 10)
        flag("vision.mirror_mesh", self.mirror_mesh)
        number("vision.pose_min_confidence", self.pose_min_confidence, 0, 1, lo_open=True, hi_open=True)
        flag("vision.face_tiles", self.face_tiles)
        flag("vision.pose_smoothing", self.pose_smoothing)
        number("vision.hand_every", self.hand_every, 0, 300, integer=True, unit="frames", note="0: no hand model")
        flag("vision.low_memory", self.low_memory)
        return self

    def front_end_options(self) -> dict[str, Any]:
        """Deprecated: the front end takes the VisionConfig itself (``MediaPipeFrontEnd(config)``). The
        front end's old keywords (``max_people`` for ``max_faces``)."""
        warnings.warn(
            "VisionConfig.front_end_options() is deprecated: pass the VisionConfig itself "
            "(MediaPipeFrontEnd(config), video_frames(..., vision=config), ...)",
            DeprecationWarning,
            stacklevel=2,
        )
        options = dataclasses.asdict(self)
        options["max_people"] = options.pop("max_faces")
        return options
