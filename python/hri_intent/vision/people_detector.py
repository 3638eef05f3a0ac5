"""People found by their bodies, for the camera front end (faces are found by
MediaPipe's face detector on the whole frame; this finds the people it misses:
small, in profile, turned away).

The detector is OpenCV's HOG people detector (Dalal and Triggs' histogram of
oriented gradients with a linear SVM; its weights are part of OpenCV, so
nothing is downloaded): upright people at least 128 px tall in the image it
looks at, which is the frame scaled to ``width_px`` (512) wide, so at least a
third of the frame's height (a standing adult up to about 5 m away with a
60 degree lens). It costs about 30 ms of CPU per 640x480 frame (image pyramid
steps of 1.1; 1.05 costs 95 ms and found no more people on the development
footage), so the front end runs it every few frames on a thread of its own
and follows each body between detections by its pose skeleton
(:class:`BodySlots`). Measured on the development footage, against
MediaPipe's selfie segmentation (5 ms, but one mask for people who touch): see
the README, "The live detector on real footage".

:class:`FaceTilesDetector` finds more people the same way, by their faces:
the full-range face detector on overlapping tiles of the frame (it scales its
input to a 192 px square, so on a whole 640x480 frame a face reaches it at
0.30 of its size, on a tile at 0.5 or more), each face giving the box its
body would have; those boxes only take the body slots the people detector
leaves free, and keep one only if the skeleton found there is that face's
body, its head on the face and its limbs in scale (:meth:`BodySlots.add_detections`).

Boxes are (x0, y0, x1, y1) in pixels of the frame, x right, y down.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..body25 import HEAD_JOINTS, Joint, present
from .geometry import same_body

__all__ = [
    "HogPeopleDetector",
    "FaceTilesDetector",
    "face_tiles",
    "body_box_of_face",
    "fits_face",
    "BodySlots",
    "suppress_overlaps",
    "overlap_of_smaller",
    "skeleton_box",
    "pose_crop",
    "same_person",
]

Box = tuple[float, float, float, float]


def _area(b: Box) -> float:
    return max(0.0, b[2] - b[0]) * max(0.0, b[3] - b[1])


def _intersection(a: Box, b: Box) -> float:
    return _area((max(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3])))


def overlap_of_smaller(a: Box, b: Box) -> float:
    """Intersection area over the smaller box's area (0..1): 1 when one box holds the other."""
    inter = _intersection(a, b)
    if inter <= 0:
        return 0.0
    small = min(_area(a), _area(b))
    return inter / small if small > 0 else 0.0


def suppress_overlaps(boxes: list[tuple[Box, float]], max_overlap: float = 0.6) -> list[tuple[Box, float]]:
    """Greedy non-maximum suppression: best score first, a box dropped when more
    than ``max_overlap`` of the smaller of it and a kept box is shared (the HOG
    detector reports one person at several nested scales)."""
    kept: list[tuple[Box, float]] = []
    for box, score in sorted(boxes, key=lambda bs: -bs[1]):
        if all(overlap_of_smaller(box, k) <= max_overlap for k, _ in kept):
            kept.append((box, score))
    return kept


def skeleton_box(joints: np.ndarray, image_size: tuple[int, int]) -> Box | None:
    """The box around a BODY_25 skeleton's present joints (px), grown by a
    quarter of its size each way and by half its width above (the top of the
    head lies above the eyes and ears); None with fewer than 3 joints."""
    j = np.asarray(joints, float)
    pts = j[present(j, min_confidence=0.0) & present(j), :2]
    if len(pts) < 3:
        return None
    x0, y0 = pts.min(axis=0)
    x1, y1 = pts.max(axis=0)
    w, h = max(x1 - x0, 1.0), max(y1 - y0, 1.0)
    W, H = image_size
    return (
        float(max(0.0, x0 - 0.25 * w)),
        float(max(0.0, y0 - 0.25 * h - 0.5 * w)),
        float(min(W, x1 + 0.25 * w)),
        float(min(H, y1 + 0.25 * h)),
    )


