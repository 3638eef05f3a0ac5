"""What the front ends observe and the readers read, shared by every layer:
people (a face and / or a BODY_25 skeleton) in one :class:`Frame`.

Conventions: time in seconds from the start of the source; image size in
pixels; joints BODY_25 (x_px, y_px, confidence), a missing joint (0, 0, 0);
faces in the camera frame (x right, y down, z forward, metres); head
rotation in OpenFace 2's convention (frontal = identity).
"""

from __future__ import annotations

import logging
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from types import TracebackType

import numpy as np

from . import _core

__all__ = [
    "FaceObservation",
    "PersonObservation",
    "Frame",
    "SourceStats",
    "RecordingError",
    "TooManyBadFrames",
    "OutputError",
    "face_from_openface",
    "FrameSource",
    "IMAGE_SUFFIXES",
    "VIDEO_SUFFIXES",
    "THESIS_IMAGE_SIZE",
]

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp")
VIDEO_SUFFIXES = (".mp4", ".avi", ".mov", ".mkv", ".webm", ".m4v", ".mpg", ".mpeg")
THESIS_IMAGE_SIZE = (640, 480)  # the thesis camera (px)


class RecordingError(ValueError):
    """An input (a recording, a frame file, a video, a camera) is missing, empty or malformed."""


class OutputError(OSError):
    """An output (the events file, the annotated video, a bag) cannot be written or finished: the disk is
    full, the folder read-only, the path a directory. The message names the file and the cause."""


class TooManyBadFrames(RecordingError):
    """A source gave ``system.max_bad_frames`` unusable frames in a row: it is broken, not noisy."""


_log = logging.getLogger("hri_intent")


@dataclass(frozen=True)
class FaceObservation:
    """A face in the camera frame (x right, y down, z forward, metres)."""

    head_position_m: np.ndarray  # (3,)
    head_rotation: np.ndarray  # (3, 3), OpenFace convention: frontal = identity, forward = -R[:, 2]
    gaze_left: np.ndarray | None = None  # unit eye vectors, camera frame; (0, 0, -1) looks at the camera
    gaze_right: np.ndarray | None = None
    # a far face's coarse direction (the face detector's keypoints, no eyes; its turn from the camera
    # line counted vision.far_face_angle_gain times), not the face mesh's head pose
    coarse: bool = False


@dataclass(frozen=True)
class PersonObservation:
    """One person in one frame: a face, a BODY_25 skeleton, or both.

    Parameters
    ----------
    face : FaceObservation or None
        The face in the camera frame (x right, y down, z forward, metres; head
        rotation in OpenFace 2's convention, frontal = identity; eye vectors
        optional); :func:`face_from_openface` makes one from an OpenFace row.
        None: no face was found for this person.
    joints : numpy.ndarray, shape (25, 3), or None
        OpenPose BODY_25 (x_px, y_px, confidence), a missing joint (0, 0, 0);
        :func:`hri_intent.vision.to_body25` converts MediaPipe's 33 landmarks.
        The live system tracks and scores only people with joints.
    hands : numpy.ndarray, shape (2, 21, 3), or None
        The right and left hand's keypoints (OpenPose's hand layout; zeros: not
        found); the live system reads their shape (:mod:`hri_intent.hand_shape`).
        None: not looked at.

    Notes
    -----
    Without a face, potential intent is never given by default (posture alone
    cannot see where a person looks): the fusion's ``missing = "face_required"``.
    Where the source has no face channel at all, say so (``Frame(face_channel=False)``
    to the live system, or ``FusionConfig(missing="renormalize")`` to
    :class:`~hri_intent.detector.PotentialIntentDetector`) and posture alone counts.

    Examples
    --------
    >>> PotentialIntentDetector().score([PersonObservation(face=None, joints=j)])[0].potential_intent
    False
    """

    face: FaceObservation | None = None
    joints: np.ndarray | None = None  # (25, 3) BODY_25 x_px, y_px, confidence; missing joint = (0, 0, 0)
    # (2, 21, 3) the person's right and left hand keypoints (OpenPose's hand layout, x_px, y_px, confidence;
    # a hand not found all zeros); None: the hands were not looked at (hri_intent.hand_shape)
    hands: np.ndarray | None = None


def face_from_openface(
    pose_T_mm: Sequence[float],
    pose_R_rad: Sequence[float],
    gaze_0: Sequence[float] | None = None,
    gaze_1: Sequence[float] | None = None,
) -> FaceObservation:
    """A FaceObservation from one OpenFace 2 CSV row (pose_Tx/Ty/Tz mm, pose_Rx/Ry/Rz rad, gaze_0_*, gaze_1_*)."""
    T = np.asarray(pose_T_mm, dtype=float)
    R = np.asarray(pose_R_rad, dtype=float)
    if T.shape != (3,) or R.shape != (3,):
        raise ValueError("pose_T_mm and pose_R_rad must have 3 values each")
    return FaceObservation(
        T / 1000.0,
        _core.openface_rotation(*R),
        None if gaze_0 is None else np.asarray(gaze_0, float),
        None if gaze_1 is None else np.asarray(gaze_1, float),
    )


