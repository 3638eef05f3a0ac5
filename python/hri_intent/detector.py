"""The potential-intent detector: per person, three modality scores fused
into one (thesis Sec. 3.3), computed in the C++ core.

Missing data (documented fallback): a modality that cannot be measured (no
face, a shoulder not found, head behind the camera, NaN) is reported as NaN
with its bit cleared in ``measured``; the fusion then follows
``config.fusion.missing``: ``"face_required"`` (default, safe) scores gaze
and head 0 without a face and needs the face's own score to reach the
threshold, so a person without a face (posture alone) never has potential
intent; ``"renormalize"`` takes the weighted mean of the measured modalities
(posture alone can give intent: state it for a source with no face channel,
``IntentConfig(fusion=FusionConfig(missing="renormalize"))``); ``"zero"``
scores the missing ones 0. A person with nothing measured gets
``fused = NaN`` and ``potential_intent = False``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import _core
from .bundle import BundleError, load_bundle
from .config import IntentConfig
from .observations import FaceObservation, PersonObservation, face_from_openface

__all__ = [
    "FaceObservation",
    "PersonObservation",
    "IntentResult",
    "PotentialIntentDetector",
    "face_from_openface",
    "observation_arrays",
    "results_from_arrays",
]


@dataclass(frozen=True)
class IntentResult:
    gaze: float  # score in [0, 1], NaN if not measured
    head: float
    posture: float
    fused: float
    potential_intent: bool
    measured: frozenset[str] = field(default_factory=frozenset)  # subset of {"gaze", "head", "posture"}
    gaze_distance_m: float = float("nan")


def _measured(bits: int) -> frozenset[str]:
    names = []
    if bits & _core.MEASURED_GAZE:
        names.append("gaze")
    if bits & _core.MEASURED_HEAD:
        names.append("head")
    if bits & _core.MEASURED_POSTURE:
        names.append("posture")
    return frozenset(names)


class PotentialIntentDetector:
    """Scores people from a model bundle and a configuration.

    Parameters
    ----------
    bundle : path, dict or None
        A model bundle (JSON file or its loaded dict); None: the shipped one.
    config : IntentConfig or None
        The ``[intent]`` section (validated here); None: the defaults.

    >>> det = PotentialIntentDetector()            # shipped bundle, default config
    >>> det = PotentialIntentDetector(config=IntentConfig.thesis())
    """

    def __init__(self, bundle: str | Path | dict | None = None, config: IntentConfig | None = None):
        b = bundle if isinstance(bundle, dict) else load_bundle(bundle)
        self.config = (config or IntentConfig()).validate()
        rep, feat = self.config.head_pose.representation, self.config.posture.feature
        if rep not in b["head_pose"]:
            raise BundleError(
                f"the bundle has no head-pose model for representation {rep!r} (has {sorted(b['head_pose'])})"
            )
        if feat not in b["posture"]:
            raise BundleError(f"the bundle has no posture model for feature {feat!r} (has {sorted(b['posture'])})")
        f = self.config.fusion
        self.gaze_threshold_m = b["gaze_threshold_m"]
        self.intent_threshold = b["intent_threshold"] if f.threshold is None else float(f.threshold)
        self.bundle = b
        # The configuration's strings are the core enums' names (checked by validate above).
        self.model = _core.IntentModel(
            head_classifier=b["head_pose"][rep],
            head_representation=_core.HeadRepresentation.__members__[rep],
            alignment=_core.Alignment.__members__[self.config.head_pose.alignment],
            posture_classifier=b["posture"][feat],
            posture_feature=_core.PostureFeature.__members__[feat],
            gaze_threshold_m=self.gaze_threshold_m,
            use_eye_gaze=self.config.gaze.use_eye_gaze,
            eye_gaze_max_distance_m=self.config.gaze.eye_max_distance_m,
            min_joint_confidence=self.config.posture.min_joint_confidence,
            eye_aside_rad=math.radians(self.config.gaze.eye_aside_deg),
            eye_contact_width_rad=math.radians(self.config.gaze.eye_contact_width_deg),
            head_grid_step_rad=self.config.head_pose.grid_step_rad,
            gaze_plane_max_distance_m=self.config.gaze.plane_max_distance_m,
            fusion=_core.FusionConfig(
                w_gaze=f.w_gaze,
                w_posture=f.w_posture,
                w_head=f.w_head,
                threshold=self.intent_threshold,
                missing=_core.MissingPolicy.__members__[f.missing],
            ),
        )

    def score_features(
        self, head_features: np.ndarray, gaze_distance_m: np.ndarray, posture_feature: np.ndarray
    ) -> dict[str, np.ndarray]:
        """Batch scores from features: head (n, 3) rad, gaze distance (n,) m, posture (n,). NaN = not measured."""
        head = np.atleast_2d(np.asarray(head_features, dtype=float))
        return self.model.score_features(
            head, np.atleast_1d(np.asarray(gaze_distance_m, float)), np.atleast_1d(np.asarray(posture_feature, float))
        )

    def score_arrays(self, people: _core.PeopleBatch) -> dict[str, np.ndarray]:
        """One frame, n people, as arrays (see :func:`observation_arrays` and _core.IntentModel.score_people)."""
        return self.model.score_people(people)

    def score(self, people: Sequence[PersonObservation]) -> list[IntentResult]:
        """Score every person of one frame."""
        r = self.score_arrays(observation_arrays(people))
        return results_from_arrays(r, len(people))


def observation_arrays(people: Sequence[PersonObservation]) -> _core.PeopleBatch:
    """One frame's people as the core's batch (absent values are placeholders with their flag cleared)."""
    n = len(people)
    face_present = np.zeros(n, bool)
    body_present = np.zeros(n, bool)
    eyes_valid = np.zeros(n, bool)
    pos = np.zeros((n, 3))
    pos[:, 2] = 1.0
    rot = np.tile(np.eye(3), (n, 1, 1))
    gl = np.zeros((n, 3))
    gr = np.zeros((n, 3))
    joints = np.zeros((n, 25, 3))
    for i, person in enumerate(people):
        if person.face is not None:
            face_present[i] = True
            pos[i] = np.asarray(person.face.head_position_m, float).reshape(3)
            rot[i] = np.asarray(person.face.head_rotation, float).reshape(3, 3)
            if person.face.gaze_left is not None and person.face.gaze_right is not None:
                gl[i] = np.asarray(person.face.gaze_left, float).reshape(3)
                gr[i] = np.asarray(person.face.gaze_right, float).reshape(3)
                eyes_valid[i] = bool(
                    np.all(np.isfinite(gl[i]))
                    and np.all(np.isfinite(gr[i]))
                    and np.linalg.norm(gl[i]) > 0
                    and np.linalg.norm(gr[i]) > 0
                )
        if person.joints is not None:
            j = np.asarray(person.joints, float)
            if j.shape != (25, 3):
                raise ValueError(f"person {i}: joints must have shape (25, 3) (BODY_25), got {j.shape}")
            body_present[i] = True
            joints[i] = j
    return _core.PeopleBatch(
        face_present=face_present,
        head_position_m=pos,
        head_rotation=rot,
        gaze_left=gl,
        gaze_right=gr,
        eyes_valid=eyes_valid,
        joints=joints,
        body_present=body_present,
    )


def results_from_arrays(r: dict, n: int) -> list[IntentResult]:
    gd = r.get("gaze_distance_m")
    return [
        IntentResult(
            float(r["gaze"][i]),
            float(r["head"][i]),
            float(r["posture"][i]),
            float(r["fused"][i]),
            bool(r["potential_intent"][i]),
            _measured(int(r["measured"][i])),
            float(gd[i]) if gd is not None else float("nan"),
        )
        for i in range(n)
    ]
