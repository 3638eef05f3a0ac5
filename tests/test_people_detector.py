"""People found by their bodies (``hri_intent.vision.people_detector``): OpenCV's
HOG people detector on a drawn figure, the bookkeeping of followed bodies, and
the front end on skimage's astronaut pasted small with her face blurred (the
face detector misses her; only the body detector finds her): she becomes a
person with a body and no face, which counts against intent."""

from __future__ import annotations

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from hri_intent.vision.config import VisionConfig  # noqa: E402
from hri_intent.vision.people_detector import (  # noqa: E402
    BodySlots,
    FaceTilesDetector,
    HogPeopleDetector,
    body_box_of_face,
    face_tiles,
    fits_face,
    overlap_of_smaller,
    pose_crop,
    same_person,
    skeleton_box,
    suppress_overlaps,
)


def figure(height_px: int, x: int = 320, size=(640, 480), bg=200, fg=40) -> tuple[np.ndarray, tuple]:
    """A dark standing figure (head, torso, arms, legs; 8 head heights tall) on a light background, and its box."""
    W, H = size
    img = np.full((H, W, 3), bg, np.uint8)
    top, u = (H - height_px) // 2, height_px / 8
    c = (fg, fg, fg)
    cv2.circle(img, (x, int(top + u / 2)), int(u / 2), c, -1)
    cv2.rectangle(img, (int(x - 0.9 * u), int(top + 1.1 * u)), (int(x + 0.9 * u), int(top + 4.2 * u)), c, -1)
    for side in (-1, 1):
        cv2.line(
            img,
            (int(x + side * 0.9 * u), int(top + 1.3 * u)),
            (int(x + side * 1.2 * u), int(top + 4.3 * u)),
            c,
            int(0.45 * u),
        )
        cv2.line(
            img,
            (int(x + side * 0.4 * u), int(top + 4.2 * u)),
            (int(x + side * 0.5 * u), int(top + 8 * u)),
            c,
            int(0.6 * u),
        )
    return img, (x - 1.5 * u, top, x + 1.5 * u, top + height_px)


def iou(a, b) -> float:
    w, h = min(a[2], b[2]) - max(a[0], b[0]), min(a[3], b[3]) - max(a[1], b[1])
    inter = max(w, 0) * max(h, 0)
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)


@pytest.mark.parametrize("height", [160, 240])
def test_hog_finds_a_standing_figure_once_and_nothing_on_a_blank_frame(height):
    det = HogPeopleDetector()
    img, box = figure(height)
    found = det.detect(img)
    assert len(found) == 1  # nested scales suppressed to one box
    ((b, score),) = found
    assert score > 1.0 and iou(b, box) > 0.3 and b[0] < 320 < b[2]  # HOG's box has a margin around the body
    assert det.detect(np.full((480, 640, 3), 200, np.uint8)) == []
    # the frame is scaled to 512 wide first: the same scene at twice the size, the box at twice the size
    big = det.detect(cv2.resize(img, (1280, 960)))
    assert len(big) == 1 and iou(big[0][0], tuple(2 * v for v in b)) > 0.7


def test_hog_bad_input_is_a_one_line_error():
    det = HogPeopleDetector()
    for bad in (None, np.zeros((10, 10), np.uint8), np.zeros((0, 5, 3), np.uint8)):
        with pytest.raises(ValueError, match="expected a BGR image"):
            det.detect(bad)
    assert det.detect(np.zeros((60, 40, 3), np.uint8)) == []  # smaller than the 64 x 128 window: nobody
    with pytest.raises(ValueError, match="width_px"):
        HogPeopleDetector(width_px=10)


def test_overlaps_are_suppressed_best_first():
    boxes = [((0, 0, 100, 200), 1.0), ((10, 10, 90, 190), 2.0), ((200, 0, 300, 200), 0.5), ((50, 0, 150, 200), 0.9)]
    kept = suppress_overlaps(boxes)
    # the inner box (score 2) wins over the one that holds it; half-overlapping boxes (0.5 shared) both stay
    assert [s for _, s in kept] == [2.0, 0.9, 0.5]
    assert (
        overlap_of_smaller((0, 0, 10, 10), (0, 0, 100, 100)) == 1.0
        and overlap_of_smaller((0, 0, 1, 1), (2, 2, 3, 3)) == 0.0
    )


