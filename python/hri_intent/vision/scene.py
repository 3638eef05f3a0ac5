"""Scene cuts: a frame's grey-level thumbnail histogram jumps at a cut (a video's
edit, the next unrelated photo of an image folder); the front end starts its
person slots afresh and the tracker retires every id there."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["SCENE_CUT_DISTANCE", "bhattacharyya_distance", "scene_signature", "is_scene_cut"]

# thumbnail histograms further apart (Bhattacharyya) = a cut; measured: <= 0.09 between frames of a
# panning street video, 0.34-0.65 between any two of skimage's photos
SCENE_CUT_DISTANCE = 0.25


def bhattacharyya_distance(p: np.ndarray, q: np.ndarray) -> float:
    """sqrt(1 - sum(sqrt(p q))) for two histograms that sum to 1: 0 same, 1 disjoint."""
    return math.sqrt(max(0.0, 1.0 - float(np.sum(np.sqrt(p * q)))))


def scene_signature(image: np.ndarray) -> np.ndarray:
    """Grey-level histogram (32 bins, sums to 1) of a 64 x 48 thumbnail of a BGR image."""
    import cv2

    grey = cv2.cvtColor(cv2.resize(image, (64, 48), interpolation=cv2.INTER_AREA), cv2.COLOR_BGR2GRAY)
    hist = np.bincount((grey // 8).ravel(), minlength=32).astype(float)
    return hist / hist.sum()


def is_scene_cut(before: np.ndarray | None, now: np.ndarray, distance: float = SCENE_CUT_DISTANCE) -> bool:
    """Do two signatures (``scene_signature``) lie across a cut? False without a ``before``."""
    return before is not None and bhattacharyya_distance(before, now) > distance
