"""Annotated frames for ``--save-video`` / ``--show`` (OpenCV, vision extra).

Per person, in a colour of its own (by id): the skeleton, the face box, the
gaze ray (the eyes' direction, else the head's, else the head joints'), and a
label with the id, the engagement state, the last gesture and the three
scores and the fused one as bars, or why a score is missing ("no face
found", "face too small", "back turned", "no hips seen"...). Above: the
source time and the robot's state; below: the events of the last
``LOG_WINDOW_S`` seconds. Every label has a dark backing and stays inside
the frame; the text scales with the frame's height."""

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


LOG_WINDOW_S = 4.0  # the event log shows the events of the last seconds of source time
LOG_LINES = 4
FACE_SIZE_M = 0.18  # a face's height, for its box from the head position
GAZE_RAY_M = 0.25  # the gaze ray's length in the scene (m): 10 degrees off the camera axis shows as half a face
BASE_HEIGHT = 480  # the frame height the sizes below are for; they scale with the height
FONT_SCALE, PAD = 0.5, 3
# per-person colours (BGR, bright on the dark backing), chosen by id
PALETTE = [
    (255, 170, 60),
    (60, 190, 255),
    (120, 230, 80),
    (230, 110, 230),
    (60, 230, 240),
    (250, 230, 120),
    (110, 120, 255),
    (190, 190, 190),
]
STATE_COLOURS = {
    "engaged": (90, 220, 90),
    "engaging": (60, 220, 240),
    "disengaging": (40, 150, 255),
    "disengaged": (170, 170, 170),
    "unknown": (170, 170, 170),
}
_WHITE, _GREY = (255, 255, 255), (170, 170, 170)
_HEAD = (Joint.NOSE, Joint.R_EYE, Joint.L_EYE, Joint.R_EAR, Joint.L_EAR)


def person_colour(pid: int) -> tuple[int, int, int]:
    return PALETTE[pid % len(PALETTE)]


class _Style:
    """Font and line sizes for one frame height: readable at 640x480 and at 1080p alike."""

    def __init__(self, cv2, h: int):
        k = (h / BASE_HEIGHT) ** 0.75  # a 1080p frame is shown larger than a 480p one: its text grows less
        self.font, self.scale = cv2.FONT_HERSHEY_SIMPLEX, FONT_SCALE * k
        self.thick = max(1, round(k))
        self.line = max(1, round(2 * k))
        # anti-aliased text costs four times as much from a stroke of 2 px on; at that size it needs it less
        self.text_line = cv2.LINE_AA if self.thick == 1 else cv2.LINE_8
        (_, th), base = cv2.getTextSize("Ag", self.font, self.scale, self.thick)
        self.pad = max(2, round(PAD * k))
        self.row = th + base + 2 * self.pad  # one text line's height, backing included
        self.ascent = th
        self.char_w = cv2.getTextSize("0", self.font, self.scale, self.thick)[0][0]

        self._widths: dict[str, int] = {}

    def width(self, cv2, text: str) -> int:
        """The text's box width (px, backing included); the labels repeat from frame to frame, so remembered."""
        w = self._widths.get(text)
        if w is None:
            if len(self._widths) > 4096:  # changing texts (times, event lines) do not pile up
                self._widths.clear()
            w = self._widths[text] = cv2.getTextSize(text, self.font, self.scale, self.thick)[0][0] + 2 * self.pad
        return w


_styles: dict[int, _Style] = {}


def _style(cv2, h: int) -> _Style:
    st = _styles.get(h)
    if st is None:
        st = _styles[h] = _Style(cv2, h)
    return st


def _darken(img: np.ndarray, x0: int, y0: int, x1: int, y1: int) -> None:
    """The backing: the box at a quarter of its brightness (the scene stays visible)."""
    roi = img[max(y0, 0) : y1, max(x0, 0) : x1]
    np.right_shift(roi, 2, out=roi)


def _clamp(x: int, y: int, bw: int, bh: int, w: int, h: int) -> tuple[int, int]:
    return max(0, min(x, w - bw)), max(0, min(y, h - bh))