def body(cx, cy=200.0, bw=80.0):
    j = np.zeros((25, 3))
    j[0] = (cx, cy - 50, 0.9)
    j[1] = (cx, cy, 0.9)
    j[2], j[5] = (cx - bw / 2, cy, 0.9), (cx + bw / 2, cy, 0.9)
    j[8] = (cx, cy + 120, 0.9)
    j[11], j[14] = (cx - 20, cy + 250, 0.9), (cx + 20, cy + 250, 0.9)
    return j


def test_skeleton_box_and_pose_crop():
    b = skeleton_box(body(320), (640, 480))
    # joints span x 280..360, y 150..450: a quarter more each way, half the width more above, clipped to the frame
    assert b == pytest.approx((260.0, 150 - 75 - 40, 380.0, 480.0))
    assert skeleton_box(np.zeros((25, 3)), (640, 480)) is None
    c = pose_crop((300, 100, 340, 400), (640, 480))  # a thin box is widened to 0.6 of its height
    assert c == (230, 100, 410, 400)
    assert pose_crop((0, 0, 5, 5), (640, 480)) is None


def test_followed_bodies_nearest_first_never_two_on_one_body():
    slots = BodySlots(max_bodies=2, every=5)
    far, near, nearer = (100, 100, 150, 250), (300, 50, 400, 350), (500, 0, 620, 420)
    face_person = (290, 40, 410, 360)  # a person found through a face, on the `near` body
    slots.add_detections([(far, 3.0), (near, 2.0), (nearer, 1.0)], others=[face_person])
    assert [s.box for s in slots.slots] == [nearer, far]  # `near` is the face's person already; tallest first
    assert [s.graph for s in slots.slots] == [0, 1]
    # next frame: the first body's pose is lost, the second turns out to be on the body of a face's person
    b = body(125)
    kept = slots.update([None, b], others=[b.copy()], image_size=(640, 480))
    assert kept == [False, False] and slots.slots == []
    # their graphs are reused by the next bodies, lowest first
    slots.add_detections([(far, 1.0)], others=[])
    assert [s.graph for s in slots.slots] == [0]
    kept = slots.update([body(125)], others=[body(400)], image_size=(640, 480))
    assert kept == [True] and slots.slots[0].box == skeleton_box(body(125), (640, 480))
    with pytest.raises(ValueError, match="one per slot"):
        slots.update([], others=[], image_size=(640, 480))
    followed = slots.slots[0].box  # 445 px tall
    slots.add_detections([(nearer, 1.0), (near, 1.0)], others=[])
    assert [s.box for s in slots.slots] == [followed, nearer]  # the 300 px `near` is left out
    # a taller detection displaces the shortest followed body once all slots are taken; its graph is freed
    tallest = (400, 0, 480, 480)
    slots.add_detections([(tallest, 0.7)], others=[])
    assert [s.box for s in slots.slots] == [tallest, followed] and [s.graph for s in slots.slots] == [1, 0]


def test_bodies_below_faces_only_fill_free_slots():
    slots = BodySlots(max_bodies=3, every=5)
    body_a, face_person = (100, 100, 160, 300), (400, 50, 480, 300)
    below = [
        ((90, 80, 170, 480), (120, 90, 140, 110)),  # on body_a: skipped
        ((300, 40, 380, 480), (330, 50, 350, 70)),  # free: added although taller than body_a
        ((410, 40, 470, 480), (430, 50, 450, 70)),  # on the person found through a face: skipped
        ((500, 60, 560, 480), (520, 70, 540, 90)),  # no slot left
        ((580, 60, 630, 480), (595, 70, 615, 90)),  # no slot left
    ]
    slots.add_detections([(body_a, 2.0)], others=[face_person], below_faces=below)
    assert [s.box for s in slots.slots] == [body_a, below[1][0], below[3][0]] and [s.graph for s in slots.slots] == [
        0,
        1,
        2,
    ]
    assert [s.face for s in slots.slots] == [None, below[1][1], below[3][1]]
    # once followed they rank by height as every body: a taller body the people detector finds displaces
    # the shortest (body_a); a body below a face never displaces one
    tall = (200, 0, 260, 470)
    slots.add_detections([(tall, 1.0)], others=[], below_faces=[((580, 0, 640, 480), (600, 10, 620, 30))])
    assert [s.box for s in slots.slots] == [tall, below[1][0], below[3][0]]