def pose_crop(box: Box, image_size: tuple[int, int]) -> tuple[int, int, int, int] | None:
    """The integer crop (x0, y0, x1, y1) px the pose model sees for a body box:
    widened to at least 0.6 of its height (the pose model wants room for the
    arms), clipped to the image; None when smaller than 16 px."""
    W, H = image_size
    cx, h = (box[0] + box[2]) / 2, box[3] - box[1]
    half_w = max((box[2] - box[0]) / 2, 0.3 * h)
    x0, x1 = int(max(0, cx - half_w)), int(min(W, cx + half_w))
    y0, y1 = int(max(0, box[1])), int(min(H, box[3]))
    if x1 - x0 < 16 or y1 - y0 < 16:
        return None
    return x0, y0, x1, y1


def _check_bgr(image_bgr) -> None:
    if not (
        isinstance(image_bgr, np.ndarray) and image_bgr.ndim == 3 and image_bgr.shape[2] == 3 and image_bgr.size > 0
    ):
        raise ValueError("expected a BGR image (h, w, 3)")


class HogPeopleDetector:
    """OpenCV's default HOG people detector (upright bodies), boxes in frame pixels."""

    def __init__(self, width_px: int = 512, min_score: float = 0.5, scale_step: float = 1.1, stride_px: int = 8):
        import cv2

        if not (64 <= width_px <= 4096):
            raise ValueError("width_px must be in 64..4096")
        if not (scale_step > 1.0):
            raise ValueError("scale_step must be > 1")
        self.width_px, self.min_score, self.scale_step, self.stride_px = width_px, min_score, scale_step, stride_px
        self._hog = cv2.HOGDescriptor()
        self._hog.setSVMDetector(cv2.HOGDescriptor_getDefaultPeopleDetector())

    def detect(self, image_bgr: np.ndarray) -> list[tuple[Box, float]]:
        """(box px, SVM score) per person, overlaps suppressed, best first."""
        import cv2

        _check_bgr(image_bgr)
        h, w = image_bgr.shape[:2]
        s = min(1.0, self.width_px / w)  # never enlarged: a larger image only finds smaller people, slower
        small = (
            image_bgr
            if s == 1.0
            else cv2.resize(image_bgr, (int(round(w * s)), int(round(h * s))), interpolation=cv2.INTER_AREA)
        )
        if small.shape[0] < 128 or small.shape[1] < 64:  # smaller than the detection window
            return []
        stride = (self.stride_px, self.stride_px)
        rects, weights = self._hog.detectMultiScale(small, winStride=stride, padding=(8, 8), scale=self.scale_step)
        found = [
            ((x / s, y / s, (x + bw) / s, (y + bh) / s), float(c))
            for (x, y, bw, bh), c in zip(np.asarray(rects).reshape(-1, 4), np.ravel(weights))
            if float(c) >= self.min_score
        ]
        return suppress_overlaps(found)


def face_tiles(width: int, height: int, tile_px: int = 360, overlap: float = 0.25) -> list[tuple[int, int, int, int]]:
    """Tiles (x0, y0, x1, y1) px that cover a frame, neighbours sharing ``overlap`` of a tile:
    n = round(side / tile_px) a side, at least 2 and at most 4 (at most 16 detector runs), each
    side / (n - (n - 1) overlap) long: 2 x 2 tiles of 366x274 px on 640x480 (a face reaches the
    detector's 192 px square at 0.52 of its size), 4 x 2 of 394x411 on 1280x720 (0.47), 4 x 3 of
    591x432 on 1920x1080 (0.32; the whole frame: 0.30, 0.15, 0.10)."""

    def spans(n_px: int) -> list[tuple[int, int]]:
        n = min(4, max(2, round(n_px / tile_px)))
        size = n_px / (n - (n - 1) * overlap)
        return [(round(i * size * (1 - overlap)), min(n_px, round(i * size * (1 - overlap) + size))) for i in range(n)]

    return [(x0, y0, x1, y1) for y0, y1 in spans(height) for x0, x1 in spans(width)]


