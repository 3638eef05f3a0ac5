"""hri_intent: visual intention of interaction for HRI.

Potential intent from eye gaze, head pose and posture (thesis Sec. 3.3),
greeting gestures (Sec. 3.4) and the robot loop (Ch. 4), with a C++17/Eigen
core; see README.md.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import _core  # noqa: F401  (the low-level kernels: hri_intent._core)
from ._config_base import deprecated_aliases
from ._version import __version__
from .bundle import BundleError, default_bundle_path, load_bundle, save_bundle
from .config import (
    BehaviourConfig,
    ConfigError,
    EngagementConfig,
    FusionConfig,
    IntentConfig,
    SystemConfig,
    VisionConfig,
    load_config,
    load_system_config,
)
from .detector import IntentResult, PotentialIntentDetector
from .gestures import GestureConfig, GestureDetector, GestureEvent
from .io import Recording, open_source, read_thesis_recording
from .live import (
    Behaviour,
    CallbackRobot,
    ConsoleRobot,
    InteractionSystem,
    RecordingRobot,
    Robot,
)
from .observations import (
    FaceObservation,
    Frame,
    FrameSource,
    PersonObservation,
    RecordingError,
    face_from_openface,
)

__all__ = [
    "__version__",
    "Behaviour",
    "BehaviourConfig",
    "CallbackRobot",
    "ConsoleRobot",
    "EngagementConfig",
    "FusionConfig",
    "Frame",
    "FrameSource",
    "GestureConfig",
    "GestureDetector",
    "GestureEvent",
    "InteractionSystem",
    "RecordingRobot",
    "Robot",
    "SystemConfig",
    "open_source",
    "BundleError",
    "ConfigError",
    "FaceObservation",
    "IntentConfig",
    "IntentResult",
    "PersonObservation",
    "PotentialIntentDetector",
    "Recording",
    "RecordingError",
    "default_bundle_path",
    "face_from_openface",
    "load_bundle",
    "load_config",
    "load_system_config",
    "VisionConfig",
    "read_thesis_recording",
    "save_bundle",
]

_aliases = deprecated_aliases(__name__, {"GestureSettings": GestureConfig})

if not TYPE_CHECKING:  # hidden from type checkers, which would take any misspelt name for it

    def __getattr__(name: str):
        # hri_intent.synth (so named in the README until it moved) still works, with a warning
        if name == "synth":
            import warnings

            from .evaluation import synth

            warnings.warn(
                "hri_intent.synth is deprecated: use hri_intent.evaluation.synth", DeprecationWarning, stacklevel=2
            )
            return synth
        return _aliases(name)
