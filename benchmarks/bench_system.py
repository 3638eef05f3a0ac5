"""End-to-end benchmarks of the streaming system, measured in one run.

* replay_per_person_frame: every thesis recording (the repository's ``data/thesis``:
  hi_r*, handshake_r*, bow) through InteractionSystem (tracking, potential
  intent, engagement, gesture streams, behaviour), microseconds per
  person-frame, against the thesis-style Python path over the same frames
  (the per-frame scipy/scikit-learn intent step, and the numpy/scipy/
  scikit-learn/hmmlearn classification of each movement the system found).
* system_step_{1,4,16}_people: per-frame latency p50 / p99 with that many
  synthetic people in view.
* live_frame: the MediaPipe front end at the [vision] defaults + system on a
  640x480 video of one person (vision extra), per stage; ours only.
"""

from __future__ import annotations

import resource
import statistics
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
from bench_gesture import THESIS, reference_pipeline
from bench_gesture import sklearn_models as gesture_models
from bench_intent import sklearn_models as intent_models
from bench_intent import thesis_python_frame

from hri_intent import load_bundle
from hri_intent.config import SystemConfig, VisionConfig
from hri_intent.io.sources import thesis_csv_frames
from hri_intent.live.robot import RecordingRobot
from hri_intent.live.system import InteractionSystem
from hri_intent.observations import Frame, PersonObservation

RECORDINGS = [
    *(f"hi_rigth_gesture/hi_r{i}.csv" for i in range(1, 6)),
    *(f"handshake_rigth_gesture/handshake_r{i}.csv" for i in range(1, 5)),
    "bow_gesture/bow.csv",
]


def _replay(quick: bool) -> list[dict]:
    from hri_intent.io.feature_tables import (
        bundled_feature_tables_path,
        load_feature_tables,
    )

    recs = RECORDINGS[:3] if quick else RECORDINGS
    frames = {rel: list(thesis_csv_frames(THESIS / rel)) for rel in recs}
    n_pf = sum(len(f.people) for fs in frames.values() for f in fs)
    # ours, core: the streaming pipeline (potential intent, engagement, gestures) over whole recordings
    from hri_intent import _core

    arrays = {}
    for rel, fs in frames.items():
        t = np.array([f.t_s for f in fs])
        j = np.stack([f.people[0].joints if f.people else np.zeros((25, 3)) for f in fs])[:, None].copy()
        ids = np.array([[0 if f.people else -1] for f in fs], np.int32)
        arrays[rel] = (t, ids, j)
    probe = InteractionSystem(config=SystemConfig(gate="open"), robot=RecordingRobot())
    core_best = float("inf")
    for _ in range(1 if quick else 5):
        t0 = time.perf_counter()
        for t, ids, j in arrays.values():
            p = _core.Pipeline(probe.intent.model, probe.gestures.classifier, _core.PipelineConfig(gate_open=True))
            p.replay(t, ids, j)
        core_best = min(core_best, time.perf_counter() - t0)
    core_us = core_best / n_pf * 1e6
    # ours, Python: InteractionSystem (tracker, events, behaviour in Python around the core pipeline)
    movements = []
    best = float("inf")
    bundle = load_bundle()  # parsed once: loading a model is not part of the replay
    for _ in range(1 if quick else 3):
        t0 = time.perf_counter()
        movements = []
        for rel, fs in frames.items():
            s = InteractionSystem(bundle, config=SystemConfig(gate="open"), robot=RecordingRobot())
            ev = [e for f in fs for e in s.step(f)] + s.finish()
            movements.extend((rel, e) for e in ev if e["type"] == "gesture")
        best = min(best, time.perf_counter() - t0)
    ours = best / n_pf * 1e6
    # the reference: the thesis's Python per-frame intent step on every person-frame, and its
    # Python gesture classification on every movement found
    tables = load_feature_tables(bundled_feature_tables_path())
    svc, knn = intent_models(tables)
    gknn, hmms = gesture_models(load_bundle()["raw"])
    T, R = np.array([40.0, -80.0, 1000.0]), np.array([0.05, -0.1, 0.02])
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for fs in frames.values():
            for f in fs:
                for p in f.people:
                    thesis_python_frame(svc, knn, T, R, float(np.hypot(*(p.joints[2, :2] - p.joints[5, :2]))))
        for rel, fs in frames.items():
            t = np.array([f.t_s for f in fs])
            j = np.stack([f.people[0].joints if f.people else np.zeros((25, 3)) for f in fs])
            for _, e in (m for m in movements if m[0] == rel):
                sel = (t >= e["start_s"]) & (t <= e["end_s"])
                if sel.sum() >= 6:
                    reference_pipeline(t[sel], j[sel], gknn, hmms)
    ref = (time.perf_counter() - t0) / n_pf * 1e6
    what = (
        f"thesis-style Python path over the same {n_pf} person-frames "
        f"({len(frames)} recordings, {len(movements)} gestures)"
    )
    return [
        {
            "name": "replay_per_person_frame",
            "ours_us": core_us,
            "reference_us": ref,
            "ratio": ref / core_us,
            "reference": f"{what}; ours = core Pipeline.replay, {1e6 / core_us:,.0f} person-frames/s on one core",
        },
        {
            "name": "replay_python_system_per_person_frame",
            "ours_us": ours,
            "reference_us": ref,
            "ratio": ref / ours,
            "reference": f"the same; ours = InteractionSystem.step per frame (Python tracker, events, behaviour), "
            f"{1e6 / ours:,.0f} person-frames/s",
        },
    ]


