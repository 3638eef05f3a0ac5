"""Annotated frames for ``--save-video`` / ``--show`` (OpenCV, vision extra):
skeleton, gaze direction, the three scores and the fused one, engagement
state and the last gesture per person, and the latest events."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ..body25 import Joint, present
from ..extras import require
from ..observations import Frame, OutputError

__all__ = ["draw_frame", "FrameWriter", "check_video_outputs"]

_BONES = [
    (Joint.NOSE, Joint.NECK),
    (Joint.NECK, Joint.R_SHOULDER),
    (Joint.R_SHOULDER, Joint.R_ELBOW),
    (Joint.R_ELBOW, Joint.R_WRIST),
    (Joint.NECK, Joint.L_SHOULDER),
    (Joint.L_SHOULDER, Joint.L_ELBOW),
    (Joint.L_ELBOW, Joint.L_WRIST),
    (Joint.NECK, Joint.MID_HIP),
    (Joint.MID_HIP, Joint.R_HIP),
    (Joint.R_HIP, Joint.R_KNEE),
    (Joint.R_KNEE, Joint.R_ANKLE),
    (Joint.MID_HIP, Joint.L_HIP),
    (Joint.L_HIP, Joint.L_KNEE),
    (Joint.L_KNEE, Joint.L_ANKLE),
    (Joint.NOSE, Joint.R_EYE),
    (Joint.NOSE, Joint.L_EYE),
    (Joint.R_EYE, Joint.R_EAR),
    (Joint.L_EYE, Joint.L_EAR),
]


def _cv2():
    (cv2,) = require("vision", "cv2", what="--save-video / --show")
    return cv2


def has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or os.name == "nt")


def check_video_outputs(save_video: Path | None, show: bool) -> None:
    """Fail before the first frame: OpenCV missing, no display for ``show``,
    ``save_video`` in a folder that does not exist."""
    if save_video is None and not show:
        return
    _cv2()
    if show and not has_display():
        raise ValueError(
            "--show needs a display (neither DISPLAY nor WAYLAND_DISPLAY is set); "
            "write the annotated frames with --save-video FILE.mp4 instead"
        )
    if save_video is not None:
        folder = Path(save_video).resolve().parent
        if not folder.is_dir():
            raise ValueError(f"--save-video {save_video}: the folder {folder} does not exist")
        if not os.access(folder, os.W_OK):
            raise ValueError(f"--save-video {save_video}: the folder {folder} is not writable")


def _fmt(x: float) -> str:
    return "  - " if not math.isfinite(x) else f"{x:4.2f}"


def draw_frame(frame: Frame, system, recent_events: list[dict]) -> np.ndarray:
    cv2 = _cv2()
    w, h = frame.image_size
    img = frame.image.copy() if frame.image is not None else np.zeros((h, w, 3), np.uint8)
    K = np.array(
        [[(w / 2) / math.tan(math.radians(30)), 0, w / 2], [0, (w / 2) / math.tan(math.radians(30)), h / 2], [0, 0, 1]]
    )
    for pid, st in sorted(system.people.items()):
        if st.last_t != frame.t_s or st.joints is None:
            continue
        j = st.joints
        ok = present(j)
        colour = (0, 200, 0) if st.engaged or system.config.gate == "open" else (0, 160, 255)
        for a, b in _BONES:
            if ok[a] and ok[b]:
                cv2.line(img, (int(j[a, 0]), int(j[a, 1])), (int(j[b, 0]), int(j[b, 1])), colour, 2)
        anchor = j[Joint.NECK] if ok[Joint.NECK] else j[ok][0] if ok.any() else np.array([10, 20])
        r = st.intent
        lines = [f"id {pid} {st.state.value}"]
        if r is not None:
            lines.append(f"gaze {_fmt(r.gaze)} head {_fmt(r.head)} post {_fmt(r.posture)} fused {_fmt(r.fused)}")
        if st.last_gesture is not None:
            lines.append(f"gesture {st.last_gesture.label}")
        for k, text in enumerate(lines):
            cv2.putText(
                img,
                text,
                (int(anchor[0]) - 80, int(anchor[1]) - 90 + 16 * k),
                cv2.FONT_HERSHEY_SIMPLEX,
                0.45,
                colour,
                1,
            )
    # the gaze of each face: from the eyes' midpoint, 0.3 m along the mean eye direction
    for p in frame.people:
        f = p.face
        if f is None or f.gaze_left is None:
            continue
        g = (np.asarray(f.gaze_left) + np.asarray(f.gaze_right)) / 2
        a, b = f.head_position_m, f.head_position_m + 0.3 * g
        if a[2] > 0 and b[2] > 0:
            pa, pb = (K @ a)[:2] / a[2], (K @ b)[:2] / b[2]
            cv2.arrowedLine(img, tuple(int(v) for v in pa), tuple(int(v) for v in pb), (255, 0, 255), 2)
    for k, e in enumerate(recent_events[-4:]):
        text = (
            e["type"]
            + " "
            + " ".join(f"{key}={e[key]}" for key in ("person", "label", "action", "intent") if e.get(key) is not None)
        )
        cv2.putText(img, text, (8, h - 10 - 16 * k), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1)
    cv2.putText(
        img,
        f"t {frame.t_s:6.2f} s  robot {system.behaviour.state}",
        (8, 18),
        cv2.FONT_HERSHEY_SIMPLEX,
        0.5,
        (255, 255, 255),
        1,
    )
    return img


class FrameWriter:
    def __init__(self, path: Path | None, show: bool, size: tuple[int, int], fps: float):
        cv2 = _cv2()
        self.writer = None
        self.path = Path(path) if path is not None else None
        self.frames = 0  # frames written
        if path is not None:
            self.writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, tuple(int(v) for v in size))
            if not self.writer.isOpened():
                raise ValueError(f"{path}: OpenCV cannot write this video")
        self.show = show
        self.size = tuple(int(v) for v in size)

    def write(self, img: np.ndarray) -> None:
        cv2 = _cv2()
        if img.shape[1] != self.size[0] or img.shape[0] != self.size[1]:
            img = cv2.resize(img, self.size)
        if self.writer is not None:
            self.writer.write(img)
        if self.show:
            cv2.imshow("hri-intent", img)
            cv2.waitKey(1)
        self.frames += 1

    def close(self) -> None:
        """Finish the video; an OutputError when the file cannot be read back (OpenCV's writer reports no
        write error: a full disk leaves a file without its index)."""
        if self.writer is not None:
            self.writer.release()
            self.writer = None
            self._check_readable()
        if self.show:
            self.show = False
            _cv2().destroyAllWindows()

    def _check_readable(self) -> None:
        cv2 = _cv2()
        cap = cv2.VideoCapture(str(self.path))
        try:
            n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) if cap.isOpened() else 0
        finally:
            cap.release()
        if self.frames and n <= 0:
            size = self.path.stat().st_size if self.path.exists() else 0
            raise OutputError(
                f"--save-video {self.path}: the video could not be finished ({self.frames} frames written, "
                f"the file of {size} bytes is unreadable: is the disk full?)"
            )
