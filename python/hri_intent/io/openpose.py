"""OpenPose ``--write_json`` folders.

OpenPose writes one JSON file per frame with ``people[]``, each with
``pose_keypoints_2d`` = 25 x (x, y, confidence) for BODY_25, and no identity
across frames (``person_id`` is -1): :mod:`hri_intent.live.tracker` gives
people their ids.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..body25 import sanitize_joints
from ..observations import RecordingError

__all__ = ["OpenPoseFrame", "read_openpose_file", "read_openpose_folder", "openpose_files", "MAX_OPENPOSE_FILE_BYTES"]

# One frame's file: BODY_25 with face and hands for 100 people is about 0.5 MB; a bigger file is not a frame
# (and is not read into memory).
MAX_OPENPOSE_FILE_BYTES = 16 * 1024 * 1024


@dataclass(frozen=True)
class OpenPoseFrame:
    index: int
    t: float  # seconds (index / fps)
    path: str
    people: list[np.ndarray]  # each (25, 3): x_px, y_px, confidence


def _parse(path: Path, data: object) -> list[np.ndarray]:
    if not isinstance(data, dict) or not isinstance(data.get("people"), list):
        raise RecordingError(f"{path}: not an OpenPose frame (no 'people' list)")
    people = []
    for k, person in enumerate(data["people"]):
        kp = person.get("pose_keypoints_2d") if isinstance(person, dict) else None
        if not isinstance(kp, list) or len(kp) != 75:
            raise RecordingError(
                f"{path}: person {k}: pose_keypoints_2d must hold 75 numbers (BODY_25), got "
                f"{len(kp) if isinstance(kp, list) else type(kp).__name__}"
            )
        try:
            a = np.asarray(kp, dtype=np.float64).reshape(25, 3)
        except (TypeError, ValueError, OverflowError):
            raise RecordingError(f"{path}: person {k}: pose_keypoints_2d holds non-numbers") from None
        people.append(sanitize_joints(a))
    return people


def read_openpose_file(path: str | Path) -> list[np.ndarray]:
    """The people of one OpenPose frame file, each (25, 3) with untrustworthy joints missing
    (:func:`~hri_intent.body25.sanitize_joints`). Raises RecordingError naming the file for anything that
    keeps it from being read: missing or unreadable, over ``MAX_OPENPOSE_FILE_BYTES`` (16 MB), not UTF-8,
    not JSON (truncated, nested too deeply for the parser, a number too long to convert), or not an
    OpenPose frame."""
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_OPENPOSE_FILE_BYTES:
            raise RecordingError(f"{p}: {size} bytes, more than an OpenPose frame's limit of {MAX_OPENPOSE_FILE_BYTES}")
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise RecordingError(f"{p}: cannot read: {e.strerror or e}") from None
    except UnicodeDecodeError as e:
        raise RecordingError(f"{p}: not valid JSON: {e}") from None
    try:
        data = json.loads(text)
    except RecursionError:
        raise RecordingError(f"{p}: not valid JSON: nested too deeply") from None
    except json.JSONDecodeError as e:
        raise RecordingError(f"{p}: not valid JSON: {e}") from None
    except ValueError:  # Python's int-string limit (4300 digits)
        raise RecordingError(f"{p}: not valid JSON: a number too long to convert") from None
    return _parse(p, data)


def openpose_files(folder: str | Path) -> list[Path]:
    """The ``*.json`` frame files of an OpenPose folder in name order (frame i is the i-th); RecordingError
    when the folder is missing or holds none."""
    root = Path(folder)
    if not root.is_dir():
        raise RecordingError(f"OpenPose folder not found: {root}")
    files = sorted(root.glob("*.json"))
    if not files:
        raise RecordingError(f"{root}: no OpenPose *.json files")
    return files


def read_openpose_folder(
    folder: str | Path, fps: float = 10.0, on_error: str = "raise"
) -> tuple[list[OpenPoseFrame], list[str]]:
    """All ``*.json`` frames of a folder in name order (:func:`read_openpose_file` each).

    ``on_error="skip"`` skips every file that cannot be read (see :func:`read_openpose_file`) and returns
    their messages; ``"raise"`` raises its RecordingError. Time is ``frame index / fps`` (OpenPose writes no
    timestamps).
    """
    files = openpose_files(folder)
    if not (fps > 0):
        raise RecordingError("fps must be > 0")
    frames, errors = [], []
    for i, f in enumerate(files):
        try:
            frames.append(OpenPoseFrame(i, i / fps, str(f), read_openpose_file(f)))
        except RecordingError as e:
            if on_error != "skip":
                raise
            errors.append(str(e))
    return frames, errors
