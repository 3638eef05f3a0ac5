"""The MediaPipe front end (vision extra): landmark mapping, head pose, gaze,
and a real photo (skimage's astronaut) through the whole system.

Skipped when the vision extra is missing, except when
HRI_INTENT_REQUIRE_VISION=1 (tools/run_tests.sh and CI set it): then a
missing extra is a failure, not a skip.
"""

from __future__ import annotations

import itertools
import json
import os
from contextlib import closing

import numpy as np
import pytest

if os.environ.get("HRI_INTENT_REQUIRE_VISION") == "1":
    import cv2
    import mediapipe  # noqa: F401
else:
    cv2 = pytest.importorskip("cv2")
    pytest.importorskip("mediapipe")

from hri_intent import _core  # noqa: E402
from hri_intent.config import ConfigError, SystemConfig, VisionConfig  # noqa: E402
from hri_intent.live.robot import RecordingRobot  # noqa: E402
from hri_intent.live.system import InteractionSystem  # noqa: E402
from hri_intent.vision import (  # noqa: E402
    FACE_MODEL_MM,
    MediaPipeFrontEnd,
    camera_matrix,
    eye_gaze,
    head_pose_from_points,
    load_camera_calib,
    to_body25,
    video_frames,
)
from hri_intent.vision.geometry import EYE_RADIUS_MM  # noqa: E402


def test_mediapipe_to_body25_mapping():
    lm = np.column_stack([np.arange(33) * 10.0 + 5, np.arange(33) * 5.0 + 3])
    vis = np.ones(33)
    vis[25] = 0.2  # left knee not visible
    b = to_body25(lm, vis, (640, 480))
    assert np.allclose(b[0, :2], lm[0]) and np.allclose(b[2, :2], lm[12]) and np.allclose(b[5, :2], lm[11])
    assert np.allclose(b[4, :2], lm[16]) and np.allclose(b[7, :2], lm[15])  # subject's right wrist = landmark 16
    assert np.allclose(b[1, :2], (lm[11] + lm[12]) / 2) and np.allclose(b[8, :2], (lm[23] + lm[24]) / 2)
    assert np.allclose(b[15, :2], lm[5]) and np.allclose(b[18, :2], lm[7])
    assert np.all(b[13] == 0) and np.all(b[20] == 0) and np.all(b[23] == 0)  # invisible / no MediaPipe landmark
    lm[16] = (700, 10)  # outside the image: missing
    assert np.all(to_body25(lm, vis, (640, 480))[4] == 0)


def _project(R, t_m, K):
    X = (R @ FACE_MODEL_MM.T).T / 1000.0 + t_m
    uv = (K @ X.T).T
    return uv[:, :2] / uv[:, 2:]


@pytest.mark.parametrize("angles_deg", [(0, 0, 0), (10, -20, 5), (-15, 30, -10), (25, 5, 0)])
def test_solvepnp_recovers_a_known_head_pose(angles_deg):
    K = camera_matrix((640, 480), 60.0)
    R = np.asarray(_core.openface_rotation(*np.radians(angles_deg)))
    t = np.array([0.1, -0.05, 1.2])
    R_est, t_est = head_pose_from_points(_project(R, t, K), K)
    err = np.degrees(np.linalg.norm(_core.matrix_to_axis_angle(R_est.T @ R)))
    assert err < 2.0 and np.allclose(t_est, t, atol=0.01)


# One eye in the head frame (mm; x to the image right of a frontal face, y down, z backward), written
# out: the subject's right eye has its outer corner on the image left, 30 mm across, 10 mm further back
# and 2 mm higher than the inner one; its centre 7.5 mm behind and 1 mm above the corners' midpoint.
_RIGHT_EYE_MM = {
    "outer": np.array([-45.0, -1.0, 10.0]),
    "inner": np.array([-15.0, 1.0, 0.0]),
    "centre": np.array([-30.0, -1.0, 12.5]),
}
_LEFT_EYE_MM = {k: v * [-1, 1, 1] for k, v in _RIGHT_EYE_MM.items()}


def _eye_landmarks(R, head_mm, eye_dir, K, side="right", lid_open_mm=9.0):
    """One eye's 2D landmarks (image-left corner, image-right corner, lids, iris; px) for a head at
    ``head_mm`` (camera frame, mm) turned by R, the eye looking along ``eye_dir`` (camera frame)."""
    eye = _RIGHT_EYE_MM if side == "right" else _LEFT_EYE_MM
    t = np.asarray(head_mm, float)
    centre = t + R @ eye["centre"]
    e = np.asarray(eye_dir, float) / np.linalg.norm(eye_dir)
    iris = centre + EYE_RADIUS_MM * e
    mid = t + R @ ((eye["outer"] + eye["inner"]) / 2)
    lift = R.T @ (iris - mid)  # the lids ride with the eye: open around the iris whatever its height
    up, down = mid + R @ [0, lift[1] - lid_open_mm / 2, 0], mid + R @ [0, lift[1] + lid_open_mm / 2, 0]
    left, right = (eye["outer"], eye["inner"]) if side == "right" else (eye["inner"], eye["outer"])
    pts = [t + R @ left, t + R @ right, up, down, iris]
    uv = (K @ np.array(pts).T).T
    return list(uv[:, :2] / uv[:, 2:])