def test_a_body_below_a_face_is_followed_only_while_it_fits_that_face():
    slots = BodySlots(max_bodies=4, every=5)
    # body(cx) has its nose at (cx, 150), shoulders 80 px apart, neck to mid-hip 120 px; faces 30 px. The
    # faces are as old as the detection, so the first skeleton's head may be up to 2 face sizes off the face
    # (a walk): one face on the nose, one 45 px beside it, one 100 px above it (the pose model in that crop
    # took someone else), one for a skeleton without head joints
    on_face, beside, off_face, headless = (
        (305, 135, 335, 165),
        (380, 135, 410, 165),
        (105, 20, 135, 50),
        (505, 135, 535, 165),
    )
    slots.add_detections(
        [],
        others=[],
        below_faces=[
            ((250, 100, 390, 480), on_face),
            ((330, 100, 470, 480), beside),
            ((50, 40, 190, 480), off_face),
            ((450, 100, 590, 480), headless),
        ],
    )
    no_head = body(520)
    no_head[0] = 0
    kept = slots.update([body(320), body(350), body(120), no_head], others=[], image_size=(640, 480))
    assert kept == [True, True, False, False]
    slots.update([body(320), None], others=[], image_size=(640, 480))
    # from then on the face follows the head: a step of 10 px is kept, a head that jumps 100 px is dropped
    assert slots.update([body(330)], others=[], image_size=(640, 480)) == [True]
    assert slots.slots[0].face == pytest.approx((315, 135, 345, 165))
    headless_now = body(335)
    headless_now[0] = 0  # the head joints under the visibility threshold for a frame: kept, the face stays
    assert slots.update([headless_now], others=[], image_size=(640, 480)) == [True]
    assert slots.slots[0].face == pytest.approx((315, 135, 345, 165))
    assert slots.update([body(430)], others=[], image_size=(640, 480)) == [False] and slots.slots == []
    # the freed graphs go to the next bodies; a body found by the people detector needs no face
    slots.add_detections([((450, 100, 590, 480), 1.0)], others=[])
    assert slots.update([no_head], others=[], image_size=(640, 480)) == [True] and slots.slots[0].face is None


def test_a_skeleton_fits_a_face_by_its_head_and_its_scale():
    face = (305, 135, 335, 165)  # 30 px: shoulders up to 120 px, neck to mid-hip up to 150 px
    assert fits_face(body(320), face)
    assert not fits_face(body(320, bw=130), face)  # shoulders 4.3 face widths: two people's shoulders
    long_arm = body(320)
    long_arm[3], long_arm[4] = (250, 260, 0.9), (200, 420, 0.9)  # forearm 168 px: on the person in front
    assert not fits_face(long_arm, face)
    long_arm[3] = 0  # no elbow: shoulder to wrist, 281 px, is checked instead
    assert not fits_face(long_arm, face)
    far_neck = body(320)
    far_neck[0] = (320, 80, 0.9)  # nose 120 px above the neck: a head on someone else's body
    assert not fits_face(far_neck, (305, 65, 335, 95))
    assert fits_face(body(320), (330, 160, 360, 190))  # the nose outside the box, inside it grown by half its size
    assert not fits_face(body(320), (370, 135, 400, 165)) and fits_face(body(320), (370, 135, 400, 165), grow=2.0)
    no_head = body(320)
    no_head[0] = 0
    assert not fits_face(no_head, face) and fits_face(no_head, face, head_required=False)
    assert not fits_face(np.zeros((25, 3)), face) and not fits_face(body(320), (305, 135, 305, 165))


def test_same_person_by_shoulders_or_box_overlap():
    a = body(320)
    assert same_person(a, a + [3.0, 3.0, 0.0], (640, 480))
    assert not same_person(a, body(420), (640, 480))  # side by side (a hug, a crowd): two people
    no_shoulders = a.copy()
    no_shoulders[[2, 5]] = 0
    moved = no_shoulders + [3.0, 3.0, 0.0]  # without shoulders: by the overlap of the skeletons' boxes
    assert same_person(no_shoulders, moved, (640, 480)) and not same_person(no_shoulders, body(400), (640, 480))


