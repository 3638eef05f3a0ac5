"""Your own landmarks into the potential-intent detector.

A person is a face (head position in metres and rotation in the camera frame,
optional eye vectors) and 25 BODY_25 joints in pixels. The detector needs no
camera and no extra: bring the output of your own face and pose estimators.

    python examples/own_landmarks.py
"""

import numpy as np

from hri_intent import PersonObservation, PotentialIntentDetector, face_from_openface
from hri_intent.config import FusionConfig, IntentConfig


def body_facing_camera() -> np.ndarray:
    """BODY_25 joints (x px, y px, confidence) of an upright person facing the camera; (0, 0, 0) = missing."""
    joints = np.zeros((25, 3))
    joints[0] = [320, 140, 0.9]  # nose
    joints[1] = [320, 200, 0.9]  # neck
    joints[2] = [270, 200, 0.9]  # right shoulder: on the image's left when facing the camera
    joints[5] = [370, 200, 0.9]  # left shoulder
    joints[8] = [320, 350, 0.9]  # mid hip
    return joints


def main() -> None:
    detector = PotentialIntentDetector()  # the shipped model bundle, default mode
    # A face 1 m in front of the camera, turned slightly: OpenFace 2's pose_T (mm) and pose_R (rad).
    face = face_from_openface(pose_T_mm=[30, -60, 1000], pose_R_rad=[0.05, -0.1, 0.0])
    joints = body_facing_camera()

    (with_face,) = detector.score([PersonObservation(face=face, joints=joints)])
    print(
        f"face and body: potential_intent={with_face.potential_intent} fused={with_face.fused:.2f} "
        f"gaze={with_face.gaze:.2f} head={with_face.head:.2f} posture={with_face.posture:.2f}"
    )

    # No face: the person was not seen facing the camera. By default posture alone gives no potential intent.
    (no_face,) = detector.score([PersonObservation(face=None, joints=joints)])
    print(f"body only, default: potential_intent={no_face.potential_intent}")

    # A source without any face channel (a body tracker alone) says so: the fused score is then
    # the weighted mean of what was measured, here the posture.
    body_only = PotentialIntentDetector(config=IntentConfig(fusion=FusionConfig(missing="renormalize")))
    (renorm,) = body_only.score([PersonObservation(face=None, joints=joints)])
    print(f"body only, no face channel: potential_intent={renorm.potential_intent} fused={renorm.fused:.2f}")


if __name__ == "__main__":
    main()