def _degrees_between(u, v):
    return float(np.degrees(np.arccos(np.clip(np.dot(u, v) / np.linalg.norm(u) / np.linalg.norm(v), -1, 1))))


@pytest.mark.parametrize(
    "head_deg,where_mm",
    [
        ((0, 0, 0), (0, 0, 1500)),
        ((25, 0, 0), (-400, -390, 1800)),
        ((-10, 30, 0), (300, 100, 1200)),
        ((5, -20, 8), (0, 200, 2500)),
        ((0, -60, 0), (-700, 0, 1400)),
    ],
)
@pytest.mark.parametrize("look", ["camera", "up_left", "down"])
@pytest.mark.parametrize("side", ["right", "left"])
def test_eye_gaze_recovers_the_direction_of_a_projected_eye(head_deg, where_mm, look, side):
    K = np.array([[600.0, 0, 330], [0, 450.0, 235], [0, 0, 1]])  # fx != fy, principal point off centre
    R = np.asarray(_core.openface_rotation(*np.radians(head_deg)))
    m = np.asarray(where_mm, float)
    to_camera = -m / np.linalg.norm(m)
    e = {"camera": to_camera, "up_left": to_camera + [0.25, -0.2, 0], "down": to_camera + [0, 0.35, 0]}[look]
    g = eye_gaze(*_eye_landmarks(R, m, e, K, side), R, K, side)
    assert _degrees_between(g, e) < 1e-4  # exact up to arccos rounding


def test_an_eye_turned_up_under_a_head_bent_down_looks_at_the_camera():
    # as COCO 328's boy: head bent 35 degrees down, eyes up on the camera. The lids follow
    # the eye, so the iris sits mid-opening; only the corners tell the eye's turn.
    K = camera_matrix((640, 480), 60.0)
    R = np.asarray(_core.openface_rotation(*np.radians((35, 0, 0))))
    m = np.array([-400.0, -390, 1800])
    for side in ("right", "left"):
        g = eye_gaze(*_eye_landmarks(R, m, -m, K, side), R, K, side)
        assert _degrees_between(g, -m) < 1e-4
    assert _degrees_between(-R[:, 2], -m) > 25  # the face itself points well below the camera


def test_eye_gaze_of_a_closed_narrow_degenerate_or_unmeasured_eye_is_nan():
    K = camera_matrix((640, 480), 60.0)
    R, m = np.eye(3), np.array([0.0, 0, 1500])
    eye = _eye_landmarks(R, m, -m, K)
    width_px = float(np.linalg.norm(eye[1] - eye[0]))
    assert np.all(np.isfinite(eye_gaze(*eye, R, K, "right", min_width_px=width_px - 0.1)))
    assert np.all(np.isnan(eye_gaze(*eye, R, K, "right", min_width_px=width_px + 0.1)))  # too narrow to measure
    assert np.all(np.isnan(eye_gaze(*_eye_landmarks(R, m, -m, K, lid_open_mm=2.0), R, K, "right")))  # closed
    assert np.all(np.isnan(eye_gaze(eye[0], eye[0], *eye[2:], R, K, "right")))  # corners on one point
    for k in range(5):  # a landmark the mesh did not give
        bad = [v.copy() for v in eye]
        bad[k][1] = np.nan
        assert np.all(np.isnan(eye_gaze(*bad, R, K, "right")))
    edge_on = np.asarray(_core.openface_rotation(0, np.radians(72), 0))  # the right eye's corner line seen end-on
    assert np.all(np.isnan(eye_gaze(*_eye_landmarks(R, m, -m, K), edge_on, K, "right")))


def test_an_iris_off_the_eyeball_gives_a_gaze_across_the_line_of_sight():
    K = camera_matrix((640, 480), 60.0)
    R, m = np.eye(3), np.array([0.0, 0, 1500])
    a, b, up, down, iris = _eye_landmarks(R, m, -m, K)
    g = eye_gaze(a, b, up, down, iris + [15.0, 0], R, K, "right")  # 15 px right of the eye: no point of the sphere
    ray = np.linalg.inv(K) @ [*(iris + [15.0, 0]), 1.0]
    assert np.all(np.isfinite(g)) and 80 < _degrees_between(g, -ray) < 100 and g[0] > 0.9


def test_camera_calibration_files(tmp_path):
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    (tmp_path / "c.json").write_text(json.dumps({"camera_matrix": K.tolist()}))
    assert np.allclose(load_camera_calib(tmp_path / "c.json"), K)
    fs = cv2.FileStorage(str(tmp_path / "c.yaml"), cv2.FILE_STORAGE_WRITE)
    fs.write("camera_matrix", K)
    fs.release()
    assert np.allclose(load_camera_calib(tmp_path / "c.yaml"), K)
    (tmp_path / "bad.json").write_text(json.dumps({"camera_matrix": [[0, 0, 0]] * 3}))
    from hri_intent.observations import RecordingError

    with pytest.raises(RecordingError, match="positive focal"):
        load_camera_calib(tmp_path / "bad.json")