@dataclass(frozen=True)
class Frame:
    """One frame of a source: when it was taken and the people in it, what
    :meth:`~hri_intent.live.system.InteractionSystem.step` takes.

    Parameters
    ----------
    t_s : float
        Seconds since the start of the source; frames come in time order.
    image_size : tuple of int
        (width, height) of the image, px.
    people : tuple of PersonObservation
        Everybody seen, in no particular order (ids come from the tracker).
    index : int, optional
        The frame's number in its source (messages name it).
    image : numpy.ndarray or None, optional
        The BGR uint8 image (h, w, 3), when there is one: the tracker uses its
        appearance, the annotated video draws on it.
    face_channel : bool, optional
        True (default): the source looks for faces, so a person without one was
        not seen facing the camera and gets no potential intent. False: the source
        has no face channel at all (the thesis CSV, OpenPose without OpenFace, a
        body-only pose estimator of your own); the fusion's default rule becomes
        ``renormalize`` and posture alone can give potential intent.
    eyes_checked : bool, optional
        The source gives eye vectors only for eyes it could measure (the camera
        front end), so they are used at any distance; False:
        ``gaze.eye_max_distance_m`` applies.
    scene : numpy.ndarray or None, optional
        The image's scene signature, when the source computed it.

    Examples
    --------
    Your own pose estimator, no face detector::

        frame = Frame(t_s, (640, 480), (PersonObservation(joints=j),), i, face_channel=False)
    """

    t_s: float  # seconds since the start of the source
    image_size: tuple[int, int]  # (width, height) px
    people: tuple[PersonObservation, ...]  # in no particular order: ids come from the tracker
    index: int = 0
    image: np.ndarray | None = None  # BGR uint8 (camera / video / images only)
    # The source looks for faces (camera, video, images, OpenPose with OpenFace, your
    # own frames unless you say otherwise): a person without a face was not seen facing
    # the camera. False: no face channel at all (thesis CSV, OpenPose alone), the
    # body-only fallback applies.
    face_channel: bool = True
    # The source gives eye vectors only for eyes it could measure (the camera front
    # end: open eyes at least vision.eye_min_width_px wide), so the intent step uses
    # them at any distance; False (OpenFace, thesis CSV): gaze.eye_max_distance_m applies.
    eyes_checked: bool = False
    # The image's scene signature (vision.scene.scene_signature) when the source computed it
    # (the camera front end, for its own cut test), so the tracker does not compute it again.
    scene: np.ndarray | None = None


@dataclass
class SourceStats:
    """What a source skipped, counted (reported at the end of a run).

    Every source reports a frame it cannot use (an image it cannot decode, a
    file it cannot parse, an absurd stamp) with :meth:`bad_frame` and goes on;
    :meth:`good_frame` after each frame it could use. The first bad frame of
    each kind is logged as a warning, the rest only counted; after
    ``max_bad_in_row`` bad frames in a row the source is broken, not noisy:
    :class:`TooManyBadFrames`.
    """

    frames: int = 0
    total_frames: int | None = None  # frames the source holds, when known (files; not a camera)
    skipped: list[str] = field(default_factory=list)  # a message per bad frame (the first MAX_MESSAGES)
    dropped: int = 0  # live sources: frames dropped because processing fell behind
    faces_failed: int = 0  # OpenFace rows with success = 0
    bad: dict[str, int] = field(default_factory=dict)  # bad frames per kind
    max_bad_in_row: int = 30
    bad_in_row: int = 0

    MAX_MESSAGES = 100  # a long run with a flaky camera keeps the first messages, counts the rest

    def bad_frame(self, kind: str, detail: str) -> None:
        """Count a frame the source could not use; ``kind`` groups them (e.g. "image encoding"),
        ``detail`` says which and why (one line)."""
        first = kind not in self.bad
        self.bad[kind] = self.bad.get(kind, 0) + 1
        self.bad_in_row += 1
        if len(self.skipped) < self.MAX_MESSAGES:
            self.skipped.append(detail)
        if first:
            _log.warning(f"skipped a bad frame: {detail} (further {kind} faults are counted, not logged)")
        if self.bad_in_row >= self.max_bad_in_row:
            raise TooManyBadFrames(
                f"{self.bad_in_row} bad frames in a row, the last: {detail} (system.max_bad_frames = "
                f"{self.max_bad_in_row})"
            )

    def good_frame(self) -> None:
        self.bad_in_row = 0

    @property
    def bad_frames(self) -> int:
        return sum(self.bad.values())


class FrameSource:
    """The frames of one source, and a context manager that closes what the
    source opened (a camera, a video file, the MediaPipe graphs) when the
    ``with`` block ends, however it ends::

        with open_source("video.mp4") as frames:
            for frame in frames:
                ...

    Iterating to the end closes it too; ``close()`` is idempotent.
    """

    def __init__(self, frames: Iterator[Frame]):
        self._frames = frames

    def __iter__(self) -> FrameSource:
        return self

    def __next__(self) -> Frame:
        return next(self._frames)

    def close(self) -> None:
        close = getattr(self._frames, "close", None)  # a generator runs its ``finally`` blocks
        if close is not None:
            close()

    def __enter__(self) -> FrameSource:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