# ---------------------------------------------------------------- the front end, with MediaPipe


class FixedBoxes:
    """A people detector that always reports the same boxes (stands for HOG, which finds no portrait)."""

    def __init__(self, boxes):
        self.boxes, self.frames = boxes, 0

    def detect(self, image_bgr):
        self.frames += 1
        return list(self.boxes)


@pytest.fixture(scope="module")
def two_astronauts():
    """640x480: skimage's astronaut large on the left (her face found by the face
    detector) and small on the right with her face blurred (180 px, face ~50
    px: the face detector misses it)."""
    from skimage import data

    ast = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    img = np.full((480, 640, 3), 110, np.uint8)
    img[180:480, 0:300] = cv2.resize(ast, (300, 300), interpolation=cv2.INTER_AREA)
    small = cv2.resize(ast, (180, 180), interpolation=cv2.INTER_AREA)
    y0, y1, x0, x1 = (int(v * 180 / 512) for v in (60, 220, 160, 300))  # her head
    small[y0:y1, x0:x1] = cv2.GaussianBlur(small[y0:y1, x0:x1], (0, 0), 3)
    img[300:480, 420:600] = small
    return img


def _frames(img, n, **options):
    pytest.importorskip("mediapipe")
    from hri_intent.vision.front_end import MediaPipeFrontEnd

    det = FixedBoxes([((400.0, 280.0, 620.0, 480.0), 2.0)])  # around the small astronaut
    with MediaPipeFrontEnd(VisionConfig(max_faces=2, face_tiles=False, **options), body_detector=det) as fe:
        frames = [fe.process(img, i / 15, i) for i in range(n)]
    return frames, det


def test_a_body_without_a_face_is_a_person_that_never_gets_intent(two_astronauts):
    from hri_intent.live.robot import RecordingRobot
    from hri_intent.live.system import InteractionSystem, SystemConfig

    frames, det = _frames(two_astronauts, 22, body_every=5, workers=1)
    assert det.frames == 5  # frames 0, 5, 10, 15, 20
    counts = [len(f.people) for f in frames]
    assert counts[:5] == [1] * 5 and set(counts[5:]) == {2}  # the boxes of frame 0 are used from frame 5 on
    for f in frames[5:]:
        big, small = sorted(f.people, key=lambda p: p.joints[1, 0])
        assert big.face is not None and small.face is None
        assert 420 < small.joints[1, 0] < 600 and small.joints[2, 2] > 0 and small.joints[5, 2] > 0  # neck, shoulders
    system = InteractionSystem(config=SystemConfig(), robot=RecordingRobot())
    events = [e for f in frames for e in system.step(f)]
    appeared = [e["person"] for e in events if e["type"] == "person_appeared"]
    engaged = [e["person"] for e in events if e["type"] == "intent_changed" and e["intent"]]
    assert len(appeared) == 2 and engaged == [appeared[0]]  # the face engages; the body alone never does
    st = system.people[appeared[1]]
    assert st.face is None and st.intent is not None and not st.intent.potential_intent
    assert not ({"gaze", "head"} & st.intent.measured)  # no face: gaze and head count as not facing (face_required)
    # without the body detector she is not found at all
    alone, _ = _frames(two_astronauts, 6, body_every=0, workers=1)
    assert [len(f.people) for f in alone] == [1] * 6


def test_the_body_detector_gives_the_same_people_whatever_the_workers(two_astronauts):
    one, _ = _frames(two_astronauts, 12, body_every=4, workers=1)
    two, _ = _frames(two_astronauts, 12, body_every=4, workers=2)
    for a, b in zip(one, two):
        assert len(a.people) == len(b.people)
        for p, q in zip(a.people, b.people):
            np.testing.assert_array_equal(p.joints, q.joints)
            assert (p.face is None) == (q.face is None)
    assert len(one[-1].people) == 2