@pytest.fixture(scope="module")
def astronaut_videos(tmp_path_factory):
    from skimage import data

    img = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    out = tmp_path_factory.mktemp("astro")
    paths = {}
    # "close": a person close to the camera, her face 45 % of the frame's height, the body cut at the shoulders
    close = cv2.resize(img[27:256, 72:377], (640, 480), interpolation=cv2.INTER_CUBIC)
    for name, im in (
        ("photo", img),
        ("mirror", np.ascontiguousarray(img[:, ::-1])),
        ("no_face", np.ascontiguousarray(img[200:])),
        ("close", close),
    ):
        p = out / f"{name}.mp4"
        w = cv2.VideoWriter(str(p), cv2.VideoWriter_fourcc(*"mp4v"), 15, (im.shape[1], im.shape[0]))
        for _ in range(45):  # 3 s
            w.write(im)
        w.release()
        paths[name] = p
    return paths


@pytest.mark.parametrize("name", ["photo", "mirror"])
def test_astronaut_one_frontal_person_engaged_after_the_hysteresis(astronaut_videos, name):
    frames = list(video_frames(astronaut_videos[name], front_end=MediaPipeFrontEnd(VisionConfig(max_faces=2))))
    assert len(frames) == 45
    for f in frames[5:]:
        assert len(f.people) == 1
        p = f.people[0]
        assert p.face is not None and p.joints[2, 2] > 0 and p.joints[5, 2] > 0  # face and both shoulders
        yaw, pitch, roll = np.degrees(_core.face_direction_angles(p.face.head_position_m, p.face.head_rotation))
        assert abs(yaw) < 10 and abs(pitch) < 12 and abs(roll) < 10  # frontal
        assert 0.3 < p.face.head_position_m[2] < 1.5  # a person about an arm's length away
    s = InteractionSystem(robot=RecordingRobot())
    events = [e for f in frames for e in s.step(f)]
    changed = [e for e in events if e["type"] == "intent_changed"]
    assert len(changed) == 1 and changed[0]["intent"] is True
    assert 0.9 <= changed[0]["t"] <= 1.5  # engage_after_s = 1 s of held evidence


def test_astronaut_close_to_the_camera_engaged_on_her_face(astronaut_videos):
    # a face filling half the frame, the shoulders at its bottom corners: still one person, frontal,
    # nearer than in the photo (~0.4 m), engaged after the hysteresis
    frames = list(video_frames(astronaut_videos["close"], front_end=MediaPipeFrontEnd(VisionConfig(max_faces=2))))
    for f in frames[5:]:
        assert len(f.people) == 1 and f.people[0].face is not None
        p = f.people[0]
        yaw, pitch, _ = np.degrees(_core.face_direction_angles(p.face.head_position_m, p.face.head_rotation))
        assert abs(yaw) < 10 and abs(pitch) < 12
        assert 0.1 < p.face.head_position_m[2] < 0.5
    s = InteractionSystem(robot=RecordingRobot())
    events = [e for f in frames for e in s.step(f)]
    changed = [e for e in events if e["type"] == "intent_changed"]
    assert len(changed) == 1 and changed[0]["intent"] is True and 0.9 <= changed[0]["t"] <= 1.5
    assert s.people[changed[0]["person"]].intent.fused > 0.8


def test_astronaut_face_cropped_away_uses_the_fallback(astronaut_videos):
    # Documented limit (README): MediaPipe's pose detector finds a body from
    # its face, so with the face cropped away the built-in front end sees
    # nobody, and nobody gets potential intent (never a guess). A face-less
    # body from OpenPose takes the posture-only fallback instead.
    frames = list(video_frames(astronaut_videos["no_face"], front_end=MediaPipeFrontEnd()))
    assert len(frames) == 45 and all(len(f.people) == 0 for f in frames)
    s = InteractionSystem(robot=RecordingRobot())
    assert [e for f in frames for e in s.step(f)] == [] and s.finish() == []


def test_a_body_without_a_face_scores_posture_only_where_the_source_has_no_faces():
    import dataclasses

    from hri_intent.config import IntentConfig
    from hri_intent.detector import PotentialIntentDetector
    from hri_intent.observations import PersonObservation

    j = np.zeros((25, 3))
    j[[1, 2, 5, 8], :] = [[320, 200, 0.9], [270, 200, 0.9], [370, 200, 0.9], [320, 350, 0.9]]
    person = [PersonObservation(joints=j)]
    r = PotentialIntentDetector().score(person)[0]  # by default a face is required: posture alone is not intent
    assert r.measured == frozenset({"posture"}) and not r.potential_intent and r.fused < r.posture
    c = IntentConfig()
    faceless = dataclasses.replace(c, fusion=dataclasses.replace(c.fusion, missing="renormalize"))
    r = PotentialIntentDetector(config=faceless).score(person)[0]
    assert r.measured == frozenset({"posture"}) and r.fused == pytest.approx(r.posture)


