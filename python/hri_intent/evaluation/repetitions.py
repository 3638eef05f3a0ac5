"""Repetitions of a recording's gesture located from its kinematics (when the labels give none)."""

from __future__ import annotations

import numpy as np

from ..body25 import Joint, present, shoulder_width
from .synth import Repetition

__all__ = ["CORE_SW", "REST_SW", "MERGE_S", "MIN_CORE_S", "repetition_signal", "locate_repetitions"]

# Repetition finder thresholds (shoulder widths): a repetition is where the
# signal (wrist height above its hanging position, or the nose's drop) passes
# CORE, extended to where it leaves REST; runs closer than MERGE_S merge.
CORE_SW, REST_SW, MERGE_S, MIN_CORE_S = 0.5, 0.12, 0.5, 0.3


def _filled(t: np.ndarray, xy: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """A joint's (n, 2) track with missing frames linearly interpolated (held at the ends)."""
    if not ok.any():
        return np.full_like(xy, np.nan)
    return np.stack([np.interp(t, t[ok], xy[ok, c]) for c in range(2)], -1)


def _shoulder_width(joints: np.ndarray) -> float:
    ok = present(joints)
    both = ok[:, Joint.R_SHOULDER] & ok[:, Joint.L_SHOULDER]
    if not both.any():
        raise ValueError("no frame with both shoulders: cannot scale the kinematics")
    return float(np.median(shoulder_width(joints[both])))


def repetition_signal(t: np.ndarray, joints: np.ndarray, label: str) -> np.ndarray:
    """Departure from rest (shoulder widths): for arm gestures the wrist's
    height above its hanging position (relative to its shoulder; pray: the
    lower of both wrists), for a bow the nose's drop below its usual height."""
    ok = present(joints)
    sw = _shoulder_width(joints)
    track = {
        k: _filled(t, joints[:, k, :2], ok[:, k])
        for k in (Joint.NOSE, Joint.R_SHOULDER, Joint.R_WRIST, Joint.L_SHOULDER, Joint.L_WRIST)
    }
    if label == "bow":
        y = track[Joint.NOSE][:, 1] / sw
        return y - np.percentile(y, 30)
    right, left = (Joint.R_WRIST, Joint.R_SHOULDER), (Joint.L_WRIST, Joint.L_SHOULDER)
    wrists = {"right": [right], "left": [left]}.get(label.rsplit("_", 1)[-1], [right, left])
    rises = []
    for w, s in wrists:
        rel = (track[w][:, 1] - track[s][:, 1]) / sw
        rises.append(np.percentile(rel, 90) - rel)  # the hanging arm is the wrist's lowest usual position
    return np.min(rises, axis=0)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[first, last] index pairs of the True runs."""
    d = np.diff(np.r_[0, mask.astype(int), 0])
    return list(zip(np.where(d == 1)[0], np.where(d == -1)[0] - 1))


def locate_repetitions(t: np.ndarray, joints: np.ndarray, label: str) -> list[Repetition]:
    """Repetitions of ``label`` from the kinematics: where :func:`repetition_signal`
    passes 0.5 shoulder widths, extended to where it leaves 0.12, runs less
    than 0.5 s apart merged. The recognisable point: a wave's second swing
    turning point after the raise (the raise and two swings), otherwise where
    the signal first reaches 90 % of the repetition's peak (hand held out,
    bow's bottom, hands joined)."""
    sig = repetition_signal(t, joints, label)
    spans = []
    for a, b in _runs(sig > CORE_SW):
        if t[b] - t[a] < MIN_CORE_S:  # a spike (a joint mis-detected for a frame or two)
            continue
        while a > 0 and sig[a - 1] > REST_SW:
            a -= 1
        while b < len(t) - 1 and sig[b + 1] > REST_SW:
            b += 1
        if spans and t[a] - t[spans[-1][1]] < MERGE_S:
            spans[-1] = (spans[-1][0], max(b, spans[-1][1]))
        else:
            spans.append((a, b))
    out = []
    for a, b in spans:
        seg = sig[a : b + 1]
        peak = a + int(np.argmax(seg >= 0.9 * seg.max()))
        recog = t[peak]
        if label.startswith("wave"):
            recog = _second_swing(t, joints, label, peak, b) or t[b]
        out.append(Repetition(label, float(t[a]), float(t[b]), float(recog)))
    return out


def _second_swing(t, joints, label, a, b) -> float | None:
    """Time of the second turning point of the wrist's sideways swing after
    frame ``a`` (swings smaller than 0.2 shoulder widths ignored)."""
    w, s = (Joint.R_WRIST, Joint.R_SHOULDER) if label.endswith("right") else (Joint.L_WRIST, Joint.L_SHOULDER)
    ok = present(joints)
    sw = _shoulder_width(joints)
    x = (_filled(t, joints[:, w, :2], ok[:, w])[:, 0] - _filled(t, joints[:, s, :2], ok[:, s])[:, 0])[a : b + 1] / sw
    turns, direction = 0, 0.0
    extreme = x[0]  # the swing's furthest point so far
    for k in range(1, len(x)):
        d = x[k] - extreme
        if direction == 0.0:
            if abs(d) >= 0.2:
                direction, extreme = np.sign(d), x[k]
        elif np.sign(d) == direction:
            extreme = x[k]
        elif abs(d) >= 0.2:  # turned back by a real swing: the last extreme was a turning point
            turns += 1
            if turns == 2:
                return float(t[a + k - 1])
            direction, extreme = -direction, x[k]
    return None
