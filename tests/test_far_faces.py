"""Far faces (vision/far_face.py): a coarse face direction from the face detector's keypoints for
faces too small for the face mesh's head pose; rendered keypoints, and scikit-image's photos
scaled down in a 640x480 frame through the whole system.

Skipped when the vision extra is missing, except when HRI_INTENT_REQUIRE_VISION=1.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

if os.environ.get("HRI_INTENT_REQUIRE_VISION") == "1":
    import cv2
    import mediapipe  # noqa: F401
else:
    cv2 = pytest.importorskip("cv2")
    pytest.importorskip("mediapipe")

from hri_intent import _core  # noqa: E402
from hri_intent.config import VisionConfig  # noqa: E402
from hri_intent.live.robot import RecordingRobot  # noqa: E402
from hri_intent.live.system import InteractionSystem  # noqa: E402
from hri_intent.vision import MediaPipeFrontEnd, camera_matrix  # noqa: E402
from hri_intent.vision.far_face import KEYPOINT_MODEL_MM, keypoint_head_pose, widened_turn  # noqa: E402

FPS = 30.0


def _angles_deg(t_m, R):
    return np.degrees(np.asarray(_core.face_direction_angles(t_m, R), float).ravel())


def _rendered_keypoints(yaw_deg, pitch_deg, t_m, K):
    """The six keypoints of KEYPOINT_MODEL_MM for a head turned by (yaw, pitch) from the camera line."""
    A = np.asarray(_core.look_at_alignment(t_m), float)
    R = A @ _core.openface_rotation(np.radians(pitch_deg), np.radians(yaw_deg), 0.0)
    X = (R @ KEYPOINT_MODEL_MM.T).T / 1000.0 + t_m
    uv = (K @ X.T).T
    return uv[:, :2] / uv[:, 2:], R


@pytest.mark.parametrize("yaw_deg,pitch_deg", [(0, 0), (15, 0), (-30, 5), (45, -10), (0, 20)])
def test_keypoint_pose_recovers_the_turn_of_rendered_keypoints(yaw_deg, pitch_deg):
    # a face 3.5 m away, 20 px-ish at 640x480: the six keypoints alone give its direction back
    K = camera_matrix((640, 480), 60.0)
    t = np.array([0.4, -0.2, 3.5])
    kp, R_true = _rendered_keypoints(yaw_deg, pitch_deg, t, K)
    R, t_est = keypoint_head_pose(kp, K)
    assert np.linalg.norm(t_est - t) < 0.05
    assert np.allclose(_angles_deg(t_est, R)[:2], _angles_deg(t, R_true)[:2], atol=1.0)


def test_the_widened_turn_multiplies_the_angle_from_the_camera_line():
    t = np.array([0.5, 0.1, 3.0])
    A = np.asarray(_core.look_at_alignment(t), float)
    R = A @ _core.openface_rotation(0.0, np.radians(12.0), 0.0)
    assert np.allclose(widened_turn(R, t, 1.0), R, atol=1e-12)
    wide = widened_turn(R, t, 1.5)
    assert np.allclose(wide @ wide.T, np.eye(3), atol=1e-9)
    assert np.degrees(np.arccos(np.clip((np.trace(A.T @ wide) - 1) / 2, -1, 1))) == pytest.approx(18.0, abs=1e-6)
    assert np.allclose(widened_turn(A, t, 1.5), A, atol=1e-9)  # looking at the camera stays so


def _small_in_frame(img_bgr, height_px: int):
    """``img_bgr`` scaled to ``height_px`` tall at the foot of a grey 640x480 frame."""
    w = height_px * img_bgr.shape[1] // img_bgr.shape[0]
    frame = np.full((480, 640, 3), 128, np.uint8)
    frame[480 - height_px :, 100 : 100 + w] = cv2.resize(img_bgr, (w, height_px), interpolation=cv2.INTER_AREA)
    return frame


def _run(frame, config: VisionConfig, seconds: float = 2.0):
    """The frames of a still, and when the system first engaged someone (s, None: never)."""
    system = InteractionSystem(robot=RecordingRobot())
    engaged_s, frames = None, []
    with MediaPipeFrontEnd(config) as fe:
        for i in range(int(seconds * FPS)):
            f = fe.process(frame, i / FPS, i)
            frames.append(f)
            for e in system.step(f):
                if e["type"] == "intent_changed" and e["intent"] and engaged_s is None:
                    engaged_s = i / FPS
    return frames, engaged_s


def _astronaut():
    from skimage import data

    return cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)


def _cameraman(mirrored: bool):
    from skimage import data

    img = cv2.cvtColor(data.camera(), cv2.COLOR_GRAY2BGR)
    return np.ascontiguousarray(img[:, ::-1]) if mirrored else img


@pytest.mark.parametrize("height_px", [80, 100])
def test_a_far_face_looking_at_the_camera_is_engaged_within_2_s(height_px):
    # the astronaut 80-100 px tall: her face mesh spans 25-31 px (the detector's box ~20 px), below
    # face_min_size_px, so only the coarse direction measures her face; she faces the camera
    frames, engaged_s = _run(_small_in_frame(_astronaut(), height_px), VisionConfig())
    faces = [p.face for f in frames for p in f.people if p.face is not None]
    assert faces and all(face.coarse for face in faces)
    assert all(face.gaze_left is None and face.gaze_right is None for face in faces)  # no eyes at that size
    assert engaged_s is not None and engaged_s <= 2.0


def test_without_far_faces_the_same_face_counts_as_not_found():
    # far_face_min_size_px at face_min_size_px: no far faces, the rule as it was (no face, no intent)
    config = VisionConfig(far_face_min_size_px=32.0)
    frames, engaged_s = _run(_small_in_frame(_astronaut(), 80), config)
    assert all(p.face is None for f in frames for p in f.people) and engaged_s is None
    frames, engaged_s = _run(_small_in_frame(_astronaut(), 80), VisionConfig(far_face_min_size_px=30.0))
    assert all(p.face is None for f in frames for p in f.people) and engaged_s is None  # below the minimum


@pytest.mark.parametrize("mirrored", [False, True])
def test_a_far_face_in_profile_reads_turned_away_and_is_not_engaged(mirrored):
    # scikit-image's cameraman 200 px tall (face ~25 px) looks aside into his camera, and his mirror image
    frames, engaged_s = _run(_small_in_frame(_cameraman(mirrored), 200), VisionConfig())
    faces = [p.face for f in frames for p in f.people if p.face is not None]
    assert faces and all(face.coarse for face in faces)
    yaws = [_angles_deg(face.head_position_m, face.head_rotation)[0] for face in faces]
    assert all(abs(y) > 45 for y in yaws)
    assert all(y > 0 for y in yaws) == mirrored  # a mirrored scene turns the other way
    assert engaged_s is None


def test_far_face_settings_are_checked():
    for bad in (0.5, -1, 11, "2"):
        with pytest.raises(ValueError, match="far_face_angle_gain"):
            VisionConfig(far_face_angle_gain=bad).validate()
    with pytest.raises(ValueError, match="far_face_min_size_px"):
        VisionConfig(far_face_min_size_px=-1).validate()


def test_the_far_face_graph_is_made_at_the_first_far_face_only():
    # a graph is memory (docs: Memory): a near face never makes the far faces' detector, a far one does
    near, far = _small_in_frame(_astronaut(), 400), _small_in_frame(_astronaut(), 80)
    with MediaPipeFrontEnd(VisionConfig(max_faces=1, workers=1)) as fe:
        for i in range(3):
            assert fe.process(near, i / FPS, i).people
        assert fe._far_faces is None
        for i in range(3, 6):
            fe.process(far, i / FPS, i)
        assert fe._far_faces is not None