def test_run_cli_on_a_video(astronaut_videos, tmp_path, capsys):
    from hri_intent.cli import main

    ev = tmp_path / "ev.jsonl"
    assert (
        main(
            [
                "run",
                "--source",
                str(astronaut_videos["photo"]),
                "--events",
                str(ev),
                "--no-progress",
                "--save-video",
                str(tmp_path / "out.mp4"),
            ]
        )
        == 0
    )
    events = [json.loads(x) for x in ev.read_text().splitlines()]
    assert [e["type"] for e in events][:2] == ["person_appeared", "intent_changed"]
    cap = cv2.VideoCapture(str(tmp_path / "out.mp4"))
    n = 0
    while cap.read()[0]:
        n += 1
    assert n == 45


def test_two_people_side_by_side_get_two_stable_ids():
    from skimage import data

    img = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    two = np.ascontiguousarray(np.hstack([img, img[:, ::-1]]))  # 1024x512, two faces
    fe = MediaPipeFrontEnd(VisionConfig(max_faces=2))
    s = InteractionSystem(robot=RecordingRobot())
    events = []
    for i in range(24):
        f = fe.process(two, i / 15, i)
        events += s.step(f)
        if i >= 3:
            assert len(f.people) == 2 and all(p.face is not None for p in f.people)
            assert f.people[0].joints[1, 0] < 512 < f.people[1].joints[1, 0]  # each body from its own crop
    assert [e["person"] for e in events if e["type"] == "person_appeared"] == [0, 1]
    assert sorted(e["person"] for e in events if e["type"] == "intent_changed" and e["intent"]) == [0, 1]
    assert not any(e["type"] == "person_left" for e in events)


def test_workers_run_one_frame_side_by_side_and_change_nothing(astronaut_videos):
    """--workers 1 and 2: the same frames, people and events (each graph sees its frames in the same order)."""
    runs = []
    for workers in (1, 2):
        fe = MediaPipeFrontEnd(VisionConfig(max_faces=1, workers=workers))
        try:
            frames = list(video_frames(astronaut_videos["photo"], front_end=fe))
        finally:
            fe.close()
        assert [f.index for f in frames] == list(range(45)) and fe.times.frames == 45
        s = InteractionSystem(robot=RecordingRobot())
        events = [e for f in frames for e in s.step(f)] + s.finish()
        runs.append((np.array([p.joints for f in frames for p in f.people]), events))
    assert np.array_equal(runs[0][0], runs[1][0])
    assert runs[0][1] == runs[1][1] and any(e["type"] == "intent_changed" and e["intent"] for e in runs[0][1])


def test_live_source_drops_frames_instead_of_queueing(astronaut_videos):
    # A stream read by the grabber thread (a video file stands in for the
    # camera): when processing is slower than the stream, frames are dropped
    # and counted; a stream that stops is an error, after its frames.
    from hri_intent.observations import RecordingError, SourceStats
    from hri_intent.vision import camera_frames

    stats, frames = SourceStats(), []
    with pytest.raises(RecordingError, match="stopped delivering frames"):
        for f in camera_frames(
            str(astronaut_videos["photo"]), stats=stats, front_end=MediaPipeFrontEnd(VisionConfig(max_faces=1))
        ):
            frames.append(f)
    assert 1 <= len(frames) == stats.frames <= 45
    assert stats.frames + stats.dropped <= 45 and stats.dropped >= 1
    assert all(np.diff([f.t_s for f in frames]) > 0)


def test_image_folder_source(tmp_path):
    from skimage import data

    from hri_intent.io.sources import open_source
    from hri_intent.observations import SourceStats

    img = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    for i in range(4):
        cv2.imwrite(str(tmp_path / f"img_{i:03d}.png"), img)
    (tmp_path / "img_004.png").write_bytes(b"not a png")
    stats = SourceStats()
    frames = list(open_source(tmp_path, fps=10, stats=stats, vision=VisionConfig(max_faces=1)))
    assert [f.t_s for f in frames] == [0.0, 0.1, 0.2, 0.3] and len(stats.skipped) == 1
    assert all(len(f.people) == 1 for f in frames[1:])


def test_saved_video_keeps_the_sources_rate(tmp_path):
    from skimage import data

    from hri_intent.cli import main

    img = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    src = tmp_path / "src.mp4"
    w = cv2.VideoWriter(str(src), cv2.VideoWriter_fourcc(*"mp4v"), 25, (img.shape[1], img.shape[0]))
    for _ in range(40):
        w.write(img)
    w.release()
    assert (
        main(
            [
                "run",
                "--source",
                str(src),
                "--events",
                str(tmp_path / "ev.jsonl"),
                "--no-progress",
                "--robot",
                "none",
                "--save-video",
                str(tmp_path / "out.mp4"),
            ]
        )
        == 0
    )
    cap = cv2.VideoCapture(str(tmp_path / "out.mp4"))
    assert cap.get(cv2.CAP_PROP_FPS) == pytest.approx(25.0)
    assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == 40


# ---------------------------------------------------------------- the lighter settings (issue 16)


def _astronaut_bgr():
    from skimage import data

    return cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)


def _angles_deg(face):
    return np.degrees(_core.face_direction_angles(face.head_position_m, face.head_rotation))


