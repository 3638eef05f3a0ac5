"""Perturbations of BODY_25 sequences (pixels, missing joint = (0, 0, 0)), as a
pose estimator or a different camera set-up would produce them.

Used by the evaluation (``hri-intent evaluate --perturb``) on real recordings
and by the synthetic generator (:mod:`hri_intent.evaluation.synth`) for its capture
noise. Every function returns new arrays; inputs are never modified.

Spec strings (``--perturb``): comma-separated items ``fps=R`` (linear
resampling to R frames/s), ``jitter=S`` (Gaussian noise, S px, on x and y of
every present joint), ``missing=F`` (each joint entry of each frame missing
with probability F), ``mirror`` (x -> width - x, left and right joints
swapped) and ``crop=hips`` (every joint below neck + 0.9 shoulder widths,
medians over the recording, missing: the lower body out of view, as for a
person about 1 m from the camera). They are applied in the order
fps, mirror, crop, missing, jitter, whatever order the string has.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..body25 import LEFT_RIGHT, Joint, present, shoulder_width

__all__ = [
    "IMAGE_WIDTH_PX",
    "Perturbation",
    "parse_perturbation",
    "resample",
    "mirror",
    "crop_hips",
    "drop_joints",
    "jitter",
    "apply",
]

IMAGE_WIDTH_PX = 640.0  # the thesis camera's image width (mirror axis)
_SWAP = np.arange(25)
for _a, _b in LEFT_RIGHT.items():
    _SWAP[_a], _SWAP[_b] = _b, _a
CROP_BELOW_NECK_SW = 0.9  # crop=hips: joints lower than neck + this many shoulder widths are out of view


def resample(time_s: np.ndarray, joints: np.ndarray, fps: float) -> tuple[np.ndarray, np.ndarray]:
    """Linear resampling to ``fps`` frames/s over the recording's time span. A
    joint is present in a new frame only when it is present in both
    neighbouring original frames (no interpolation across a missing entry)."""
    t = np.asarray(time_s, float)
    j = np.asarray(joints, float)
    if fps <= 0 or not np.isfinite(fps):
        raise ValueError(f"fps must be a positive number, not {fps}")
    if len(t) < 2:
        return t.copy(), j.copy()
    tn = np.arange(t[0], t[-1] + 1e-9, 1.0 / fps)
    idx = np.clip(np.searchsorted(t, tn, side="right") - 1, 0, len(t) - 2)
    w = ((tn - t[idx]) / (t[idx + 1] - t[idx]))[:, None, None]
    ok = present(j)
    keep = ok[idx] & ok[idx + 1]
    out = (1 - w) * j[idx] + w * j[idx + 1]
    out[~keep] = 0.0
    return tn, out


def mirror(joints: np.ndarray, width_px: float = IMAGE_WIDTH_PX) -> np.ndarray:
    """x -> width - x with the subject's left and right joints swapped; missing joints stay (0, 0, 0)."""
    j = np.asarray(joints, float)
    ok = present(j)
    m = j.copy()
    m[..., 0] = np.where(ok, width_px - j[..., 0], 0.0)
    return m[:, _SWAP]


def crop_hips(joints: np.ndarray, below_neck_sw: float = CROP_BELOW_NECK_SW) -> np.ndarray:
    """Every joint lower in the image than neck + ``below_neck_sw`` shoulder
    widths missing; neck height and shoulder width are medians over the
    recording (frames where neck / both shoulders are present)."""
    j = np.asarray(joints, float).copy()
    ok = present(j)
    neck = j[ok[:, Joint.NECK], Joint.NECK, 1]
    both = ok[:, Joint.R_SHOULDER] & ok[:, Joint.L_SHOULDER]
    if len(neck) == 0 or not both.any():
        raise ValueError("crop=hips needs the neck and both shoulders in some frame")
    width = shoulder_width(j[both])
    limit = np.median(neck) + below_neck_sw * np.median(width)
    j[ok & (j[..., 1] > limit)] = 0.0
    return j


def drop_joints(joints: np.ndarray, probability: float, rng: np.random.Generator) -> np.ndarray:
    """Each joint entry of each frame set missing with the given probability."""
    if not 0 <= probability <= 1:
        raise ValueError(f"missing probability must be in [0, 1], not {probability}")
    j = np.asarray(joints, float).copy()
    j[rng.random(j.shape[:2]) < probability] = 0.0
    return j


def jitter(joints: np.ndarray, sigma_px: float, rng: np.random.Generator) -> np.ndarray:
    """Gaussian noise of ``sigma_px`` on x and y of every present joint (missing joints stay missing)."""
    if sigma_px < 0:
        raise ValueError(f"jitter must be >= 0 px, not {sigma_px}")
    j = np.asarray(joints, float).copy()
    ok = present(j)
    noise = rng.normal(0.0, sigma_px, size=(*j.shape[:2], 2))
    j[..., :2] = np.where(ok[..., None], j[..., :2] + noise, 0.0)
    return j


@dataclass(frozen=True)
class Perturbation:
    fps: float | None = None
    jitter_px: float = 0.0
    missing: float = 0.0
    mirror: bool = False
    crop_hips: bool = False

    @property
    def name(self) -> str:
        parts = []
        if self.fps is not None:
            parts.append(f"fps={self.fps:g}")
        if self.jitter_px:
            parts.append(f"jitter={self.jitter_px:g}")
        if self.missing:
            parts.append(f"missing={self.missing:g}")
        if self.mirror:
            parts.append("mirror")
        if self.crop_hips:
            parts.append("crop=hips")
        return ",".join(parts) or "none"


def parse_perturbation(spec: str) -> Perturbation:
    """``"fps=30,jitter=3,missing=0.1,mirror,crop=hips"`` (any subset; "none" or "" for none)."""
    kw: dict = {}
    for item in (s.strip() for s in spec.split(",")):
        if not item or item == "none":
            continue
        key, _, value = item.partition("=")
        try:
            if key == "fps" and value:
                kw["fps"] = float(value)
                if not kw["fps"] > 0:
                    raise ValueError
            elif key == "jitter" and value:
                kw["jitter_px"] = float(value)
                if not kw["jitter_px"] >= 0:
                    raise ValueError
            elif key == "missing" and value:
                kw["missing"] = float(value)
                if not 0 <= kw["missing"] <= 1:
                    raise ValueError
            elif key == "mirror" and not value:
                kw["mirror"] = True
            elif key == "crop" and value == "hips":
                kw["crop_hips"] = True
            else:
                raise KeyError
        except ValueError:
            raise ValueError(f"bad perturbation value {item!r} (fps > 0, jitter >= 0 px, 0 <= missing <= 1)") from None
        except KeyError:
            raise ValueError(
                f"unknown perturbation {item!r}; expected fps=R, jitter=S, missing=F, mirror, crop=hips"
            ) from None
    return Perturbation(**kw)


def apply(
    p: Perturbation, time_s: np.ndarray, joints: np.ndarray, rng: np.random.Generator, width_px: float = IMAGE_WIDTH_PX
) -> tuple[np.ndarray, np.ndarray]:
    """The perturbation applied to one recording: (time_s, joints)."""
    t, j = np.asarray(time_s, float), np.asarray(joints, float)
    if p.fps is not None:
        t, j = resample(t, j, p.fps)
    if p.mirror:
        j = mirror(j, width_px)
    if p.crop_hips:
        j = crop_hips(j)
    if p.missing:
        j = drop_joints(j, p.missing, rng)
    if p.jitter_px:
        j = jitter(j, p.jitter_px, rng)
    return t, j
