"""Hand shape, the cue a greeting's arm motion lacks: a wave is made with an
open hand, while people who sign or talk with their hands swing fists, pointing
fingers and half-closed hands beside the head as fast and as wide as a wave.

Hand keypoints use OpenPose's hand layout, which MediaPipe's hand landmarks
share: 21 points (x_px, y_px, confidence), 0 the wrist, then four per digit
from the palm out (1-4 thumb, 5-8 index, 9-12 middle, 13-16 ring, 17-20
little finger); a missing point (0, 0, 0). A person's hands are an array
(2, 21, 3): the person's right hand, then the left (BODY_25's arms).

A finger is extended when its tip lies farther from the wrist than its middle
joint (PIP) by :data:`EXTENDED_TIP_RATIO`: a straight finger's tip is about 1.3
times as far as its PIP (the palm and the finger's bones' lengths), a curled
one folds back inside that distance, whatever the hand's size, distance or
turn in the image plane. A hand is open with at least
:data:`OPEN_MIN_FINGERS` of the four fingers extended (the thumb is left out:
it points anywhere in a wave).

:class:`HandShapeLog` keeps, per arm, when the hand was seen and whether it was
open; a wave whose hand was seen but was open in less than a fraction of those
frames was made with a fist or a sign (``gestures.wave_min_open_hand_fraction``,
:func:`wave_made_with_open_hand`).
"""

from __future__ import annotations

from collections import deque

import numpy as np

__all__ = [
    "HAND_KEYPOINTS",
    "EXTENDED_TIP_RATIO",
    "OPEN_MIN_FINGERS",
    "fingers_extended",
    "is_open_hand",
    "HandShapeLog",
    "wave_made_with_open_hand",
]

HAND_KEYPOINTS = 21
WRIST = 0
# The first keypoint (the knuckle, MCP) of the index, middle, ring and little fingers; each finger's
# middle joint (PIP) follows it, then its last joint and its tip.
FINGER_KNUCKLES = (5, 9, 13, 17)
PIP_AFTER_KNUCKLE, TIP_AFTER_KNUCKLE = 1, 3
EXTENDED_TIP_RATIO = 1.15
OPEN_MIN_FINGERS = 3
# A wave's hand must be seen in at least this many frames of the wave before its shape can overrule the
# arm's motion: fewer is no evidence (a hand the model found once in a blur).
MIN_HAND_FRAMES = 3
LOG_SPAN_S = 10.0  # what a log keeps: the longest wave answered (its first 2 s) with room to spare


def fingers_extended(hand: np.ndarray) -> int | None:
    """How many of the four fingers are straight, or None when the wrist or a finger's points are missing."""
    h = np.asarray(hand, float)
    if h.shape != (HAND_KEYPOINTS, 3):
        raise ValueError(f"hand keypoints must have shape ({HAND_KEYPOINTS}, 3), got {h.shape}")
    fingers = [(k + PIP_AFTER_KNUCKLE, k + TIP_AFTER_KNUCKLE) for k in FINGER_KNUCKLES]
    used = [WRIST, *(i for f in fingers for i in f)]
    if not (np.all(np.isfinite(h[used])) and np.all(h[used, 2] > 0)):
        return None
    wrist = h[WRIST, :2]
    n = 0
    for pip, tip in fingers:
        d_pip = np.linalg.norm(h[pip, :2] - wrist)
        if d_pip > 0 and np.linalg.norm(h[tip, :2] - wrist) > EXTENDED_TIP_RATIO * d_pip:
            n += 1
    return n


def is_open_hand(hand: np.ndarray) -> bool | None:
    """Whether the hand is open (at least OPEN_MIN_FINGERS fingers straight); None when it cannot be told."""
    n = fingers_extended(hand)
    return None if n is None else n >= OPEN_MIN_FINGERS


class HandShapeLog:
    """Per arm (0 the person's right, 1 the left), the frames in which the hand was seen, and whether it was
    open, over the last LOG_SPAN_S seconds."""

    def __init__(self) -> None:
        self._seen: tuple[deque, deque] = (deque(), deque())

    def update(self, t_s: float, hands: np.ndarray | None) -> None:
        """One frame's hands ((2, 21, 3) or None: not looked at)."""
        for arm, log in enumerate(self._seen):
            while log and log[0][0] < t_s - LOG_SPAN_S:
                log.popleft()
            if hands is not None:
                shape = is_open_hand(hands[arm])
                if shape is not None:
                    log.append((float(t_s), shape))

    def counts(self, arm: int, start_s: float, end_s: float) -> tuple[int, int]:
        """(frames with the hand seen, of which open) between start_s and end_s (s, both included)."""
        shapes = [is_open for t, is_open in self._seen[arm] if start_s <= t <= end_s]
        return len(shapes), sum(shapes)


def wave_made_with_open_hand(log: HandShapeLog, arm: int, start_s: float, end_s: float, min_fraction: float) -> bool:
    """False only when the arm's hand was seen in at least MIN_HAND_FRAMES frames of the wave and was open in
    less than ``min_fraction`` of them; a hand not looked at, or not found, leaves the wave as the motion says.
    A wave whose fingers flap (the sign BYE) is open in about half its frames, a blurred one in a third."""
    seen, open_ = log.counts(arm, start_s, end_s)
    return seen < MIN_HAND_FRAMES or open_ >= min_fraction * seen