def _skeleton(cx, cy, phase):
    j = np.zeros((25, 3))
    j[:9, 2] = 0.9
    j[0, :2], j[1, :2] = (cx, cy - 60), (cx, cy)
    j[2, :2], j[5, :2], j[8, :2] = (cx - 50, cy), (cx + 50, cy), (cx, cy + 150)
    j[3, :2], j[6, :2] = (cx - 60, cy + 60), (cx + 60, cy + 60)
    j[4, :2] = (cx - 60 + 40 * np.sin(phase), cy + 40 * np.cos(phase))
    j[7, :2] = (cx + 60, cy + 120)
    return j


def _latency(quick: bool) -> list[dict]:
    rows = []
    n_frames = 300 if quick else 1500
    for people in (1, 4, 16):
        s = InteractionSystem(config=SystemConfig(gate="open"), robot=RecordingRobot())
        xs = np.linspace(60, 1800, people)
        lat = []
        for i in range(n_frames):
            obs = tuple(
                PersonObservation(joints=_skeleton(x, 300 + 20 * (k % 3), i * 0.3 + k)) for k, x in enumerate(xs)
            )
            f = Frame(i / 30, (1920, 1080), obs, i)
            t0 = time.perf_counter()
            s.step(f)
            lat.append((time.perf_counter() - t0) * 1e6)
        lat = np.asarray(lat[50:])
        rows.append(
            {
                "name": f"system_step_{people}_people",
                "ours_us": float(np.median(lat)),
                "reference_us": None,
                "ratio": None,
                "reference": f"p50 per frame; p99 {np.percentile(lat, 99):.0f} us; "
                f"{people} people, 30 FPS synthetic waving",
            }
        )
    return rows


def _live(quick: bool) -> list[dict]:
    try:
        import cv2
        from skimage import data

        from hri_intent.vision import MediaPipeFrontEnd, video_frames
    except ImportError:
        return [
            {
                "name": "live_frame",
                "ours_us": None,
                "reference_us": None,
                "ratio": None,
                "reference": "skipped: the vision extra is not installed",
            }
        ]
    img = cv2.resize(cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR), (640, 480))
    n = 40 if quick else 150
    rows = []
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "v.mp4"
        w = cv2.VideoWriter(str(p), cv2.VideoWriter_fourcc(*"mp4v"), 30, (640, 480))
        for _ in range(n):
            w.write(img)
        w.release()
        for workers in (1, 2):  # the [vision] defaults (max_faces 6: face search, body detector, face tiles)
            fe = MediaPipeFrontEnd(VisionConfig(workers=workers))
            s = InteractionSystem(robot=RecordingRobot())
            sys_us = []
            t0 = time.perf_counter()
            for f in video_frames(p, front_end=fe):
                t1 = time.perf_counter()
                s.step(f)
                sys_us.append((time.perf_counter() - t1) * 1e6)
            total = (time.perf_counter() - t0) / len(sys_us) * 1e6
            ms = fe.times.per_frame_ms()
            name = "live_frame" if workers == 2 else "live_frame_one_worker"
            rows.append(
                {
                    "name": name,
                    "ours_us": total,
                    "reference_us": None,
                    "ratio": None,
                    "reference": "MediaPipe front end ([vision] defaults, "
                    f"{workers} worker{'s' if workers > 1 else ''}) + system, one person, 640x480 video, "
                    f"{1e6 / total:.1f} FPS wall; per frame: graphs {ms['graphs']:.1f} ms, "
                    f"geometry {ms['geometry']:.2f} ms, "
                    f"system {statistics.median(sys_us) / 1e3:.2f} ms",
                }
            )
            fe.close()
    rows.extend(_live_people(img, n))
    rows.append(_hand_model(img, n))
    return rows


