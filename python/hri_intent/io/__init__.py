"""Readers: thesis CSV recordings, OpenPose JSON folders, OpenFace CSVs, the
bundled feature tables, and :func:`open_source`, which turns any source spec
into :class:`~hri_intent.observations.Frame` objects (camera, video and
image sources go through :mod:`hri_intent.vision`)."""

from __future__ import annotations

from .openface import OpenFaceRow, read_openface_csv
from .openpose import OpenPoseFrame, read_openpose_folder
from .recordings import THESIS_FPS, Recording, read_thesis_recording
from .sources import open_source, openpose_frames, thesis_csv_frames

__all__ = [
    "OpenFaceRow",
    "read_openface_csv",
    "OpenPoseFrame",
    "read_openpose_folder",
    "THESIS_FPS",
    "Recording",
    "read_thesis_recording",
    "open_source",
    "openpose_frames",
    "thesis_csv_frames",
]
