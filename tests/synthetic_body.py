"""Hand-built BODY_25 motions for the gesture detector's rule tests.

A frontal upright body in thesis-like pixels (640x480 image, shoulders
175 px apart at y = 200; x right, y down; "right" is the subject's right, on
the image's left). Each motion is a function of time; :func:`render` samples
it at a frame rate with optional Gaussian jitter (px) and missing joints.

Not a second motion generator: realistic motion (a 3D figure seen through a
camera, everyday scenes, perturbations) is :mod:`hri_intent.evaluation.synth`, which the
evaluation and most tests use. These poses are exact 2D placements, so a rule
test can put a joint a given number of shoulder widths from another (a wrist
1.28 widths out to the side, hands crossed by 0.6 widths) on either side of
a threshold.
"""

from __future__ import annotations

import numpy as np

W = 175.0  # shoulder width (px)
SY = 200.0  # shoulder height (px)
RS, LS = np.array([320 - W / 2, SY]), np.array([320 + W / 2, SY])


def _lerp(a, b, w):
    w = float(np.clip(w, 0.0, 1.0))
    return np.asarray(a, float) + (np.asarray(b, float) - np.asarray(a, float)) * w


def _smooth(w):  # 0 -> 1 with zero speed at both ends
    w = float(np.clip(w, 0.0, 1.0))
    return 0.5 - 0.5 * np.cos(np.pi * w)


def _envelope(s, up_s, hold_s, down_s, lower=True):
    """A move's progress at s seconds after its start: 0 at rest (s < 0),
    rising smoothly to 1 in up_s, 1 for hold_s (for ever unless lower), back
    to 0 in down_s."""
    if s < 0:
        return 0.0
    if s < up_s:
        return _smooth(s / up_s)
    if s < up_s + hold_s or not lower:
        return 1.0
    return 1.0 - _smooth((s - up_s - hold_s) / down_s)


HANG = {
    "r_elbow": RS + (-5, 0.7 * W),
    "r_wrist": RS + (-8, 1.35 * W),
    "l_elbow": LS + (5, 0.7 * W),
    "l_wrist": LS + (8, 1.35 * W),
}


def pose(r_elbow=None, r_wrist=None, l_elbow=None, l_wrist=None, head_drop=0.0, shoulder_drop=0.0, hips=True):
    """(25, 3) joints; head_drop / shoulder_drop move the head / shoulders down (shoulder widths)."""
    j = np.zeros((25, 3))
    d = np.array([0.0, shoulder_drop * W])
    head = np.array([320.0, SY - 0.62 * W + head_drop * W]) + d
    pts = {
        0: head,
        1: np.array([320.0, SY]) + d,
        2: RS + d,
        5: LS + d,
        3: (HANG["r_elbow"] if r_elbow is None else r_elbow) + d,
        4: (HANG["r_wrist"] if r_wrist is None else r_wrist) + d,
        6: (HANG["l_elbow"] if l_elbow is None else l_elbow) + d,
        7: (HANG["l_wrist"] if l_wrist is None else l_wrist) + d,
        15: head + (-15, -0.08 * W),
        16: head + (15, -0.08 * W),
        17: head + (-35, -0.02 * W),
        18: head + (35, -0.02 * W),
    }
    if hips:
        pts.update(
            {
                8: np.array([320.0, SY + 1.42 * W]),
                9: np.array([320 - 0.3 * W, SY + 1.42 * W]),
                12: np.array([320 + 0.3 * W, SY + 1.42 * W]),
            }
        )
    for k, p in pts.items():
        j[k] = (*p, 0.8)
    return j


def still(t):
    return pose()


def wave_right(start=1.0, swings=6, freq_hz=1.25, lower=True):
    """Raise the right hand 0.8 widths above the shoulder (as the thesis waves) in 0.8 s, swing the forearm
    sideways `swings` half cycles (+-0.35 widths), lower it in 0.8 s."""
    up_elbow, up_wrist = RS + (-0.6 * W, 0.05 * W), RS + (-0.55 * W, -0.8 * W)
    swing_s = swings / (2 * freq_hz)

    def f(t):
        s = t - start
        w = _envelope(s, 0.8, swing_s, 0.8, lower)
        swinging = s >= 0.8 and (s < 0.8 + swing_s or not lower)
        dx = 0.35 * W * np.sin(2 * np.pi * freq_hz * (s - 0.8)) if swinging else 0.0
        return pose(r_elbow=_lerp(HANG["r_elbow"], up_elbow, w), r_wrist=_lerp(HANG["r_wrist"], up_wrist, w) + (dx, 0))

    f.second_swing_s = start + 0.8 + 2 / (2 * freq_hz)  # the end of the raise and two half-cycle swings
    f.end_s = start + 0.8 + swing_s + 0.8
    return f