def _hand_model(img, n: int) -> dict:
    """One run of the hand model on a raised hand's crop (vision.hand_every; the astronaut's frame, a body
    placed with its right wrist raised over her shoulder) against one run of the pose graph on the whole
    frame, in the same run: the fraction of a pose pass that a raised hand adds on the frames it is looked at."""
    import cv2
    import mediapipe as mp

    from hri_intent.vision.hands import HandReader

    rgb = np.ascontiguousarray(cv2.cvtColor(img, cv2.COLOR_BGR2RGB))
    body = np.zeros((25, 3))
    for j, xy in {2: (250, 300), 5: (390, 300), 3: (220, 250), 4: (230, 170), 1: (320, 300)}.items():
        body[j] = (*xy, 0.9)
    hands, pose = HandReader(mp), mp.solutions.pose.Pose(model_complexity=1)
    hand_us, pose_us = [], []
    for _ in range(n):
        t0 = time.perf_counter()
        hands.read(rgb, body)
        t1 = time.perf_counter()
        pose.process(rgb)
        hand_us.append((t1 - t0) * 1e6)
        pose_us.append((time.perf_counter() - t1) * 1e6)
    hands.close()
    pose.close()
    ours, ref = statistics.median(hand_us), statistics.median(pose_us)
    return {
        "name": "hand_model_per_raised_hand",
        "ours_us": ours,
        "reference_us": ref,
        "ratio": ref / ours,
        "reference": "one pose-graph run on the 640x480 frame (the hand model runs on a raised hand's crop "
        "every vision.hand_every-th frame)",
    }