def body_box_of_face(face: Box, image_size: tuple[int, int]) -> Box:
    """The box a person's body has below a face box (MediaPipe's: brows to chin,
    cheek to cheek), as the body detector's boxes: from half a face above it
    to 8 faces below its top (a standing adult is about 7.5 heads tall) and
    3.5 faces wide, clipped to the frame (a seated or close person's is cut)."""
    x0, y0, x1, y1 = face
    w, h = x1 - x0, y1 - y0
    cx = (x0 + x1) / 2
    W, H = image_size
    return (
        float(max(0.0, cx - 1.75 * w)),
        float(max(0.0, y0 - 0.5 * h)),
        float(min(W, cx + 1.75 * w)),
        float(min(H, y0 + 8.0 * h)),
    )


class FaceTilesDetector:
    """People found by their faces on tiles of the frame (:func:`face_tiles`):
    ``graph`` is a MediaPipe face detector (``process(rgb)`` -> detections with
    relative boxes; the front end gives it the full-range model); each face,
    counted once where tiles overlap, gives its body's box (:func:`body_box_of_face`)."""

    def __init__(self, graph, tile_px: int = 360):
        if not (isinstance(tile_px, int) and 64 <= tile_px <= 4096):
            raise ValueError(f"tile_px must be a whole number of pixels in 64..4096, got {tile_px!r}")
        self._graph, self.tile_px = graph, tile_px

    def faces(self, image_bgr: np.ndarray) -> list[tuple[Box, float]]:
        """(face box px, score) per face, best first."""
        _check_bgr(image_bgr)
        rgb = np.ascontiguousarray(image_bgr[..., ::-1])
        h, w = rgb.shape[:2]
        found = []
        for x0, y0, x1, y1 in face_tiles(w, h, self.tile_px):
            tw, th = x1 - x0, y1 - y0
            for d in self._graph.process(np.ascontiguousarray(rgb[y0:y1, x0:x1])).detections or []:
                b = d.location_data.relative_bounding_box
                box = (x0 + b.xmin * tw, y0 + b.ymin * th, x0 + (b.xmin + b.width) * tw, y0 + (b.ymin + b.height) * th)
                found.append((box, float(d.score[0]) if d.score else 0.0))
        return suppress_overlaps(found, max_overlap=0.5)

    def detect(self, image_bgr: np.ndarray) -> list[tuple[Box, float]]:
        """(body box px, face score) per face found, best first."""
        _check_bgr(image_bgr)
        size = (image_bgr.shape[1], image_bgr.shape[0])
        return [(body_box_of_face(box, size), score) for box, score in self.faces(image_bgr)]


@dataclass
class _Slot:
    box: Box  # where to look in the next frame (px)
    graph: int  # the pose graph this body keeps for its life (its tracking state)
    face: Box | None = None  # a body placed below a face: its skeleton must fit this face (fits_face) in every frame
    fresh: bool = True  # no skeleton followed yet (the face is as old as the detection: every frames)


# BODY_25 segments and their longest length in widths of the full-range face
# detector's box, the longest measured on real people (faces 33-104 px; README:
# real footage): nose to neck up to 1.2, shoulders 2.0, upper arm 2.2,
# forearm 2.1, shoulder to wrist 4.0, neck to mid-hip 3.0, hips 1.3, thigh 2.1,
# shin 2.9, hip to ankle 4.6; the limits leave 1.6-2.4 times that (a view only
# shortens a segment); the joint-skipping ones (the sums of their parts' limits)
# hold where the middle joint is missing: a longer segment joins two people (an
# arm on the person in front)
_SEGMENT_MAX_FACE_WIDTHS = {
    (Joint.NOSE, Joint.NECK): 2.5,
    (Joint.R_SHOULDER, Joint.L_SHOULDER): 4.0,
    (Joint.R_SHOULDER, Joint.R_ELBOW): 4.0,
    (Joint.R_ELBOW, Joint.R_WRIST): 3.5,
    (Joint.L_SHOULDER, Joint.L_ELBOW): 4.0,
    (Joint.L_ELBOW, Joint.L_WRIST): 3.5,
    (Joint.R_SHOULDER, Joint.R_WRIST): 7.5,
    (Joint.L_SHOULDER, Joint.L_WRIST): 7.5,
    (Joint.NECK, Joint.MID_HIP): 5.0,
    (Joint.R_HIP, Joint.L_HIP): 3.0,
    (Joint.R_HIP, Joint.R_KNEE): 5.0,
    (Joint.R_KNEE, Joint.R_ANKLE): 5.0,
    (Joint.L_HIP, Joint.L_KNEE): 5.0,
    (Joint.L_KNEE, Joint.L_ANKLE): 5.0,
    (Joint.R_HIP, Joint.R_ANKLE): 10.0,
    (Joint.L_HIP, Joint.L_ANKLE): 10.0,
}