def test_face_mesh_without_iris_gives_no_eye_gaze_and_the_head_direction_instead():
    from hri_intent.detector import PotentialIntentDetector

    img = _astronaut_bgr()
    with MediaPipeFrontEnd(VisionConfig(max_faces=1, refine_landmarks=False)) as fe:
        frames = [fe.process(img, i / 15, i) for i in range(24)]
    det = PotentialIntentDetector()
    for f in frames[4:]:
        p = f.people[0]
        assert p.face is not None and p.face.gaze_left is None and p.face.gaze_right is None
        yaw, pitch, roll = _angles_deg(p.face)
        assert abs(yaw) < 10 and abs(pitch) < 12  # still frontal
        r = det.score(f.people)[0]
        assert "gaze" in r.measured  # the gaze is measured ... along the head's forward direction
        x, y, d, hits = _core.gaze_point(p.face.head_position_m, _core.face_forward(p.face.head_rotation))
        assert hits and r.gaze_distance_m == pytest.approx(d, abs=1e-12)
    s = InteractionSystem(robot=RecordingRobot())
    changed = [e for f in frames for e in s.step(f) if e["type"] == "intent_changed"]
    assert len(changed) == 1 and changed[0]["intent"] is True


def test_eye_vectors_only_for_eyes_wide_enough_and_they_look_at_the_camera():
    # the astronaut looks into the camera: her eye vectors point at it (within 12 degrees),
    # the frames say the eyes were checked; eyes narrower than eye_min_width_px give none
    img = _astronaut_bgr()
    with MediaPipeFrontEnd(VisionConfig(max_faces=1)) as fe:
        f = fe.process(img, 0.0, 0)
    face = f.people[0].face
    assert f.eyes_checked and face.gaze_left is not None
    to_camera = -face.head_position_m / np.linalg.norm(face.head_position_m)
    mean = face.gaze_left + face.gaze_right
    assert np.degrees(np.arccos(mean @ to_camera / np.linalg.norm(mean))) < 12
    x, y, d, hits = _core.gaze_point(face.head_position_m, mean)
    assert hits and d < 0.37  # she counts as looking (the shipped gaze threshold)
    with MediaPipeFrontEnd(VisionConfig(max_faces=1, eye_min_width_px=200)) as fe:
        face = fe.process(img, 0.0, 0).people[0].face
    assert face is not None and face.gaze_left is None and face.gaze_right is None
    with pytest.raises(ValueError, match="eye_min_width_px"):
        MediaPipeFrontEnd(VisionConfig(eye_min_width_px=-1))


def test_faces_too_small_to_measure_give_no_head_pose_and_count_against_intent():
    # the astronaut's face mesh spans ~170 px: measured by default; with face_min_size_px and
    # far_face_min_size_px above that she is still a person (her body), without a face: no potential
    # intent on a source that sees faces
    img = _astronaut_bgr()
    with MediaPipeFrontEnd(VisionConfig(max_faces=1)) as fe:
        assert fe.process(img, 0.0, 0).people[0].face is not None
    with MediaPipeFrontEnd(VisionConfig(max_faces=1, face_min_size_px=999, far_face_min_size_px=999)) as fe:
        frames = [fe.process(img, i / 15, i) for i in range(30)]
    assert all(len(f.people) == 1 and f.people[0].face is None and f.people[0].joints is not None for f in frames)
    s = InteractionSystem(robot=RecordingRobot())
    assert not [e for f in frames for e in s.step(f) if e["type"] == "intent_changed"]
    for bad in (-1, 1000, True, "24"):
        with pytest.raises(ValueError, match="face_min_size_px"):
            MediaPipeFrontEnd(VisionConfig(face_min_size_px=bad))


def test_a_mirrored_face_gives_mirrored_measurements():
    # the mesh on each face and on its mirror image, averaged: the astronaut and her mirror
    # image read the same distance and pitch, opposite yaw, and mirrored eye vectors
    img = _astronaut_bgr()
    flip = np.diag([-1.0, 1.0, 1.0])  # x -> -x in the camera frame (the principal point is the centre)
    faces = []
    for image in (img, np.ascontiguousarray(img[:, ::-1])):
        with MediaPipeFrontEnd(VisionConfig(max_faces=1)) as fe:
            faces.append(fe.process(image, 0.0, 0).people[0].face)
    a, b = faces
    assert np.allclose(flip @ a.head_position_m, b.head_position_m, atol=1e-3)
    assert np.allclose(flip @ a.head_rotation @ flip, b.head_rotation, atol=1e-3)
    assert np.allclose(flip @ a.gaze_left, b.gaze_right, atol=1e-3) and np.allclose(
        flip @ a.gaze_right, b.gaze_left, atol=1e-3
    )
    with MediaPipeFrontEnd(VisionConfig(max_faces=1, mirror_mesh=False)) as fe:  # MediaPipe alone is not symmetric
        c = fe.process(np.ascontiguousarray(img[:, ::-1]), 0.0, 0).people[0].face
    assert not np.allclose(flip @ a.head_rotation @ flip, c.head_rotation, atol=1e-3)