def _overlaps(boxes: np.ndarray, taken: np.ndarray) -> np.ndarray:
    """Per box (n, 4: x0, y0, x1, y1) its area overlapping the boxes ``taken`` (m, 4), summed."""
    dx = np.minimum(boxes[:, None, 2], taken[None, :, 2]) - np.maximum(boxes[:, None, 0], taken[None, :, 0])
    dy = np.minimum(boxes[:, None, 3], taken[None, :, 3]) - np.maximum(boxes[:, None, 1], taken[None, :, 1])
    return (np.clip(dx, 0, None) * np.clip(dy, 0, None)).sum(axis=1)


def _fit(cv2, sty: _Style, text: str, width: int) -> str:
    """``text`` cut to ``width`` px (backing included), ".." marking the cut."""
    if sty.width(cv2, text) <= width:
        return text
    n = max(0, (width - 2 * sty.pad) // max(sty.char_w, 1) - 2)
    while n > 0 and sty.width(cv2, text[:n] + "..") > width:
        n -= 1
    return text[:n] + ".."


class _Canvas:
    """Draws labels on the dark backing and records their boxes (x0, y0, x1, y1)."""

    def __init__(self, cv2, img: np.ndarray, texts: list | None):
        self.cv2, self.img, self.texts = cv2, img, texts
        self.h, self.w = img.shape[:2]
        self.sty = _style(cv2, self.h)

    def text(self, text: str, x: int, y: int, colour, backing: bool = True) -> tuple[int, int, int, int]:
        """``text`` with its box's top left at (x, y), moved inside the frame."""
        sty, cv2 = self.sty, self.cv2
        text = _fit(cv2, sty, text, self.w)
        bw = sty.width(cv2, text)
        x, y = _clamp(x, y, bw, sty.row, self.w, self.h)
        box = (x, y, x + bw, y + sty.row)
        if backing:
            _darken(self.img, *box)
        cv2.putText(
            self.img,
            text,
            (x + sty.pad, y + sty.pad + sty.ascent),
            sty.font,
            sty.scale,
            colour,
            sty.thick,
            sty.text_line,
        )
        if self.texts is not None:
            self.texts.append((text, box))
        return box


def _project(K: np.ndarray, p: np.ndarray) -> tuple[int, int] | None:
    if not p[2] > 1e-3:
        return None
    q = K @ p
    return int(q[0] / q[2]), int(q[1] / q[2])


_K_cache: dict = {}


def _intrinsics(system, size: tuple[int, int]) -> np.ndarray:
    """The front end's camera matrix: the calibration file's, or the one the field of view gives."""
    from ..vision.calibration import camera_matrix, load_camera_calib

    v = system.config.vision
    key = (v.camera_calib, v.fov_deg, tuple(size))
    K = _K_cache.get(key)
    if K is None:
        K = _K_cache[key] = load_camera_calib(v.camera_calib) if v.camera_calib else camera_matrix(size, v.fov_deg)
    return K


def _head_span_px(j: np.ndarray, ok: np.ndarray) -> float | None:
    """A face's size in px from its head joints: the ears apart, or the eyes apart (about 0.45 of the face)."""
    if ok[Joint.R_EAR] and ok[Joint.L_EAR]:
        return float(np.hypot(*(j[Joint.R_EAR, :2] - j[Joint.L_EAR, :2])))
    if ok[Joint.R_EYE] and ok[Joint.L_EYE]:
        return float(np.hypot(*(j[Joint.R_EYE, :2] - j[Joint.L_EYE, :2]))) / 0.45
    return None


def face_missing_reason(frame: Frame, joints: np.ndarray | None, face_min_size_px: float) -> str:
    """Why a person has no face in ``frame``: what the frame's skeleton says."""
    if not frame.face_channel:
        return "source: no faces"
    if joints is None:
        return "no face"
    ok = present(joints)
    if not ok[list(_HEAD)].any():
        return "no head seen"
    if not ok[Joint.NOSE] and not (ok[Joint.R_EYE] and ok[Joint.L_EYE]):
        return "back turned"
    span = _head_span_px(joints, ok)
    if span is not None and span < face_min_size_px:
        return "face too small"
    return "no face found"


def modality_reasons(frame: Frame, st, face_min_size_px: float) -> dict[str, str]:
    """Per missing score (gaze, head, posture) why it is missing."""
    r = st.intent
    measured = r.measured if r is not None else frozenset()
    out: dict[str, str] = {}
    face_reason = None if st.face is not None else face_missing_reason(frame, st.joints, face_min_size_px)
    if "gaze" not in measured:
        if face_reason is not None:
            out["gaze"] = face_reason
        elif st.face.gaze_left is None:
            # the camera front end measures only open eyes of vision.eye_min_width_px
            out["gaze"] = "eyes small or shut" if frame.eyes_checked else "eyes not measured"
        else:
            out["gaze"] = "eyes too far"
    if "head" not in measured:
        out["head"] = face_reason or "not measured"
    if "posture" not in measured:
        # the posture score is the shoulders' width over the torso's length
        ok = present(st.joints) if st.joints is not None else None
        if ok is None or not ok.any():
            out["posture"] = "no body"
        elif not (ok[Joint.R_SHOULDER] and ok[Joint.L_SHOULDER]):
            out["posture"] = "no shoulders seen"
        elif not (ok[Joint.MID_HIP] or (ok[Joint.R_HIP] and ok[Joint.L_HIP])):
            out["posture"] = "no hips seen"
        else:
            out["posture"] = "not measured"
    return out


def _head_centre(st) -> np.ndarray | None:
    """The face's centre in the image from the head joints: the nose, else the eyes' or ears' midpoint."""
    if st.joints is None:
        return None
    j, ok = st.joints, present(st.joints)
    if ok[Joint.NOSE]:
        return j[Joint.NOSE, :2]
    for a, b in ((Joint.R_EYE, Joint.L_EYE), (Joint.R_EAR, Joint.L_EAR)):
        if ok[a] and ok[b]:
            return (j[a, :2] + j[b, :2]) / 2
    return None


def _face_box(K, st) -> tuple[int, int, int, int] | None:
    """The face's box: sized from the face observation's depth, centred on the head joints (the
    head position is the face model's origin, not the face's centre); else around the head joints."""
    c = _head_centre(st)
    if st.face is not None:
        p = np.asarray(st.face.head_position_m, float)
        c = c if c is not None else _project(K, p)
        if c is not None and p[2] > 1e-3:
            half = int(K[0, 0] * FACE_SIZE_M / 2 / p[2])
            return int(c[0]) - half, int(c[1]) - half, int(c[0]) + half, int(c[1]) + half
    if c is None:
        return None
    j, ok = st.joints, present(st.joints)
    span = _head_span_px(j, ok)
    if span is None and ok[Joint.NECK] and ok[Joint.NOSE]:
        span = 0.8 * float(np.hypot(*(j[Joint.NOSE, :2] - j[Joint.NECK, :2])))
    half = 0.6 * (span if span is not None else 20.0)
    return int(c[0] - half), int(c[1] - half), int(c[0] + half), int(c[1] + half)


def _gaze_ray(cv2, img, K, st, colour, sty: _Style) -> None:
    """Where the person looks: the eyes' mean direction from the head, else the head's forward
    direction (thinner); without a face, the ears-to-nose direction of the head joints (thinnest)."""
    f = st.face
    if f is not None:
        a = np.asarray(f.head_position_m, float)
        eyes = f.gaze_left is not None and f.gaze_right is not None
        d = (np.asarray(f.gaze_left) + np.asarray(f.gaze_right)) / 2 if eyes else -np.asarray(f.head_rotation)[:, 2]
        n = float(np.linalg.norm(d))
        c = _head_centre(st)
        pa = (int(c[0]), int(c[1])) if c is not None else _project(K, a)
        if n > 0 and pa is not None and a[2] > 1e-3:
            # the direction's image-plane part at the head's depth: a person looking into the
            # camera gets a short ray, one looking aside a long one
            scale = K[0, 0] * GAZE_RAY_M / n / a[2]
            pb = (int(pa[0] + scale * d[0]), int(pa[1] + scale * d[1]))
            cv2.circle(img, pa, sty.line + 2, colour, -1, cv2.LINE_AA)
            cv2.arrowedLine(img, pa, pb, colour, sty.line + (1 if eyes else 0), cv2.LINE_AA, tipLength=0.2)
        return
    if st.joints is None:
        return
    j, ok = st.joints, present(st.joints)
    back = [k for k in (Joint.R_EAR, Joint.L_EAR) if ok[k]] or [k for k in (Joint.R_EYE, Joint.L_EYE) if ok[k]]
    if not ok[Joint.NOSE] or len(back) < 2:
        return
    a = j[back, :2].mean(axis=0)
    nose = j[Joint.NOSE, :2]
    b = nose + 2.0 * (nose - a)
    cv2.arrowedLine(
        img, (int(a[0]), int(a[1])), (int(b[0]), int(b[1])), colour, max(1, sty.line - 1), cv2.LINE_AA, tipLength=0.3
    )


_SCORES = (("gaze", "gaze"), ("head", "head"), ("posture", "post"), ("fused", "fused"))


def _panel(cv2, cv: _Canvas, frame: Frame, system, pid: int, st, colour, anchor, taken: list) -> None:
    """The person's label: id and engagement state, the last gesture, the three scores and the fused one
    as bars (or why a score is missing); beside the face box, inside the frame, off the other labels."""
    sty = cv.sty
    reasons = modality_reasons(frame, st, system.config.vision.face_min_size_px)
    r = st.intent
    header = f"id {pid} {st.state.value}"
    gesture = f"gesture {st.last_gesture.label}" if st.last_gesture is not None else None
    label_w = sty.width(cv2, "fused ")
    bar_w = 5 * sty.char_w
    value_w = sty.width(cv2, "0.00")
    rows_w = max([label_w + bar_w + value_w] + [label_w + sty.width(cv2, t) for t in reasons.values()])
    pw = max(rows_w, sty.width(cv2, header), sty.width(cv2, gesture) if gesture else 0)
    pw = min(pw, cv.w)
    n = 1 + (gesture is not None) + len(_SCORES)
    ph = n * sty.row
    x0, y0, x1, y1 = anchor
    gap = sty.pad * 2
    sides = [x1 + gap, x0 - gap - pw, (x0 + x1 - pw) // 2]  # right of the face, left of it, over it
    candidates = [(sides[0], y0 - sty.row), (sides[1], y0 - sty.row), (sides[2], y0 - gap - ph), (sides[2], y1 + gap)]
    # then beside the face a few rows higher or lower, and just below or above each label already placed
    candidates += [(x, y0 - sty.row + k * sty.row) for k in (-4, -2, 2, 4) for x in sides[:2]]
    candidates += [(x, y) for t in taken for x in sides[:2] for y in (t[3] + 1, t[1] - ph - 1)]
    xy = np.array(candidates)
    xy[:, 0] = np.clip(xy[:, 0], 0, max(cv.w - pw, 0))
    xy[:, 1] = np.clip(xy[:, 1], 0, max(cv.h - ph, 0))
    boxes = np.hstack([xy, xy + (pw, ph)])
    # the first candidate (in the order above) with the least overlap; the own face counts less than labels
    # overlapping labels cost their area, the own face a quarter of it, and the distance from the face
    # a row's height per pixel beyond touching it (a label far from its person is hard to read too);
    # of equal costs the first candidate wins
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    near = np.hypot(np.clip(cx, boxes[:, 0], boxes[:, 2]) - cx, np.clip(cy, boxes[:, 1], boxes[:, 3]) - cy)
    near = np.maximum(near - max(x1 - x0, y1 - y0) / 2 - 2 * gap, 0)
    cost = _overlaps(boxes, np.array(taken)) + _overlaps(boxes, np.array([anchor])) // 4 + near * sty.row
    k = int(np.argmin(cost))
    box = tuple(int(v) for v in boxes[k])
    taken.append(box)
    _darken(cv.img, *box)
    if near[k] > max(x1 - x0, y1 - y0):  # away from its face: a line to it
        px, py = int(np.clip(cx, box[0], box[2] - 1)), int(np.clip(cy, box[1], box[3] - 1))
        cv2.line(cv.img, (px, py), (int(cx), int(cy)), colour, 1)
    px, py = box[0], box[1]
    cv2.rectangle(cv.img, (box[0], box[1]), (box[2] - 1, box[3] - 1), colour, 1)
    cv.text(header, px, py, STATE_COLOURS.get(st.state.value, _WHITE), backing=False)
    y = py + sty.row
    if gesture:
        cv.text(gesture, px, y, colour, backing=False)
        y += sty.row
    for key, name in _SCORES:
        cv.text(name, px, y, _GREY, backing=False)
        v = getattr(r, key) if r is not None else float("nan")
        if key in reasons or not math.isfinite(v):
            cv.text(reasons.get(key, "no scores"), px + label_w, y, _GREY, backing=False)
        else:
            bx, by = px + label_w + sty.pad, y + sty.pad
            fill = STATE_COLOURS["engaged"] if key == "fused" and r.potential_intent else colour
            cv2.rectangle(cv.img, (bx, by), (bx + bar_w, y + sty.row - sty.pad), (80, 80, 80), -1)
            cv2.rectangle(cv.img, (bx, by), (bx + int(bar_w * min(max(v, 0.0), 1.0)), y + sty.row - sty.pad), fill, -1)
            cv.text(f"{v:4.2f}", px + label_w + bar_w + sty.pad, y, _WHITE, backing=False)
        y += sty.row


def _event_text(d) -> str:
    return f"{d['t']:6.2f}s {d['type']} " + " ".join(
        f"{k}={d[k]}" for k in ("person", "label", "action", "intent") if d.get(k) is not None
    )


def recent_log(recent_events: list, t_s: float, window_s: float = LOG_WINDOW_S) -> list[str]:
    """The event log's lines, oldest first: the last LOG_LINES events of the last ``window_s`` seconds."""
    out = []
    for e in recent_events:
        d = e.to_dict() if hasattr(e, "to_dict") else e
        if t_s - float(d["t"]) <= window_s:
            out.append(_event_text(d))
    return out[-LOG_LINES:]


def draw_frame(frame: Frame, system, recent_events: list, texts: list | None = None) -> np.ndarray:
    """The frame annotated: per person (a colour per id) the skeleton, the face box, the gaze ray and a
    label with the engagement state and the scores; the robot's state; the events of the last
    LOG_WINDOW_S seconds. ``texts``, when given, receives (text, (x0, y0, x1, y1)) for every label."""
    cv2 = _cv2()
    w, h = frame.image_size
    img = frame.image.copy() if frame.image is not None else np.zeros((h, w, 3), np.uint8)
    cv = _Canvas(cv2, img, texts)
    sty = cv.sty
    K = _intrinsics(system, (w, h))
    top = cv.text(f"t {frame.t_s:6.2f} s   robot: {system.behaviour.state}", 0, 0, _WHITE)
    log = recent_log(recent_events, frame.t_s)
    log_box = (0, h - len(log) * sty.row, min(w, max((sty.width(cv2, t) for t in log), default=0)), h)
    taken: list = [top, log_box] if log else [top]
    people = [(pid, st) for pid, st in sorted(system.people.items()) if st.last_t == frame.t_s]
    boxes = {}
    for pid, st in people:
        colour = person_colour(pid)
        if st.joints is not None:
            pts, ok = st.joints[:, :2].astype(int).tolist(), present(st.joints).tolist()
            for a, b in _BONES:
                if ok[a] and ok[b]:
                    cv2.line(img, pts[a], pts[b], colour, sty.line)
        box = _face_box(K, st)
        if box is not None:
            cv2.rectangle(img, box[:2], box[2:], colour, sty.line, cv2.LINE_8)
            boxes[pid] = box
        _gaze_ray(cv2, img, K, st, colour, sty)
    taken += list(boxes.values())
    for pid, st in people:
        anchor = boxes.get(pid)
        if anchor is None:  # neither face nor head joints: beside the skeleton's first joint
            ok = present(st.joints) if st.joints is not None else np.zeros(25, bool)
            p = st.joints[ok][0, :2] if ok.any() else np.array([w / 2, h / 2])
            anchor = (int(p[0]), int(p[1]), int(p[0]) + 1, int(p[1]) + 1)
        _panel(cv2, cv, frame, system, pid, st, person_colour(pid), anchor, taken)
    for k, line in enumerate(log):
        cv.text(line, 0, h - (len(log) - k) * sty.row, _WHITE)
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
