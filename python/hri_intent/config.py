"""The configuration: one typed dataclass per stage, one TOML file for all.

Every field carries its unit and default beside it (the reference table of
docs/configuration.md is generated from these comments by :mod:`hri_intent.config_reference`, and
tests/test_config.py keeps the two equal). A TOML file
has the sections ``[intent]`` (with sub-tables ``head_pose``, ``gaze``,
``posture``, ``fusion``), ``[engagement]``, ``[gestures]``, ``[behaviour]``,
``[system]`` and ``[vision]``; :func:`load_system_config` reads it into a
:class:`SystemConfig`, missing keys keep their defaults, unknown keys are an
error, and a bad value is one :class:`ConfigError` line naming the file, the
section and the key (``c.toml: vision.pose_every must be ...``). The
``[gestures]`` section is :class:`~hri_intent.gestures.GestureConfig` and
``[vision]`` :class:`~hri_intent.vision.config.VisionConfig` (each beside the
code it configures). :class:`IntentConfig` alone is stored inside every model
bundle.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import warnings
from dataclasses import InitVar, dataclass, field
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

from . import _core
from ._config_base import ConfigError, choice, flag, number, text
from .gestures import GestureConfig
from .vision.config import VisionConfig

__all__ = [
    "ConfigError",
    "GazeConfig",
    "HeadPoseConfig",
    "PostureConfig",
    "FusionConfig",
    "IntentConfig",
    "EngagementConfig",
    "BehaviourConfig",
    "DEFAULT_ANSWERS",
    "ANSWER_ACTIONS",
    "parse_action",
    "GestureConfig",
    "VisionConfig",
    "SystemConfig",
    "load_config",
    "load_system_config",
    "SECTIONS",
]


@dataclass(frozen=True)
class HeadPoseConfig:
    # "face_direction": yaw, pitch, roll of the head relative to the
    # head-to-camera line, rad, 0 = frontal (wrap-safe). "thesis_euler": the
    # thesis's three Euler angles, rad (frontal near +-pi).
    representation: str = "face_direction"
    # "published": R = Rp Rt Rh as the thesis code; "look_at": the thesis's intent.
    alignment: str = "look_at"
    # The head-pose classifier read from a table of its decision function every grid_step_rad on each
    # angle, interpolated (tricubic Hermite): 64 table values instead of a few thousand kernel terms per
    # face, within 1e-4 of the exact head score at this step (tested; no decision on the thesis data
    # changes). The table fills where faces go (about 14 us per new node). 0: the exact sum.
    grid_step_rad: float = _core.HEAD_GRID_STEP_RAD


@dataclass(frozen=True)
class GazeConfig:
    # Use the mean of the two eye vectors when the head is nearer than
    # eye_max_distance_m (thesis text: OpenFace's eyes); beyond, or when False, the
    # face direction (the published code always used the face direction). The
    # camera front end checks its eyes by their size instead (vision.eye_min_width_px)
    # and its frames lift the default distance limit (one set here stays).
    use_eye_gaze: bool = True
    eye_max_distance_m: float = 1.0  # eye vectors are used nearer than this (m; inf: no limit)
    # The gaze point is found on the camera plane for a head at most this far: a farther head counts as
    # if at this distance, its direction kept. The direction's error is an angle (7-10 degrees for a
    # face of 15-40 px), so a tolerance in metres (the bundle's gaze threshold, 0.37 m) would tighten
    # with distance until no far looker passes it (6 degrees at 3.5 m); from 1.5 m on it stays 13.9
    # degrees, within which 90 % of lookers read (docs/concepts.md, "The gaze point at distance").
    # inf: the plane at any distance (the published computation).
    plane_max_distance_m: float = 1.5
    # The eyes decide when they are read: eyes more than eye_aside_deg off the line to the camera cap
    # the fused score below the threshold, whatever the head and the posture (continuously: the cap
    # falls as a logistic of the angle of scale eye_contact_width_deg, at the threshold at eye_aside_deg).
    # Calibrated on eyes of known gaze with the face mesh's noise (experiments/eye_gaze_calibration.py):
    # the eye-contact score crosses 0.5 at 10.0 degrees; 95 % of the eyes that look into the camera
    # (within 5 degrees) measure less than 15.4 degrees. Real greeters read further off while their
    # hands move by the face (at 15.4, 4 of the greetings set's 23 lookers lost their engagement; at 20
    # none, and 55 % of synthetic eyes 20 degrees aside and 96 % at 30 still veto; at 25 the intent set's
    # man with the eyes down is engaged): so only eyes clearly aside veto.
    eye_aside_deg: float = 20.0  # read eyes further than this off the camera veto intent (deg; inf: no veto)
    eye_contact_width_deg: float = 3.4  # the veto's logistic scale: the calibrated eye-contact score's (deg)


@dataclass(frozen=True)
class PostureConfig:
    # "shoulder_width_ratio": shoulder width / torso length (no unit; any
    # distance and image size). "shoulder_width_px": the thesis feature, px,
    # valid at about 1 m from a 640x480-class camera.
    feature: str = "shoulder_width_ratio"
    min_joint_confidence: float = 0.0  # OpenPose confidence below which a joint counts as missing


@dataclass(frozen=True)
class FusionConfig:
    w_gaze: float = 0.47  # weight of the gaze score (thesis survey, Sec. 5.1, 32 people)
    w_posture: float = 0.38  # weight of the posture score (thesis survey)
    w_head: float = 0.15  # weight of the head-pose score (thesis survey)
    # Fused threshold; None = the value learned in the bundle (thesis: 0.45).
    threshold: float | None = None
    # A modality that could not be measured: "face_required" (safe): gaze and head
    # score 0 without a face, posture is dropped, and the face's own score must reach
    # the threshold too, so posture alone never gives potential intent; "renormalize"
    # drops it from the weighted mean (posture alone can give intent: for a source
    # with no face channel); "zero" scores it 0. The live system uses "renormalize"
    # in place of the default on sources without a face channel (Frame.face_channel).
    missing: str = "face_required"


@dataclass(frozen=True)
class IntentConfig:
    mode: str = "default"  # "default" or "thesis" (the thesis-compatible computation; IntentConfig.thesis())
    head_pose: HeadPoseConfig = field(default_factory=HeadPoseConfig)
    gaze: GazeConfig = field(default_factory=GazeConfig)
    posture: PostureConfig = field(default_factory=PostureConfig)
    fusion: FusionConfig = field(default_factory=FusionConfig)

    @staticmethod
    def thesis() -> IntentConfig:
        """The thesis-compatible mode: reproduces the published computation."""
        return IntentConfig(
            mode="thesis",
            head_pose=HeadPoseConfig(representation="thesis_euler", alignment="published", grid_step_rad=0.0),
            gaze=GazeConfig(use_eye_gaze=False, plane_max_distance_m=math.inf),
            posture=PostureConfig(feature="shoulder_width_px"),
        )

    @staticmethod
    def for_mode(mode: str) -> IntentConfig:
        choice("intent.mode", mode, _MODES)
        return IntentConfig.thesis() if mode == "thesis" else IntentConfig()

    def validate(self) -> IntentConfig:
        choice("intent.head_pose.representation", self.head_pose.representation, ("face_direction", "thesis_euler"))
        choice("intent.head_pose.alignment", self.head_pose.alignment, ("look_at", "published"))
        if self.head_pose.grid_step_rad != 0:  # 0: exact; a table finer than 0.025 rad would not fit in memory
            number(
                "intent.head_pose.grid_step_rad",
                self.head_pose.grid_step_rad,
                0.025,
                0.5,
                unit="radians",
                note="or 0: exact",
            )
        flag("intent.gaze.use_eye_gaze", self.gaze.use_eye_gaze)
        number("intent.gaze.eye_max_distance_m", self.gaze.eye_max_distance_m, 0, inf=True, unit="metres")
        number(
            "intent.gaze.plane_max_distance_m", self.gaze.plane_max_distance_m, 0, lo_open=True, inf=True, unit="metres"
        )
        number("intent.gaze.eye_aside_deg", self.gaze.eye_aside_deg, 0, lo_open=True, inf=True, unit="degrees")
        number(
            "intent.gaze.eye_contact_width_deg", self.gaze.eye_contact_width_deg, 0, 90, lo_open=True, unit="degrees"
        )
        choice("intent.posture.feature", self.posture.feature, ("shoulder_width_ratio", "shoulder_width_px"))
        number("intent.posture.min_joint_confidence", self.posture.min_joint_confidence, 0, 1)
        choice("intent.fusion.missing", self.fusion.missing, ("renormalize", "zero", "face_required"))
        choice("intent.mode", self.mode, _MODES)
        for name in ("w_gaze", "w_posture", "w_head"):  # relative weights: bounded so that their sum is finite
            number(f"intent.fusion.{name}", getattr(self.fusion, name), 0, 1e6)
        if self.fusion.w_gaze + self.fusion.w_posture + self.fusion.w_head <= 0:
            raise ConfigError("intent.fusion.w_gaze, w_posture and w_head must not all be 0")
        if self.fusion.threshold is not None:
            number("intent.fusion.threshold", self.fusion.threshold, 0, 1, note="or absent: the bundle's")
        return self

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @staticmethod
    def from_dict(data: dict[str, Any]) -> IntentConfig:
        if not isinstance(data, dict):
            raise ConfigError(f"[intent] must be a table, got {data!r}")
        mode = data.get("mode", "default")
        base = IntentConfig.for_mode(mode) if isinstance(mode, str) else IntentConfig()
        sections = {"head_pose": HeadPoseConfig, "gaze": GazeConfig, "posture": PostureConfig, "fusion": FusionConfig}
        unknown = set(data) - set(sections) - {"mode"}
        if unknown:
            raise ConfigError(f"unknown keys in [intent]: {sorted(unknown)} (known: {sorted(_INTENT_KEYS)})")
        kwargs: dict[str, Any] = {"mode": mode}
        for name, cls in sections.items():
            kwargs[name] = _section(cls, getattr(base, name), data.get(name, {}), f"intent.{name}")
        return IntentConfig(**kwargs).validate()


_MODES = ("default", "thesis")


@dataclass(frozen=True)
class EngagementConfig:
    engage_after_s: float = 1.0  # potential intent held this long -> engaged (s)
    disengage_after_s: float = 1.5  # its absence held this long -> disengaged (s)
    max_gap_s: float = 0.5  # a longer gap between frames counts this much (s)

    def validate(self) -> EngagementConfig:
        for name in ("engage_after_s", "disengage_after_s", "max_gap_s"):
            number(f"engagement.{name}", getattr(self, name), 0, 1e6, lo_open=True, hi_open=True, unit="seconds")
        return self

    def core(self) -> _core.EngagementParams:
        """The core's engagement parameters (the live system's; an implementation detail of this section)."""
        return _core.EngagementParams(
            engage_after_s=self.engage_after_s, disengage_after_s=self.disengage_after_s, max_gap_s=self.max_gap_s
        )


# The robot's answers by default: the thesis's Fig. 4.6 (``engaged``: none).
DEFAULT_ANSWERS: dict[str, tuple[str, ...]] = {
    "engaged": (),
    "handshake_right": ("raise_arm right", "wait_touch", "shake right", "wait shake_s", "lower_arms"),
    "handshake_left": ("raise_arm left", "wait_touch", "shake left", "wait shake_s", "lower_arms"),
    "wave_right": ("raise_arm right", "say {greeting}", "wait hold_s", "lower_arms"),
    "wave_left": ("raise_arm left", "say {greeting}", "wait hold_s", "lower_arms"),
    "bow": ("raise_arm both", "say {greeting}", "wait hold_s", "lower_arms"),
    "pray": ("show_image {image}", "wait hold_s"),
}
ANSWER_ACTIONS = ("raise_arm", "lower_arms", "shake", "say", "show_image", "wait", "wait_touch")
_SIDES = ("right", "left", "both")
_WAIT_KEYS = ("hold_s", "shake_s", "touch_timeout_s")


def parse_action(where: str, action: object) -> tuple[str, str]:
    """One action string of ``behaviour.answers`` as (verb, argument); a bad one is a ConfigError naming
    ``where`` (e.g. ``behaviour.answers.wave_right[1]``)."""
    if not isinstance(action, str) or not action.strip():
        raise ConfigError(f'{where} must be an action string such as "say Hi", got {action!r}')
    verb, _, arg = action.strip().partition(" ")
    arg = arg.strip()
    if verb not in ANSWER_ACTIONS:
        raise ConfigError(f"{where}: unknown action {verb!r} in {action!r} (actions: {', '.join(ANSWER_ACTIONS)})")
    if verb in ("raise_arm", "shake") and arg not in _SIDES:
        raise ConfigError(f"{where}: {verb} takes a side, one of {_SIDES}, got {action!r}")
    if verb in ("lower_arms", "wait_touch") and arg:
        raise ConfigError(f"{where}: {verb} takes no argument, got {action!r}")
    if verb in ("say", "show_image") and not arg:
        raise ConfigError(f"{where}: {verb} needs its text, got {action!r}")
    if verb == "wait" and arg not in _WAIT_KEYS:
        try:
            seconds = float(arg)
        except ValueError:
            seconds = math.nan
        if not 0 <= seconds < 1e6:
            raise ConfigError(f"{where}: wait takes seconds in [0, 1e6) or one of {_WAIT_KEYS}, got {action!r}")
    return verb, arg


@dataclass(frozen=True)
class BehaviourConfig:
    """The robot's answers (``[behaviour]``).

    ``[behaviour.answers]`` maps a gesture label (``handshake_right``,
    ``handshake_left``, ``wave_right``, ``wave_left``, ``bow``, ``pray``) or
    ``engaged`` (a person has just engaged) to the list of actions the robot
    carries out, in order; keys not given keep their default (Fig. 4.6)::

        [behaviour.answers]
        engaged = ["say Hello"]                         # a reception robot
        wave_right = ["raise_arm right", "say Hi there", "wait 1.5", "lower_arms"]

    An action is one string, a verb and its argument:

    * ``raise_arm right|left|both``, ``shake right|left|both``, ``lower_arms``,
      ``say TEXT``, ``show_image NAME``: the :class:`~hri_intent.live.robot.Robot`
      call (in TEXT and NAME, ``{greeting}`` and ``{image}`` stand for
      ``greeting`` and ``image``);
    * ``wait SECONDS`` or ``wait hold_s|shake_s|touch_timeout_s`` (that key's
      value): the next action comes after that long, the perception loop going on;
    * ``wait_touch``: the next action comes when the touch sensor reports a touch;
      none within ``touch_timeout_s``: the answer stops there.

    An answer that ends, stops or is cut short (the partner leaves or
    disengages) leaves the arms down. A gesture made while an answer runs is
    not answered. A bad action is one ConfigError line naming its key.
    """

    touch_timeout_s: float = 5.0  # a raised hand waits this long for the touch sensor (s)
    shake_s: float = 1.5  # the shake lasts this long before the arms go down (s)
    hold_s: float = 2.0  # a wave / bow / pray answer is held this long (s)
    image: str = "namaste.png"  # what the tablet shows for pray
    greeting: str = "Hi"  # what the robot says to a wave or a bow
    # the robot's answer to each gesture label and to "engaged": a list of actions (the grammar: the
    # BehaviourConfig docstring); keys not given keep their default (the thesis's Fig. 4.6; engaged: none)
    answers: dict[str, tuple[str, ...]] = field(default_factory=lambda: dict(DEFAULT_ANSWERS))

    def __post_init__(self) -> None:
        # the answers given are laid over the defaults (a file that sets one key keeps the others)
        if isinstance(self.answers, dict):
            given = {k: tuple(v) if isinstance(v, (list, tuple)) else v for k, v in self.answers.items()}
            object.__setattr__(self, "answers", {**DEFAULT_ANSWERS, **given})

    def validate(self) -> BehaviourConfig:
        for name in ("touch_timeout_s", "shake_s", "hold_s"):
            number(f"behaviour.{name}", getattr(self, name), 0, 1e6, hi_open=True, unit="seconds")
        text("behaviour.image", self.image)
        text("behaviour.greeting", self.greeting)
        if not isinstance(self.answers, dict):
            raise ConfigError(f"behaviour.answers must be a table of action lists, got {self.answers!r}")
        unknown = sorted(set(self.answers) - set(DEFAULT_ANSWERS))
        if unknown:
            raise ConfigError(f"behaviour.answers: unknown key {unknown[0]!r} (known: {', '.join(DEFAULT_ANSWERS)})")
        for key, actions in self.answers.items():
            if not isinstance(actions, tuple):
                raise ConfigError(f"behaviour.answers.{key} must be a list of action strings, got {actions!r}")
            for i, action in enumerate(actions):
                parse_action(f"behaviour.answers.{key}[{i}]", action)
        return self

    def answer(self, key: str) -> list[tuple[str, str]]:
        """The answer to a gesture label or ``engaged`` as (verb, argument) pairs, ``{greeting}`` and
        ``{image}`` filled in."""
        if key not in self.answers:
            raise ValueError(f"unknown gesture {key!r}")
        out = []
        for i, action in enumerate(self.answers[key]):
            verb, arg = parse_action(f"behaviour.answers.{key}[{i}]", action)
            out.append((verb, arg.replace("{greeting}", self.greeting).replace("{image}", self.image)))
        return out


@dataclass(frozen=True)
class SystemConfig:
    """Everything the live system reads: one field per section of the TOML file."""

    intent: IntentConfig = field(default_factory=IntentConfig)
    engagement: EngagementConfig = field(default_factory=EngagementConfig)
    behaviour: BehaviourConfig = field(default_factory=BehaviourConfig)
    gestures: GestureConfig = field(default_factory=GestureConfig)
    vision: VisionConfig = field(default_factory=VisionConfig)
    gate: str = "intent"  # "intent": gestures only while engaged (thesis); "open": always
    person_unseen_s: float = 1.0  # an id retires after this long unseen (s; finite)
    # a person whose face the front end missed keeps the face it last measured for this long (s;
    # small or blurred faces drop out for a frame or two); 0: a frame without a face has none
    face_hold_s: float = 0.3
    max_skeletons: int = 16  # skeletons beyond this many per frame are ignored (1..256)
    # a source stops (one error line, exit 2) after this many frames in a row it could not use (bad images,
    # undecodable messages, unreadable files, absurd stamps); single bad frames are skipped and counted
    max_bad_frames: int = 30
    # a frame stamp more than this after the previous one, or before it, is a cut in time (a camera restart,
    # a clock jump): every person leaves and tracking starts again (s)
    max_time_gap_s: float = 10.0
    # a person unseen for up to this long who comes back with the torso colours (and size) of an id that retired
    # gets that id back (s; 0: never): the robot does not meet a returning person as a stranger; with a minute
    # of retired ids competing no two persons of the development sets were merged (docs/live.md)
    reid_window_s: float = 60.0
    max_people: InitVar[int | None] = None  # deprecated spelling of max_skeletons

    def __post_init__(self, max_people: int | None) -> None:
        if max_people is not None:
            warnings.warn(
                "SystemConfig(max_people=...) is deprecated: use max_skeletons (skeletons per frame; the "
                "front end's faces per frame are vision.max_faces)",
                DeprecationWarning,
                stacklevel=3,
            )
            object.__setattr__(self, "max_skeletons", max_people)

    def validate(self) -> SystemConfig:
        choice("system.gate", self.gate, ("intent", "open"))
        number("system.person_unseen_s", self.person_unseen_s, 0, 86_400, lo_open=True, unit="seconds")
        number("system.face_hold_s", self.face_hold_s, 0, 10, unit="seconds")
        number("system.max_skeletons", self.max_skeletons, 1, 256, integer=True)
        number("system.max_bad_frames", self.max_bad_frames, 1, 1_000_000, integer=True)
        number("system.max_time_gap_s", self.max_time_gap_s, 0, 86_400, lo_open=True, unit="seconds")
        number("system.reid_window_s", self.reid_window_s, 0, 3600, unit="seconds")
        self.intent.validate()
        self.engagement.validate()
        self.gestures.validate()
        self.behaviour.validate()
        self.vision.validate()
        return self

    def core(self) -> _core.PipelineConfig:
        """The core pipeline's settings. The one place the names differ: the core's ``max_people`` is
        ``max_skeletons`` here (its C++ struct, bindings, fuzzers and soak tools keep the core's name; the
        front end's faces per frame are ``vision.max_faces``)."""
        return _core.PipelineConfig(
            engagement=self.engagement.core(),
            gate_open=self.gate == "open",
            person_unseen_s=self.person_unseen_s,
            max_people=self.max_skeletons,
        )


# TOML section -> (the SystemConfig field it fills, or None for the [system]
# keys, which are SystemConfig's own scalar fields; the section's dataclass)
SECTIONS: dict[str, tuple[str | None, type]] = {
    "intent": ("intent", IntentConfig),
    "engagement": ("engagement", EngagementConfig),
    "gestures": ("gestures", GestureConfig),
    "behaviour": ("behaviour", BehaviourConfig),
    "system": (None, SystemConfig),
    "vision": ("vision", VisionConfig),
}
_SYSTEM_KEYS = (
    "gate",
    "person_unseen_s",
    "face_hold_s",
    "max_skeletons",
    "max_bad_frames",
    "max_time_gap_s",
    "reid_window_s",
)
# Old spellings: (section, old key) -> new key; read with a DeprecationWarning.
_RENAMED = {("system", "max_people"): "max_skeletons", ("vision", "max_people"): "max_faces"}
_INTENT_KEYS = {"mode", "head_pose", "gaze", "posture", "fusion"}


def _section(cls: type, base: Any, data: Any, name: str) -> Any:
    if not isinstance(data, dict):
        raise ConfigError(f"[{name}] must be a table, got {data!r}")
    known = {f.name for f in dataclasses.fields(cls)}
    bad = set(data) - known
    if bad:
        raise ConfigError(f"unknown keys in [{name}]: {sorted(bad)} (known: {sorted(known)})")
    try:
        return dataclasses.replace(base, **data)
    except (TypeError, ValueError) as e:
        raise ConfigError(f"[{name}]: {e}") from None


def system_config_from_dict(data: dict[str, Any], where: str = "configuration") -> SystemConfig:
    """A :class:`SystemConfig` from the TOML tables (see the module docstring); any error is one
    ConfigError line that starts with ``where`` (the file)."""
    try:
        return _system_config(data, where)
    except ConfigError as e:
        raise ConfigError(f"{where}: {e}") from None


def _system_config(data: dict[str, Any], where: str) -> SystemConfig:
    if not isinstance(data, dict):
        raise ConfigError("must be a table")
    data = dict(data)
    if set(data) & _INTENT_KEYS:  # a potential-intent file of the old layout (no sections)
        warnings.warn(
            f"{where}: top-level potential-intent keys are deprecated: put them under [intent]",
            DeprecationWarning,
            stacklevel=4,
        )
        legacy = {k: data.pop(k) for k in list(data) if k in _INTENT_KEYS}
        data.setdefault("intent", {}).update(legacy)
    unknown = set(data) - set(SECTIONS)
    if unknown:
        raise ConfigError(f"unknown sections {sorted(unknown)} (known: {sorted(SECTIONS)})")
    for (sec, old), new in _RENAMED.items():
        table = data.get(sec)
        if isinstance(table, dict) and old in table:
            warnings.warn(f"{where}: [{sec}] {old} is deprecated: use {new}", DeprecationWarning, stacklevel=4)
            table = dict(table)
            table.setdefault(new, table.pop(old))
            data[sec] = table
    cfg = SystemConfig()
    kwargs: dict[str, Any] = {}
    for sec, (attr, cls) in SECTIONS.items():
        if sec not in data:
            continue
        if sec == "intent":
            kwargs["intent"] = IntentConfig.from_dict(data[sec])
        elif attr is None:
            table = data[sec]
            if not isinstance(table, dict) or set(table) - set(_SYSTEM_KEYS):
                raise ConfigError(
                    f"[system] holds only {list(_SYSTEM_KEYS)}, "
                    f"got {sorted(table) if isinstance(table, dict) else table!r}"
                )
            kwargs.update(table)
        else:
            kwargs[attr] = _section(cls, getattr(cfg, attr), data[sec], sec)
    return dataclasses.replace(cfg, **kwargs).validate()


MAX_CONFIG_BYTES = 1024 * 1024


def _read_toml(path: str | Path) -> dict[str, Any]:
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_CONFIG_BYTES:
            raise ConfigError(f"{p}: {size} bytes, more than a configuration's limit of {MAX_CONFIG_BYTES}")
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"configuration file not found: {p}") from None
    except IsADirectoryError:
        raise ConfigError(f"configuration file is a folder: {p}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise ConfigError(f"{p}: not valid TOML: {e}") from None
    except RecursionError:  # tomllib recurses per nested array / inline table
        raise ConfigError(f"{p}: not valid TOML: nested too deeply") from None
    except ValueError:  # Python's int-string limit (an integer of over 4300 digits)
        raise ConfigError(f"{p}: not valid TOML: a number too long to convert") from None


def load_system_config(path: str | Path) -> SystemConfig:
    """Read a :class:`SystemConfig` from a TOML file (missing keys keep their defaults)."""
    return system_config_from_dict(_read_toml(path), str(path))


def load_config(path: str | Path) -> IntentConfig:
    """The :class:`IntentConfig` of a TOML file: its ``[intent]`` section (the
    old layout, intent keys at the top level, is read with a DeprecationWarning)."""
    return system_config_from_dict(_read_toml(path), str(path)).intent