def test_body_slot_pose_graphs_run_without_landmark_smoothing(monkeypatch):
    # a body slot's graph passes from body to body: MediaPipe's landmark filter would carry the last
    # body's joints and visibilities onto the next; the face slots' graphs keep one person and smooth
    import mediapipe as mp

    from hri_intent.vision import MediaPipeFrontEnd

    made = []

    class RecordingPose:
        def __init__(self, **options):
            made.append(options)

        def close(self):
            pass

    monkeypatch.setattr(mp.solutions.pose, "Pose", RecordingPose)
    for smoothing in (True, False):  # vision.pose_smoothing: the face slots' graphs only (off by default)
        made.clear()
        with MediaPipeFrontEnd(VisionConfig(max_faces=2, pose_smoothing=smoothing)) as fe:
            fe._slot(0)
            fe._body_pose(0)
            fe._body_pose(1)
        assert [m["smooth_landmarks"] for m in made] == [smoothing, False, False]
        assert all(m["min_detection_confidence"] == 0.3 and not m["static_image_mode"] for m in made)
    assert VisionConfig().pose_smoothing is False


@pytest.mark.parametrize(
    "size,grid",
    [
        ((640, 480), (2, 2)),
        ((1280, 720), (4, 2)),
        ((480, 640), (2, 2)),
        ((1920, 1080), (4, 3)),
        ((3840, 2160), (4, 4)),
        ((641, 479), (2, 2)),
        ((100, 80), (2, 2)),
    ],
)
def test_face_tiles_cover_the_frame_with_overlapping_tiles(size, grid):
    W, H = size
    tiles = face_tiles(W, H)
    assert len(tiles) == grid[0] * grid[1]
    covered = np.zeros((H, W), int)
    for x0, y0, x1, y1 in tiles:
        assert 0 <= x0 < x1 <= W and 0 <= y0 < y1 <= H
        assert max(x1 - x0, y1 - y0) < 0.75 * max(W, H)  # every tile shows faces larger than the whole frame does
        covered[y0:y1, x0:x1] += 1
    assert covered.min() >= 1  # no gap
    for spans in ({(x0, x1) for x0, _, x1, _ in tiles}, {(y0, y1) for _, y0, _, y1 in tiles}):
        spans = sorted(spans)
        assert spans[0][0] == 0 and spans[-1][1] in (W, H)
        for (a0, a1), (b0, _b1) in zip(spans, spans[1:]):
            assert (a1 - b0) == pytest.approx(0.25 * (a1 - a0), abs=1.5)  # neighbours share a quarter of a tile


def test_body_box_of_a_face_lies_below_it_and_is_clipped():
    assert body_box_of_face((300, 100, 340, 150), (640, 480)) == (250.0, 75.0, 390.0, 480.0)  # 8 faces: cut at 480
    assert body_box_of_face((10, 100, 50, 150), (640, 480))[0] == 0.0  # cut at the left
    assert body_box_of_face((600, 100, 640, 150), (640, 480))[2] == 640.0  # and at the right
    assert body_box_of_face((300, 10, 320, 35), (640, 480)) == (275.0, 0.0, 345.0, 210.0)  # cut at the top


class _SquareFinder:
    """A stand-in for MediaPipe's face detector: 'faces' are the white squares in its image, a square
    cut by the image's border scored lower (as MediaPipe reports a face cut at a tile's seam)."""

    def __init__(self):
        self.calls = 0

    def process(self, rgb):
        from types import SimpleNamespace as NS

        self.calls += 1
        h, w = rgb.shape[:2]
        stats = cv2.connectedComponentsWithStats((rgb[..., 0] > 200).astype(np.uint8))[2]
        found = []
        for x, y, bw, bh, _ in stats[1:]:
            whole = x > 0 and y > 0 and x + bw < w and y + bh < h
            box = NS(xmin=x / w, ymin=y / h, width=bw / w, height=bh / h)
            found.append(NS(location_data=NS(relative_bounding_box=box), score=[0.9 if whole else 0.6]))
        return NS(detections=found)