def natural_wave_right(start=1.0, seconds=10.0, freq_hz=2.5, swing_bw=0.3, elbow_in_view=True):
    """A wave as real footage shows it: the hand raised beside the head in 0.5 s (the wrist 0.1 widths
    above the shoulder, the elbow low, 0.6 below it, or out of the image), swinging sideways
    `swing_bw` peak to peak at `freq_hz` for `seconds`, then lowered."""
    up_elbow, up_wrist = RS + (-0.45 * W, 0.6 * W), RS + (-0.45 * W, -0.1 * W)

    def f(t):
        s = t - start
        w = _envelope(s, 0.5, seconds, 0.5)
        dx = 0.5 * swing_bw * W * np.sin(2 * np.pi * freq_hz * (s - 0.5)) if 0.5 <= s < 0.5 + seconds else 0.0
        j = pose(r_elbow=_lerp(HANG["r_elbow"], up_elbow, w), r_wrist=_lerp(HANG["r_wrist"], up_wrist, w) + (dx, 0))
        if not elbow_in_view:
            j[3] = 0
        return j

    f.end_s = start + 0.5 + seconds + 0.5
    return f


def handshake_right(start=1.0, hold_s=2.0):
    """Hold the right hand out in front (below the shoulder) for hold_s, then lower it."""
    out_elbow, out_wrist = RS + (-0.1 * W, 0.45 * W), RS + (0.15 * W, 0.2 * W)

    def f(t):
        w = _envelope(t - start, 0.7, hold_s, 0.7)
        return pose(r_elbow=_lerp(HANG["r_elbow"], out_elbow, w), r_wrist=_lerp(HANG["r_wrist"], out_wrist, w))

    f.end_s = start + 0.7 + hold_s + 0.7
    return f


def bow(start=1.0, down_s=1.0, hold_s=0.5, up_s=1.0, hips=True):
    """The head drops 0.5 shoulder widths toward the shoulders, which drop 0.2, and back."""

    def f(t):
        w = _envelope(t - start, down_s, hold_s, up_s)
        return pose(head_drop=0.5 * w, shoulder_drop=0.2 * w, hips=hips)

    f.end_s = start + down_s + hold_s + up_s
    return f


def pray(start=1.0, hold_s=1.5, lower=True):
    """Both hands to the chest (palms joined in front of the sternum), held, then down."""
    chest_r, chest_l = np.array([315.0, SY + 0.65 * W]), np.array([325.0, SY + 0.65 * W])
    el_r, el_l = RS + (0.05 * W, 0.75 * W), LS + (-0.05 * W, 0.75 * W)

    def f(t):
        w = _envelope(t - start, 0.8, hold_s, 0.8, lower)
        return pose(
            r_elbow=_lerp(HANG["r_elbow"], el_r, w),
            r_wrist=_lerp(HANG["r_wrist"], chest_r, w),
            l_elbow=_lerp(HANG["l_elbow"], el_l, w),
            l_wrist=_lerp(HANG["l_wrist"], chest_l, w),
        )

    f.end_s = start + 0.8 + hold_s + 0.8
    return f


def render(motion, seconds, fps=10.0, jitter_px=0.0, missing=0.0, seed=0):
    """(t, joints): the motion sampled at fps; jitter on present joints; each
    joint entry missing (0, 0, 0) with probability `missing`."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(round(seconds * fps))) / fps
    j = np.stack([motion(x) for x in t])
    present = j[..., 2] > 0
    if jitter_px:
        j[..., :2] += rng.normal(0, jitter_px, j[..., :2].shape) * present[..., None]
    if missing:
        j[rng.random(present.shape) < missing] = 0
    return t, j


def walking(speed_bw_per_s=1.0, swing_deg=20.0, freq_hz=1.0, turn_every_s=0.0):
    """Walking across the image with both arms swinging +-swing_deg about the
    vertical (in the image plane, in antiphase) at freq_hz; with turn_every_s
    the walker turns back every so many seconds."""

    def f(t):
        if turn_every_s:
            phase = (t % (2 * turn_every_s)) / turn_every_s
            dx = (phase if phase < 1 else 2 - phase) * speed_bw_per_s * turn_every_s * W
        else:
            dx = speed_bw_per_s * W * t
        a = np.radians(swing_deg) * np.sin(2 * np.pi * freq_hz * t)

        def arm(s, ang):
            return (
                s + 0.7 * W * np.array([np.sin(ang), np.cos(ang)]),
                s + 1.35 * W * np.array([np.sin(ang), np.cos(ang)]),
            )

        re, rw = arm(RS, a)
        le, lw = arm(LS, -a)
        j = pose(r_elbow=re, r_wrist=rw, l_elbow=le, l_wrist=lw)
        present = j[:, 2] > 0
        j[present, 0] += dx - 150
        return j

    return f
