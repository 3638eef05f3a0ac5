"""One typed configuration for the potential-intent detector.

Every field carries its unit and the thesis default. Load from TOML with
:func:`load_config`; the same structure is stored inside every model bundle.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["ConfigError", "GazeConfig", "HeadPoseConfig", "PostureConfig", "FusionConfig", "IntentConfig", "load_config"]


class ConfigError(ValueError):
    """A configuration value or file is invalid."""


@dataclass(frozen=True)
class HeadPoseConfig:
    # "face_direction": (yaw, pitch) of the face's forward axis relative to the
    # head-to-camera line, rad, 0 = frontal (wrap-safe). "thesis_euler": the
    # thesis's three Euler angles, rad (frontal near +-pi).
    representation: str = "face_direction"
    # "published": R = Rp Rt Rh as the thesis code; "look_at": the thesis's intent.
    alignment: str = "look_at"


@dataclass(frozen=True)
class GazeConfig:
    # Use the mean of the two eye vectors when the head is nearer than
    # eye_max_distance_m (thesis text); beyond, or when False, the face direction
    # (the published code always used the face direction).
    use_eye_gaze: bool = True
    eye_max_distance_m: float = 1.0  # m


@dataclass(frozen=True)
class PostureConfig:
    # "shoulder_width_ratio": shoulder width / torso length (no unit; any
    # distance and image size). "shoulder_width_px": the thesis feature, px,
    # valid at about 1 m from a 640x480-class camera.
    feature: str = "shoulder_width_ratio"
    min_joint_confidence: float = 0.0  # OpenPose confidence below which a joint counts as missing


@dataclass(frozen=True)
class FusionConfig:
    w_gaze: float = 0.47  # survey weights (thesis Sec. 5.1, 32 people)
    w_posture: float = 0.38
    w_head: float = 0.15
    # Fused threshold; None = the value learned in the bundle (thesis: 0.45).
    threshold: float | None = None
    # A modality that could not be measured: "renormalize" drops it from the
    # weighted mean; "zero" scores it 0 (conservative); "face_required": gaze and
    # head score 0 without a face, posture is dropped, and the face's own score
    # must reach the threshold too. The live system uses "face_required" in place
    # of "renormalize" on sources that look for faces (Frame.face_channel).
    missing: str = "renormalize"


@dataclass(frozen=True)
class IntentConfig:
    mode: str = "default"  # "default" or "thesis" (see :meth:`thesis`)
    head_pose: HeadPoseConfig = field(default_factory=HeadPoseConfig)
    gaze: GazeConfig = field(default_factory=GazeConfig)
    posture: PostureConfig = field(default_factory=PostureConfig)
    fusion: FusionConfig = field(default_factory=FusionConfig)

    @staticmethod
    def thesis() -> IntentConfig:
        """The thesis-compatible mode: reproduces the published computation."""
        return IntentConfig(
            mode="thesis",
            head_pose=HeadPoseConfig(representation="thesis_euler", alignment="published"),
            gaze=GazeConfig(use_eye_gaze=False),
            posture=PostureConfig(feature="shoulder_width_px"),
        )

    @staticmethod
    def for_mode(mode: str) -> IntentConfig:
        if mode == "thesis":
            return IntentConfig.thesis()
        if mode == "default":
            return IntentConfig()
        raise ConfigError(f"mode must be 'default' or 'thesis', got {mode!r}")

    def validate(self) -> IntentConfig:
        _choice("head_pose.representation", self.head_pose.representation, ("face_direction", "thesis_euler"))
        _choice("head_pose.alignment", self.head_pose.alignment, ("look_at", "published"))
        _choice("posture.feature", self.posture.feature, ("shoulder_width_ratio", "shoulder_width_px"))
        _choice("fusion.missing", self.fusion.missing, ("renormalize", "zero", "face_required"))
        _choice("mode", self.mode, ("default", "thesis"))
        for name in ("w_gaze", "w_posture", "w_head"):
            v = getattr(self.fusion, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ConfigError(f"fusion.{name} must be a finite number >= 0, got {v!r}")
        if self.fusion.w_gaze + self.fusion.w_posture + self.fusion.w_head <= 0:
            raise ConfigError("fusion weights must not all be 0")
        t = self.fusion.threshold
        if t is not None and not (isinstance(t, (int, float)) and 0 <= t <= 1):
            raise ConfigError(f"fusion.threshold must be in [0, 1] or absent, got {t!r}")
        d = self.gaze.eye_max_distance_m
        if not (isinstance(d, (int, float)) and math.isfinite(d) and d >= 0):
            raise ConfigError(f"gaze.eye_max_distance_m must be a finite number >= 0 (metres), got {d!r}")
        return self

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @staticmethod
    def from_dict(data: dict[str, Any]) -> IntentConfig:
        if not isinstance(data, dict):
            raise ConfigError("configuration must be a table/object")
        mode = data.get("mode", "default")
        base = IntentConfig.for_mode(mode) if isinstance(mode, str) else IntentConfig()
        sections = {"head_pose": HeadPoseConfig, "gaze": GazeConfig, "posture": PostureConfig, "fusion": FusionConfig}
        unknown = set(data) - set(sections) - {"mode"}
        if unknown:
            raise ConfigError(f"unknown configuration keys: {sorted(unknown)}")
        kwargs: dict[str, Any] = {"mode": mode}
        for name, cls in sections.items():
            sub = data.get(name, {})
            if not isinstance(sub, dict):
                raise ConfigError(f"[{name}] must be a table")
            known = {f.name for f in dataclasses.fields(cls)}
            bad = set(sub) - known
            if bad:
                raise ConfigError(f"unknown keys in [{name}]: {sorted(bad)} (known: {sorted(known)})")
            kwargs[name] = dataclasses.replace(getattr(base, name), **sub)
        return IntentConfig(**kwargs).validate()


def _choice(name: str, value: object, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise ConfigError(f"{name} must be one of {allowed}, got {value!r}")


def load_config(path: str | Path) -> IntentConfig:
    """Read an :class:`IntentConfig` from a TOML file (missing keys keep their defaults)."""
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"configuration file not found: {p}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise ConfigError(f"{p}: not valid TOML: {e}") from None
    return IntentConfig.from_dict(data)