def test_a_mirror_mesh_on_another_face_is_not_averaged_in():
    # two faces in view: each mesh looks for one, so the mirror's may take the other one;
    # then the face's own points are kept (never a face made up between the two)
    from hri_intent.vision.front_end import _same_face

    face = np.zeros((478, 2))
    face[:, 0] = np.linspace(300, 360, 478)  # a face 60 px wide
    face[1] = (330, 200)
    assert _same_face(face, face + [5.0, 2.0]) and not _same_face(face, face + [150.0, 0.0])
    assert not _same_face(face, None)
    head = _astronaut_bgr()[0:260, 100:330]  # her head, 230 px wide
    other = cv2.resize(head, None, fx=0.9, fy=0.9)[:, ::-1]  # a second, smaller head, mirrored
    canvas = np.full((280, 520, 3), 128, np.uint8)
    canvas[10:270, 10:240], canvas[10:244, 270:477] = head, other
    K = camera_matrix((520, 280), 60.0)
    with MediaPipeFrontEnd(VisionConfig(max_faces=1)) as fe:
        face = next(p.face for p in fe.process(canvas, 0.0, 0).people if p.face is not None)
    u = (K @ face.head_position_m)[0] / face.head_position_m[2]
    assert 60 < u < 200 or 310 < u < 440  # on one of the two heads (between them at about 255 without the check)


def test_symmetrized_averages_each_point_with_its_mirror_partner():
    from hri_intent.vision.front_end import symmetrized

    pts = np.arange(478 * 2, dtype=float).reshape(478, 2)
    of_mirror = pts + 10.0
    out = symmetrized(pts, of_mirror)
    assert np.allclose(out[33], (pts[33] + of_mirror[263]) / 2) and np.allclose(
        out[263], (pts[263] + of_mirror[33]) / 2
    )
    assert np.allclose(out[1], pts[1] + 5) and np.allclose(out[468], (pts[468] + of_mirror[473]) / 2)
    assert np.array_equal(out[10], pts[10])  # a point not used is the face's own
    no_iris = symmetrized(pts[:468], of_mirror[:468])
    assert no_iris.shape == (468, 2) and np.allclose(no_iris[33], (pts[33] + of_mirror[263]) / 2)


def test_head_joints_of_a_mesh_without_iris_put_the_eyes_between_their_corners():
    from hri_intent.vision.front_end import head_joints_from_mesh

    pts = np.arange(468 * 2, dtype=float).reshape(468, 2)
    j = head_joints_from_mesh(pts)
    assert np.allclose(j[15, :2], (pts[33] + pts[133]) / 2) and np.allclose(j[16, :2], (pts[362] + pts[263]) / 2)
    assert np.allclose(j[[0, 17, 18], :2], pts[[1, 234, 454]]) and np.all(j[[0, 15, 16, 17, 18], 2] == 0.9)
    full = np.vstack([pts, np.full((10, 2), -1.0)])  # 478 points: the iris centres are the eyes
    assert np.allclose(head_joints_from_mesh(full)[[15, 16], :2], -1.0)


def _panning(n: int, step_px: float = 3.0):
    img = cv2.resize(_astronaut_bgr(), (640, 480))
    return [
        cv2.warpAffine(img, np.float32([[1, 0, step_px * i], [0, 1, 0]]), (640, 480), borderMode=cv2.BORDER_REPLICATE)
        for i in range(n)
    ]


def test_pose_every_second_frame_holds_the_body_between():
    frames = _panning(16)
    # MediaPipe's smoothing keeps the photo's guessed arms down: a raised hand would run the pose every frame
    with MediaPipeFrontEnd(VisionConfig(max_faces=1, pose_every=2, pose_smoothing=True)) as fe:
        pose = fe._poses[0]
        calls = [0]
        run = pose.process

        def counted(rgb):
            calls[0] += 1
            return run(rgb)

        pose.process = counted
        out = [fe.process(img, i / 30, i) for i, img in enumerate(frames)]
    assert calls[0] == 8  # frames 0, 2, ..., 14
    bodies = [f.people[0].joints for f in out]
    faces = [f.people[0].face.head_position_m for f in out]
    for i in range(1, 16, 2):  # odd frames: the body of the frame before, exactly; the face measured anew
        assert np.array_equal(bodies[i], bodies[i - 1])
        assert not np.array_equal(faces[i], faces[i - 1])
    for i in range(2, 16, 2):  # pose frames: the body follows the person (3 px per frame to the right)
        assert bodies[i][1, 0] > bodies[i - 1][1, 0]


def test_a_held_body_stays_only_with_the_same_person_slots():
    from hri_intent.vision.front_end import _same_slots

    a, b = (0, 0, 100, 100), (300, 0, 400, 100)
    assert _same_slots(None, None)  # the one-person path both times
    assert not _same_slots(None, [a, b]) and not _same_slots([a, b], None)
    assert _same_slots([a, b], [(10, 5, 110, 105), b])  # a face box moved a little: the same person
    assert not _same_slots([a, b], [(80, 0, 180, 100), b])  # its centre left the old box: somebody else
    assert not _same_slots([a, b], [a, b, (500, 0, 600, 100)])