def _live_people(img, n: int) -> list[dict]:
    """CPU time per frame with 1, 2, 4 and 8 people (the astronaut tiled), 2 workers: the cost of an extra person;
    the same without the body detector (its cost where it finds nobody new); and a person found only by
    the body detector (the small astronaut with her face blurred, her box given: HOG finds no portrait);
    and the cost of one run of each people detector (``_people_detectors``)."""
    import cv2

    from hri_intent.vision import MediaPipeFrontEnd

    def tiled(k: int, side: int) -> np.ndarray:  # k undistorted astronauts of side x side px on a grey 640x480 frame
        canvas = np.full((480, 640, 3), 128, np.uint8)
        tile = cv2.resize(img, (side, side))
        per_row = 640 // side
        for i in range(k):
            y, x = (i // per_row) * side + (480 - side * ((k - 1) // per_row + 1)) // 2, (i % per_row) * side
            canvas[y : y + side, x : x + side] = tile if i % 2 == 0 else tile[:, ::-1]
        return canvas

    def blurred_face_scene() -> np.ndarray:  # as tests/test_people_detector.py: one face found, one body only
        canvas = np.full((480, 640, 3), 110, np.uint8)
        canvas[180:480, 0:300] = cv2.resize(img, (300, 300))
        small = cv2.resize(img, (180, 180))
        small[20:80, 56:105] = cv2.GaussianBlur(small[20:80, 56:105], (0, 0), 3)
        canvas[300:480, 420:600] = small
        return canvas

    class FixedBoxes:  # the body detector's box around the small astronaut
        def detect(self, image):
            return [((400.0, 280.0, 620.0, 480.0), 2.0)]

    def measure(scene, max_faces, body_detector=None, **options):
        scene = np.ascontiguousarray(scene)
        fe = MediaPipeFrontEnd(VisionConfig(max_faces=max_faces, workers=2, **options), body_detector=body_detector)
        s = InteractionSystem(robot=RecordingRobot())
        c0, t0 = time.process_time(), time.perf_counter()
        found = bodies = 0
        for i in range(n):
            f = fe.process(scene, i / 30, i)
            found += sum(p.face is not None for p in f.people)
            bodies += sum(p.face is None for p in f.people)
            s.step(f)
        cpu = (time.process_time() - c0) / n * 1e6
        wall = (time.perf_counter() - t0) / n * 1e6
        fe.close()
        return cpu, wall, found / n, bodies / n

    scenes = {1: img, 2: tiled(2, 320), 4: tiled(4, 240), 8: tiled(8, 160)}
    rows, base = [], None
    for people, scene in scenes.items():
        cpu, wall, found, _ = measure(scene, max(people, 2))
        no_bodies, _, _, _ = measure(scene, max(people, 2), body_every=0)
        base = base or cpu
        rows.append(
            {
                "name": f"live_cpu_{people}_people",
                "ours_us": cpu,
                "reference_us": base,
                "ratio": cpu / base,
                "reference": f"CPU time per 640x480 frame, {people} astronaut(s) tiled ({found:.1f} faces found "
                f"per frame), 2 workers, reference = 1 person; wall {wall / 1e3:.1f} ms ({1e6 / wall:.1f} FPS)",
            }
        )
        rows.append(
            {
                "name": f"live_cpu_{people}_people_no_body_detector",
                "ours_us": no_bodies,
                "reference_us": cpu,
                "ratio": cpu / no_bodies,
                "reference": "the same without the body detector (body_every=0); "
                "reference = with it (every 10th frame)",
            }
        )
    rows.extend(_people_detectors(tiled(4, 240), 5 if n < 100 else 20))
    cpu, wall, found, bodies = measure(blurred_face_scene(), 2, body_detector=FixedBoxes())
    rows.append(
        {
            "name": "live_cpu_face_and_body_only_person",
            "ours_us": cpu,
            "reference_us": base,
            "ratio": cpu / base,
            "reference": f"CPU time per 640x480 frame, one astronaut found by her face, one (face blurred) by the "
            f"body detector ({found:.1f} faces, {bodies:.1f} bodies without a face per frame), "
            f"reference = 1 person; wall {wall / 1e3:.1f} ms ({1e6 / wall:.1f} FPS)",
        }
    )
    return rows


def _people_detectors(scene: np.ndarray, calls: int) -> list[dict]:
    """CPU time of one run of each people detector on a 640x480 frame (the front end runs them every
    body_every-th frame): OpenCV's HOG, and the face detector on tiles against it and against one
    run of the face detector on the whole frame (what every frame with several faces costs)."""
    import mediapipe as mp

    from hri_intent.vision.people_detector import FaceTilesDetector, HogPeopleDetector

    def cpu_us(f) -> float:
        f()
        c0 = time.process_time()
        for _ in range(calls):
            f()
        return (time.process_time() - c0) / calls * 1e6

    scene = np.ascontiguousarray(scene)
    rgb = np.ascontiguousarray(scene[..., ::-1])
    people = HogPeopleDetector()
    with mp.solutions.face_detection.FaceDetection(model_selection=1, min_detection_confidence=0.5) as graph:
        faces = FaceTilesDetector(graph)
        hog = cpu_us(lambda: people.detect(scene))
        tiles = cpu_us(lambda: faces.detect(scene))
        whole = cpu_us(lambda: graph.process(rgb))
    return [
        {
            "name": "people_detector_hog",
            "ours_us": hog,
            "reference_us": None,
            "ratio": None,
            "reference": "CPU time of one HOG detection, 640x480 frame, 4 astronauts tiled",
        },
        {
            "name": "people_detector_face_tiles",
            "ours_us": tiles,
            "reference_us": hog,
            "ratio": hog / tiles,
            "reference": "the face detector on the 2 x 2 tiles of the same frame; reference = HOG",
        },
        {
            "name": "people_detector_face_tiles_vs_whole",
            "ours_us": tiles,
            "reference_us": whole,
            "ratio": whole / tiles,
            "reference": "the same; reference = the face detector once on the whole frame",
        },
    ]


def run(quick: bool) -> list[dict]:
    rows = _replay(quick) + _latency(quick) + _live(quick)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    rows.append(
        {
            "name": "peak_rss_mb",
            "ours_us": None,
            "reference_us": None,
            "ratio": None,
            "reference": f"peak resident memory of the benchmark process: {peak_mb:.0f} MB",
        }
    )
    return rows
