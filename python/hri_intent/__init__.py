"""hri_intent: visual intention of interaction for HRI.

Potential intent from eye gaze, head pose and posture (thesis Sec. 3.3),
greeting gestures (Sec. 3.4) and the robot loop (Ch. 4), with a C++17/Eigen
core; see README.md.
"""

from __future__ import annotations

__version__ = "0.1.0"

from . import _core  # noqa: E402, F401  (the low-level kernels: hri_intent._core)
from .bundle import BundleError, default_bundle_path, load_bundle, save_bundle  # noqa: E402
from .config import ConfigError, IntentConfig, load_config  # noqa: E402
from .detector import (  # noqa: E402
    FaceObservation,
    IntentResult,
    PersonObservation,
    PotentialIntentDetector,
    face_from_openface,
)
from .recordings import Recording, RecordingError, read_thesis_recording  # noqa: E402
from .engagement import EngagementConfig  # noqa: E402
from .gestures import GestureDetector, GestureEvent, GestureSettings  # noqa: E402
from .robot import Behaviour, BehaviourConfig, CallbackRobot, ConsoleRobot, RecordingRobot, Robot  # noqa: E402
from .sources import Frame, open_source  # noqa: E402
from .system import InteractionSystem, SystemConfig  # noqa: E402

__all__ = [
    "__version__",
    "Behaviour",
    "BehaviourConfig",
    "CallbackRobot",
    "ConsoleRobot",
    "EngagementConfig",
    "Frame",
    "GestureDetector",
    "GestureEvent",
    "GestureSettings",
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
    "read_thesis_recording",
    "save_bundle",
]