def test_the_lighter_settings_do_not_depend_on_workers():
    frames = _panning(12)
    runs = []
    for workers in (1, 2):
        with MediaPipeFrontEnd(VisionConfig(max_faces=2, workers=workers, refine_landmarks=False, pose_every=2)) as fe:
            out = [fe.process(img, i / 30, i) for i, img in enumerate(frames)]
        runs.append(
            (
                np.array([p.joints for f in out for p in f.people]),
                np.array([p.face.head_position_m for f in out for p in f.people]),
            )
        )
    assert len(runs[0][0]) == 12
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])


def _one_and_two_astronauts():
    one = cv2.resize(_astronaut_bgr(), (320, 320))
    single = np.full((480, 640, 3), 128, np.uint8)
    single[160:, :320] = one
    double = single.copy()
    double[160:, 320:] = one[:, ::-1]
    return single, double


def test_the_face_detector_runs_every_third_frame_for_one_face_and_finds_a_second_within_three():
    # one astronaut for 4 frames, then two side by side: while one face is seen the detector runs on
    # frames 0, 3, 6 beside the graphs, its boxes used from the next frame on, so the face that
    # appears at frame 4 (just after a search) is used at frame 7; with two faces, on every frame
    from hri_intent.vision import front_end

    single, double = _one_and_two_astronauts()
    frames = [single] * 4 + [double] * 8
    runs = []
    for workers in (1, 2):
        with MediaPipeFrontEnd(VisionConfig(max_faces=2, workers=workers)) as fe:
            detector, ran = fe._detector, []
            run = detector.process
            detector.process = lambda rgb, ran=ran, run=run: (ran.append(fe._n), run(rgb))[1]
            out = [fe.process(img, i / 30, i) for i, img in enumerate(frames)]
        # the first frame waits for its run (its boxes also serve frame 1), then the schedule
        assert front_end._FACE_SEARCH_EVERY == 3 and ran == [0, 3, 6, 7, 8, 9, 10, 11]
        assert [sum(p.face is not None for p in f.people) for f in out] == [1] * 7 + [2] * 5
        runs.append([(p.joints, p.face.head_position_m) for f in out for p in f.people])
    assert all(np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]) for a, b in zip(*runs))