def _head_centre(j: np.ndarray) -> np.ndarray | None:
    """The median of a skeleton's present head joints (px), None without any."""
    head = [j[i, :2] for i in HEAD_JOINTS if present(j, i)]
    return np.median(head, axis=0) if head else None


def fits_face(joints: np.ndarray, face: Box, grow: float = 0.5, head_required: bool = True) -> bool:
    """Is this skeleton the body of this face? The median of its present head
    joints (nose, eyes, ears) falls in the face's box grown by ``grow`` of its
    size each way (without head joints: False, or with ``head_required``
    off only the next check), and none of its segments is longer than a body
    of that face's size can have (``_SEGMENT_MAX_FACE_WIDTHS``)."""
    j = np.asarray(joints, float)
    x0, y0, x1, y1 = face
    fw, fh = x1 - x0, y1 - y0
    if not (fw > 0 and fh > 0):
        return False
    head = _head_centre(j)
    if head is None:
        if head_required:
            return False
    elif not (x0 - grow * fw <= head[0] <= x1 + grow * fw and y0 - grow * fh <= head[1] <= y1 + grow * fh):
        return False
    return all(
        float(np.hypot(*(j[a, :2] - j[b, :2]))) <= most * fw
        for (a, b), most in _SEGMENT_MAX_FACE_WIDTHS.items()
        if present(j, a) and present(j, b)
    )


def _face_on_head(joints: np.ndarray, face: Box) -> Box:
    """The face's box moved to the median of the skeleton's head joints (its size kept; kept
    where it was without head joints)."""
    c = _head_centre(np.asarray(joints, float))
    if c is None:
        return face
    hw, hh = (face[2] - face[0]) / 2, (face[3] - face[1]) / 2
    return (float(c[0] - hw), float(c[1] - hh), float(c[0] + hw), float(c[1] + hh))


