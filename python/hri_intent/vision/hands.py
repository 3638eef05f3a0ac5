"""The hands of raised arms, for their shape (:mod:`hri_intent.hand_shape`):
MediaPipe's hand landmark model (with its palm detector, both inside the
pinned wheel) on a crop around each raised wrist, every ``vision.hand_every``-th
frame. Only a raised hand can be greeting, so an arm at rest costs nothing.

The crop is a square of HAND_CROP_BW shoulder widths (at least
HAND_CROP_MIN_PX) centred half a forearm beyond the wrist, where the palm is,
scaled to the model's 192 px input: a hand of 25 px at 640x360 is found there,
where the palm detector on the whole frame sees it at a tenth of that. The
hand found must have its wrist within HAND_WRIST_MATCH_BW of the body's wrist
(else it is the other hand or someone else's).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..body25 import Joint, present, shoulder_width
from ..hand_shape import HAND_KEYPOINTS

__all__ = ["RAISED_BELOW_SHOULDER_BW", "raised_wrists", "HandReader"]

# A hand is raised when its wrist is less than this far below its shoulder (shoulder widths): the
# gesture core's raised arm (kRaisedBelowShoulderBw), where greetings happen.
RAISED_BELOW_SHOULDER_BW = 0.5
HAND_CROP_BW = 1.2
HAND_CROP_MIN_PX = 32
HAND_INPUT_PX = 192
HAND_WRIST_MATCH_BW = 0.5
_ARMS = ((Joint.R_WRIST, Joint.R_ELBOW, Joint.R_SHOULDER), (Joint.L_WRIST, Joint.L_ELBOW, Joint.L_SHOULDER))


def raised_wrists(body: np.ndarray) -> tuple[bool, bool]:
    """Per arm (the person's right, then left): is its wrist raised (see RAISED_BELOW_SHOULDER_BW)?"""
    w = shoulder_width(body, missing=0.0)
    return tuple(  # type: ignore[return-value]
        bool(
            w > 0
            and present(body, wrist)
            and present(body, shoulder)
            and body[wrist, 1] - body[shoulder, 1] < RAISED_BELOW_SHOULDER_BW * w
        )
        for wrist, _, shoulder in _ARMS
    )


def hand_crop(body: np.ndarray, arm: int, size: tuple[int, int]) -> tuple[int, int, int, int] | None:
    """The crop (x0, y0, x1, y1) px around an arm's hand, or None (no wrist, or too little of it in view)."""
    wrist, elbow, _ = _ARMS[arm]
    w = shoulder_width(body, missing=0.0)
    if not (w > 0 and present(body, wrist)):
        return None
    x, y = body[wrist, :2]
    if present(body, elbow):  # the palm lies beyond the wrist along the forearm
        x, y = x + 0.5 * (x - body[elbow, 0]), y + 0.5 * (y - body[elbow, 1])
    half = max(HAND_CROP_BW * w, HAND_CROP_MIN_PX) / 2
    x0, y0 = int(max(0, x - half)), int(max(0, y - half))
    x1, y1 = int(min(size[0], x + half)), int(min(size[1], y + half))
    return (x0, y0, x1, y1) if x1 - x0 >= HAND_CROP_MIN_PX / 2 and y1 - y0 >= HAND_CROP_MIN_PX / 2 else None


class HandReader:
    """The hand keypoints of a body's raised arms. ``mp``: the mediapipe module."""

    def __init__(self, mp: Any):
        self._mp = mp
        self._graph = None  # made at the first raised hand
        self.calls = 0  # hand-model runs (one per raised hand looked at)

    def read(self, rgb: np.ndarray, body: np.ndarray) -> np.ndarray | None:
        """(2, 21, 3) keypoints (x_px, y_px, confidence) of the raised hands found, zeros for the others;
        None when no arm is raised."""
        import cv2

        raised = raised_wrists(body)
        if not any(raised):
            return None
        size = (rgb.shape[1], rgb.shape[0])
        w = shoulder_width(body, missing=0.0)
        hands = np.zeros((2, HAND_KEYPOINTS, 3))
        for arm in (0, 1):
            box = hand_crop(body, arm, size) if raised[arm] else None
            if box is None:
                continue
            x0, y0, x1, y1 = box
            crop = cv2.resize(rgb[y0:y1, x0:x1], (HAND_INPUT_PX, HAND_INPUT_PX), interpolation=cv2.INTER_LINEAR)
            if self._graph is None:
                self._graph = self._mp.solutions.hands.Hands(
                    static_image_mode=True, max_num_hands=1, model_complexity=0, min_detection_confidence=0.5
                )
            self.calls += 1
            r = self._graph.process(np.ascontiguousarray(crop))
            if not r.multi_hand_landmarks:
                continue
            pts = np.array([(p.x * (x1 - x0) + x0, p.y * (y1 - y0) + y0) for p in r.multi_hand_landmarks[0].landmark])
            wrist = body[_ARMS[arm][0], :2]
            if np.linalg.norm(pts[0] - wrist) > HAND_WRIST_MATCH_BW * w:
                continue
            score = r.multi_handedness[0].classification[0].score if r.multi_handedness else 1.0
            hands[arm, :, :2], hands[arm, :, 2] = pts, score
        return hands

    def close(self) -> None:
        if self._graph is not None:
            self._graph.close()