def test_a_scene_cut_keeps_nothing_of_the_frame_before():
    # pose_every 2 holds a body on every other frame, but not across a cut: the photo that follows
    # (here the two astronauts on a dark ground) gets its own face search and its own poses at once
    single, double = _one_and_two_astronauts()
    dark = np.where(double == 128, 20, double).astype(np.uint8)
    with MediaPipeFrontEnd(VisionConfig(max_faces=2, pose_every=2)) as fe:
        out = [fe.process(img, i / 30, i) for i, img in enumerate([single] * 3 + [dark] * 3)]
        assert fe._bodies is not None and fe._bodies.slots == []
    assert [len(f.people) for f in out] == [1, 1, 1, 2, 2, 2]  # frame 3 is a held frame but for the cut
    assert sorted(int(p.joints[1, 0] // 320) for p in out[3].people) == [0, 1]  # a neck in each half
    from hri_intent.vision.scene import scene_signature

    assert np.array_equal(out[3].scene, scene_signature(dark))  # handed to the tracker, not computed again


def _small_astronaut(height_px: int, contrast: float = 1.0):
    """The astronaut's head and shoulders ``height_px`` tall at the foot of a grey 640x480 frame."""
    img = cv2.resize(_astronaut_bgr(), (height_px, height_px), interpolation=cv2.INTER_AREA).astype(float)
    frame = np.full((480, 640, 3), 128, np.uint8)
    frame[480 - height_px :, 100 : 100 + height_px] = np.clip(128 + contrast * (img - 128), 0, 255).astype(np.uint8)
    return frame


@pytest.mark.parametrize("height_px,contrast", [(80, 1.0), (120, 0.3)])
def test_a_small_or_dim_person_is_found_at_the_default_pose_confidence(height_px, contrast):
    # MediaPipe's own default (0.5) loses her; the front end's 0.3 finds her body
    img = _small_astronaut(height_px, contrast)
    for conf, found in ((0.3, True), (0.5, False)):
        with MediaPipeFrontEnd(VisionConfig(max_faces=1, pose_min_confidence=conf)) as fe:
            bodies = [p.joints for p in fe.process(img, 0.0, 0).people if p.joints is not None]
        assert bool(bodies) is found, conf
    assert VisionConfig().pose_min_confidence == 0.3


def test_a_skeleton_on_no_person_gives_no_intent_and_no_gesture():
    # the pose model at 0.3 puts a skeleton on scikit-image's logo (a snake): without a
    # face it never gets potential intent, and a still makes no gesture even with the gate open
    from skimage import data

    logo = np.ascontiguousarray(cv2.cvtColor(data.logo()[..., :3], cv2.COLOR_RGB2BGR))
    with MediaPipeFrontEnd(VisionConfig(max_faces=1)) as fe:
        frames = [fe.process(logo, i / 30, i) for i in range(90)]
    assert sum(p.joints is not None for f in frames for p in f.people) > 60  # the phantom skeleton
    assert all(p.face is None for f in frames for p in f.people)
    for gate in ("intent", "open"):  # (the open gate lets every person gesture: its intent_changed says "gate_open")
        s = InteractionSystem(robot=RecordingRobot(), config=SystemConfig(gate=gate))
        events = [e for f in frames for e in s.step(f)]
        assert not [e for e in events if e["type"] == "gesture"], gate
        assert not [e for e in events if e["type"] == "intent_changed" and e["state"] != "gate_open"], gate


def test_front_end_rejects_bad_light_settings():
    with pytest.raises(ValueError, match="pose_every"):
        MediaPipeFrontEnd(VisionConfig(pose_every=5))
    with pytest.raises(ValueError, match="pose_every"):
        MediaPipeFrontEnd(VisionConfig(pose_every=0))
    for bad in (0, 1, 1.5, True, "0.3"):
        with pytest.raises(ValueError, match="pose_min_confidence"):
            MediaPipeFrontEnd(VisionConfig(pose_min_confidence=bad))


def test_ros_sources_make_the_front_end_with_every_vision_option():
    from hri_intent.ros.images import make_front_end

    with make_front_end(VisionConfig(max_faces=2, workers=2, refine_landmarks=False, pose_every=2)) as fe:
        assert isinstance(fe, MediaPipeFrontEnd) and fe._pool is not None  # two workers: one front end, two threads
        assert (fe.refine_landmarks, fe.pose_every, fe.max_faces) == (False, 2, 2)


def test_the_front_end_runs_on_its_vision_config():
    cfg = VisionConfig(
        max_faces=3,
        workers=1,
        fov_deg=80.0,
        refine_landmarks=False,
        pose_every=3,
        body_every=0,
        eye_min_width_px=12.0,
        face_min_size_px=20.0,
        mirror_mesh=False,
        pose_min_confidence=0.4,
        face_tiles=False,
    )
    with MediaPipeFrontEnd(cfg) as fe:
        assert fe.config is cfg and fe._pool is None and fe._bodies is None and not fe._mirror_meshes
        assert (
            fe.max_faces,
            fe.fov_deg,
            fe.refine_landmarks,
            fe.pose_every,
            fe.eye_min_width_px,
            fe.face_min_size_px,
            fe.mirror_mesh,
            fe.pose_min_confidence,
        ) == (3, 80.0, False, 3, 12.0, 20.0, False, 0.4)
        assert np.allclose(fe.intrinsics((640, 480)), camera_matrix((640, 480), 80.0))
    with MediaPipeFrontEnd() as fe:
        assert fe.config == VisionConfig() and fe._pool is not None  # the [vision] defaults: 2 workers
    with pytest.raises(ConfigError, match=r"vision.max_faces must be an integer in 1\.\.8, got 9"):
        MediaPipeFrontEnd(VisionConfig(max_faces=9))


def test_the_front_end_s_old_keywords_keep_working_with_a_deprecation_warning(astronaut_videos):
    with pytest.deprecated_call(match=r"MediaPipeFrontEnd\(max_people=, pose_every=\) is deprecated"):
        fe = MediaPipeFrontEnd(VisionConfig(workers=1), max_people=3, pose_every=3)
    with fe:
        assert fe.config == VisionConfig(max_faces=3, workers=1, pose_every=3)
        with pytest.deprecated_call(match="use max_faces"):
            assert fe.max_people == 3
    with pytest.raises(TypeError, match="unexpected keyword arguments"):
        MediaPipeFrontEnd(max_persons=3)
    with pytest.deprecated_call(), closing(video_frames(astronaut_videos["photo"], max_people=1)) as source:
        frames = list(itertools.islice(source, 3))  # the sources pass the old keywords on to the front end
    assert len(frames) == 3 and all(len(f.people) == 1 for f in frames)


def _four_astronauts() -> np.ndarray:
    from skimage import data

    frame = np.full((480, 640, 3), 90, np.uint8)
    small = cv2.resize(cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR), (160, 160))
    for k in range(4):
        frame[160:320, 160 * k : 160 * (k + 1)] = small
    return frame


def test_low_memory_poses_the_followed_bodies_on_one_graph_and_finds_them_all():
    # four small astronauts side by side: faces too small for the whole-frame face detector, the body
    # detector finds them; vision.low_memory follows them all on one static-mode pose graph
    import argparse

    from hri_intent.cli import run
    from hri_intent.cli.run import system_config_from_args

    p = argparse.ArgumentParser()
    run._add_run_arguments(p)
    assert system_config_from_args(p.parse_args(["--low-memory"])).vision.low_memory
    assert not system_config_from_args(p.parse_args([])).vision.low_memory
    frame = _four_astronauts()
    with MediaPipeFrontEnd(VisionConfig(low_memory=True)) as fe:
        people = [fe.process(frame, i / 30, i).people for i in range(12)]
        assert len(fe._body_poses) == 1 and fe._body_pose(5) is fe._body_poses[0]
    assert len([q for q in people[-1] if q.joints is not None]) == 4
    with MediaPipeFrontEnd(VisionConfig(workers=1)) as fe:
        assert fe._body_pose(1) is not fe._body_pose(0)  # the defaults: a tracking graph per followed body
        assert fe._face_finder._graph.graph is fe._detector.graph  # tiles and frames: one face detector graph