def test_face_tiles_detector_maps_each_face_once_to_its_body_box():
    img = np.zeros((480, 640, 3), np.uint8)
    # the middle one wholly in two tiles and cut by two more (tiles: x 0-366 and 274-640, y 0-274 and 206-480)
    faces = [(60, 40, 100, 90), (300, 200, 330, 236), (500, 120, 540, 170)]
    for x0, y0, x1, y1 in faces:
        img[y0:y1, x0:x1] = 255
    graph = _SquareFinder()
    det = FaceTilesDetector(graph)
    found = det.faces(img)
    assert graph.calls == 4
    assert sorted(tuple(round(v) for v in b) for b, _ in found) == faces  # each once, whole: the best score kept
    assert [s for _, s in found] == [0.9] * 3
    bodies = det.detect(img)
    np.testing.assert_allclose(
        sorted(b for b, _ in bodies), sorted(body_box_of_face(f, (640, 480)) for f in faces), atol=1e-6
    )
    for bad in (None, np.zeros((0, 0, 3), np.uint8), np.zeros((48, 64), np.uint8), np.zeros((48, 64, 4), np.uint8)):
        with pytest.raises(ValueError, match="BGR image"):
            det.detect(bad)
    with pytest.raises(ValueError, match="tile_px"):
        FaceTilesDetector(graph, tile_px=0)


def three_astronauts():
    """640x480: skimage's astronaut three times, 260, 200 and 170 px (faces ~35-50 px)."""
    from skimage import data

    ast = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    img, x = np.full((480, 640, 3), 128, np.uint8), 0
    for side in (260, 200, 170):
        img[480 - side :, x : x + side] = cv2.resize(ast, (side, side), interpolation=cv2.INTER_AREA)
        x += side + 5
    return img


def test_small_faces_are_found_on_tiles_and_engaged():
    # the whole-frame face detector misses some of the three faces; on tiles all three are
    # found, followed by their bodies, their faces measured and all three engaged
    mp = pytest.importorskip("mediapipe")
    from hri_intent.live.robot import RecordingRobot
    from hri_intent.live.system import InteractionSystem, SystemConfig
    from hri_intent.vision.front_end import MediaPipeFrontEnd

    img = three_astronauts()
    with mp.solutions.face_detection.FaceDetection(model_selection=1, min_detection_confidence=0.5) as g:
        whole = g.process(np.ascontiguousarray(img[..., ::-1])).detections or []
        tiled = FaceTilesDetector(g).faces(img)
    assert len(whole) < 3 and len(tiled) == 3
    engaged = {}
    for tiles in (True, False):
        with MediaPipeFrontEnd(VisionConfig(max_faces=2, face_tiles=tiles, workers=1)) as fe:
            assert (fe._face_finder is not None) is tiles
            frames = [fe.process(img, i / 30, i) for i in range(60)]
        if tiles:  # the same people with two workers (the detectors on a thread of their own)
            with MediaPipeFrontEnd(VisionConfig(max_faces=2, workers=2)) as fe:
                for f in frames[:25]:
                    g = fe.process(img, f.t_s, f.index)
                    assert [None if p.joints is None else p.joints.tolist() for p in g.people] == [
                        None if p.joints is None else p.joints.tolist() for p in f.people
                    ]
                    assert [p.face is None for p in g.people] == [p.face is None for p in f.people]
        system = InteractionSystem(config=SystemConfig(), robot=RecordingRobot())
        events = [e for f in frames for e in system.step(f)]
        engaged[tiles] = [e for e in events if e["type"] == "intent_changed" and e["intent"]]
        faces = max(sum(p.face is not None for p in f.people) for f in frames[12:])
        assert (faces == 3) if tiles else (faces < 3)
    assert len(engaged[True]) == 3 and len({e["person"] for e in engaged[True]}) == 3
    assert len(engaged[False]) < 3


def test_bad_body_options_are_one_line_errors(tmp_path, capsys):
    pytest.importorskip("mediapipe")
    from hri_intent.cli import main
    from hri_intent.vision.front_end import MediaPipeFrontEnd

    for bad in (-1, 301, 2.5):
        with pytest.raises(ValueError, match="body_every must be"):
            MediaPipeFrontEnd(VisionConfig(max_faces=2, body_every=bad))
    (tmp_path / "m.json").write_text('{"items": []}')
    assert main(["evaluate-footage", str(tmp_path / "m.json"), "--body-every", "-3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "vision.body_every must be" in err[0]
