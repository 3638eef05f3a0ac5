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

from ..observations import RecordingError

__all__ = ["OpenPoseFrame", "read_openpose_folder"]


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
        except (TypeError, ValueError):
            raise RecordingError(f"{path}: person {k}: pose_keypoints_2d holds non-numbers") from None
        a[~np.isfinite(a).all(axis=1)] = 0.0  # a non-finite joint counts as missing
        people.append(a)
    return people


def read_openpose_folder(
    folder: str | Path, fps: float = 10.0, on_error: str = "raise"
) -> tuple[list[OpenPoseFrame], list[str]]:
    """All ``*.json`` frames of a folder in name order.

    ``on_error="skip"`` skips unreadable files (truncated, garbled, wrong
    schema) and returns their messages; ``"raise"`` raises RecordingError.
    Time is ``frame index / fps`` (OpenPose writes no timestamps).
    """
    root = Path(folder)
    if not root.is_dir():
        raise RecordingError(f"OpenPose folder not found: {root}")
    if not (fps > 0):
        raise RecordingError("fps must be > 0")
    files = sorted(root.glob("*.json"))
    if not files:
        raise RecordingError(f"{root}: no OpenPose *.json files")
    frames, errors = [], []
    for i, f in enumerate(files):
        try:
            try:
                data = json.loads(f.read_text(encoding="utf-8"))
            except (json.JSONDecodeError, UnicodeDecodeError) as e:
                raise RecordingError(f"{f}: not valid JSON: {e}") from None
            frames.append(OpenPoseFrame(i, i / fps, str(f), _parse(f, data)))
        except RecordingError as e:
            if on_error != "skip":
                raise
            errors.append(str(e))
    return frames, errors