class BodySlots:
    """Bodies followed between detections: a detection adds a body unless it
    overlaps one already followed or a person found through a face; each body's
    box follows its skeleton from frame to frame; a body is dropped when its
    pose is lost, when it turns out to be a person found otherwise, or, placed
    below a face, when its skeleton stops fitting that face.

    The detector runs on the frame of every ``every``-th call and its boxes
    are used ``every`` frames later (so a thread may run it meanwhile; the
    results are the same whether it does: the front end calls
    :meth:`add_detections` at fixed frames)."""

    def __init__(self, max_bodies: int, every: int, max_overlap: float = 0.5):
        if not (1 <= every <= 300):
            raise ValueError("every must be in 1..300 frames")
        self.max_bodies, self.every, self.max_overlap = max_bodies, every, max_overlap
        self.slots: list[_Slot] = []
        self._free_graphs: list[int] = []
        self._graphs = 0

    def _graph(self) -> int:
        if self._free_graphs:
            return self._free_graphs.pop(0)
        self._graphs += 1
        return self._graphs - 1

    def add_detections(
        self, detections: list[tuple[Box, float]], others: list[Box], below_faces: Sequence[tuple[Box, Box]] = ()
    ) -> None:
        """New bodies from a detection, none on a body followed already or on a
        person in ``others`` (boxes of the people found through faces in the
        last frame); then the ``max_bodies`` tallest (nearest) of the bodies
        followed and the new ones are followed from here on. ``below_faces``,
        (body box, face box) pairs (weaker evidence: a body placed below a
        face), then take the slots still free, in their order, none on a body
        followed or found; such a body is kept only while its skeleton is
        that face's body (:meth:`update`); it ranks by height as every body."""

        def free(box: Box, new: list[Box]) -> bool:
            taken = [s.box for s in self.slots] + list(others) + new
            return all(overlap_of_smaller(box, o) <= self.max_overlap for o in taken)

        new: list[Box] = []
        for box, _ in detections:
            if free(box, new):
                new.append(box)
        # stable: a followed body wins a tie
        ranked = sorted(
            [*((s.box, s) for s in self.slots), *((b, None) for b in new)], key=lambda bs: -(bs[0][3] - bs[0][1])
        )
        keep = ranked[: self.max_bodies]
        for _, s in ranked[self.max_bodies :]:
            if s is not None:
                self._free_graphs.append(s.graph)
        self._free_graphs.sort()
        self.slots = [s if s is not None else _Slot(b, self._graph()) for b, s in keep]
        for box, face in below_faces:
            if len(self.slots) >= self.max_bodies:
                break
            if free(box, []):
                self.slots.append(_Slot(box, self._graph(), face))

    def clear(self) -> None:
        """Follow nobody (a scene cut: the bodies followed are not in the new scene)."""
        self._free_graphs = sorted(self._free_graphs + [s.graph for s in self.slots])
        self.slots = []

    def update(
        self, skeletons: list[np.ndarray | None], others: list[np.ndarray], image_size: tuple[int, int]
    ) -> list[bool]:
        """After a frame: each slot's skeleton (None = its pose was lost) moves
        its box; a slot on the body of one of ``others`` (people found through a
        face this frame) or of an earlier slot is dropped (no two people on one
        body), and so is a body placed below a face whose skeleton is not that
        face's body (:func:`fits_face`: the pose model took someone else in the
        crop, or joined a limb of the person in front to it), checked in every
        frame with the face moved to the skeleton's head (its size kept: a
        body that comes much nearer is lost and found again at a
        detection). Returns, per slot, whether it was kept."""
        if len(skeletons) != len(self.slots):
            raise ValueError(f"expected {len(self.slots)} skeletons, one per slot, got {len(skeletons)}")
        kept: list[tuple[_Slot, np.ndarray]] = []
        mask = []
        for slot, sk in zip(self.slots, skeletons):
            box = skeleton_box(sk, image_size) if sk is not None else None
            # a fresh slot's face is as old as the detection: its head may have moved by a
            # face width or two since (walking); it must show, though. Later frames allow
            # half a face width, and a frame whose head joints dip under the visibility
            # threshold keeps the body (its limbs still checked)
            fits = slot.face is None or (
                sk is not None and fits_face(sk, slot.face, grow=2.0 if slot.fresh else 0.5, head_required=slot.fresh)
            )
            keep = (
                box is not None
                and fits
                and not any(same_person(sk, o, image_size) for o in [*others, *(k for _, k in kept)])
            )
            if keep:
                face = None if slot.face is None else _face_on_head(sk, slot.face)
                kept.append((_Slot(box, slot.graph, face, fresh=False), sk))
            else:
                self._free_graphs.append(slot.graph)
            mask.append(keep)
        self.slots = [s for s, _ in kept]
        self._free_graphs.sort()
        return mask


def same_person(a: np.ndarray, b: np.ndarray, image_size: tuple[int, int], min_iou: float = 0.7) -> bool:
    """Two skeletons of one frame on one body: their shoulders coincide
    (``same_body``) or their boxes overlap by more than ``min_iou`` (IoU)."""
    if same_body(np.asarray(a, float), np.asarray(b, float)):
        return True
    ba, bb = skeleton_box(a, image_size), skeleton_box(b, image_size)
    if ba is None or bb is None:
        return False
    inter = _intersection(ba, bb)
    union = _area(ba) + _area(bb) - inter
    return union > 0 and inter / union > min_iou
