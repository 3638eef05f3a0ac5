"""The tracker on synthetic people with images: torso colour keeps ids when
positions cannot, a scene cut retires every id, one body never gets two ids."""

from __future__ import annotations

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from hri_intent.live.system import InteractionSystem, SystemConfig  # noqa: E402
from hri_intent.live.tracker import PersonTracker, bhattacharyya_distance, torso_histogram  # noqa: E402
from hri_intent.observations import Frame, PersonObservation  # noqa: E402


def body(cx, cy=200.0, bw=100.0):
    j = np.zeros((25, 3))
    j[0] = (cx, cy - 60, 0.9)
    j[1] = (cx, cy, 0.9)
    j[2], j[5] = (cx - bw / 2, cy, 0.9), (cx + bw / 2, cy, 0.9)
    j[8] = (cx, cy + 150, 0.9)
    return j


def scene(people, background=(90, 90, 90), size=(640, 480)):
    """A grey frame with each person's torso painted in its colour (BGR)."""
    img = np.full((size[1], size[0], 3), background, np.uint8)
    for j, colour in people:
        cv2.rectangle(img, (int(j[2, 0]), int(j[2, 1])), (int(j[5, 0]), int(j[8, 1])), colour, -1)
    return img


RED, BLUE = (30, 30, 200), (200, 60, 30)


def test_torso_histogram_tells_two_shirts_apart():
    a, b = body(200), body(450)
    img = scene([(a, RED), (b, BLUE)])
    ha, hb = torso_histogram(img, a), torso_histogram(img, b)
    assert ha.sum() == pytest.approx(1.0) and bhattacharyya_distance(ha, ha) == pytest.approx(0.0, abs=1e-6)
    assert bhattacharyya_distance(ha, hb) > 0.9


def test_two_people_crossing_keep_their_ids():
    # they walk past each other, red in front: at the crossing their positions
    # coincide; the velocity carries each id through, the torso colour
    # (where the torsos do not overlap) confirms it
    tr = PersonTracker()
    ids = []
    for i in range(30):
        xa, xb = 250 + 5 * i, 390 - 5 * i
        a, b = body(xa), body(xb)
        order = [(a, RED), (b, BLUE)] if i % 2 else [(b, BLUE), (a, RED)]  # detections in any order
        got = tr.update(i / 30, [j for j, _ in order], scene([(b, BLUE), (a, RED)]))  # red passes in front
        ids.append(dict(zip([c for _, c in order], got)))
    assert all(d[RED] == ids[0][RED] and d[BLUE] == ids[0][BLUE] for d in ids)


def test_a_scene_cut_retires_every_id():
    tr = PersonTracker()
    a = body(320)
    first = [tr.update(i / 30, [a], scene([(a, RED)])) for i in range(5)]
    after = [tr.update((5 + i) / 30, [a], scene([(a, RED)], background=(240, 240, 240))) for i in range(5)]
    assert {x[0] for x in first} == {0} and {x[0] for x in after} == {1} and tr.scene_cuts == 1


def test_a_scene_cut_ends_every_person_at_the_cut_not_a_second_later():
    # the tracker retires every id at a cut; the system's person_left events
    # come on the cut frame itself (before, the core waited person_unseen_s)
    system = InteractionSystem(config=SystemConfig(person_unseen_s=1.0))
    a, b = body(200), body(450)
    events = []
    for i in range(10):
        events += system.step(
            Frame(
                i / 30,
                (640, 480),
                (PersonObservation(joints=a), PersonObservation(joints=b)),
                i,
                scene([(a, RED), (b, BLUE)]),
            )
        )
    cut_t = 10 / 30
    events += system.step(
        Frame(cut_t, (640, 480), (PersonObservation(joints=a),), 10, scene([(a, RED)], background=(240, 240, 240)))
    )
    for i in range(11, 50):  # 1.3 s more: nothing else leaves
        events += system.step(
            Frame(i / 30, (640, 480), (PersonObservation(joints=a),), i, scene([(a, RED)], background=(240, 240, 240)))
        )
    left = [(e["person"], e["t"]) for e in events if e["type"] == "person_left"]
    assert left == [(0, pytest.approx(cut_t, abs=1e-3)), (1, pytest.approx(cut_t, abs=1e-3))]
    at_cut = [(e["type"], e["person"]) for e in events if abs(e["t"] - cut_t) < 1e-3]
    assert at_cut[:2] == [("person_left", 0), ("person_left", 1)] and ("person_appeared", 2) in at_cut
    assert sorted(system.people) == [2] and system.pipeline.n_active == 1


def test_a_body_in_profile_keeps_its_id():
    # seen from the side the shoulders lie on top of each other (2 px apart):
    # the torso's length sets the scale, not a 2 px shoulder width
    tr = PersonTracker()
    ids = set()
    for i in range(30):
        j = body(300 + 4 * i, bw=2.0)  # 4 px a frame: two shoulder widths
        ids.update(tr.update(i / 30, [j], scene([(j, RED)])))
    assert ids == {0}


def test_one_body_found_twice_gets_one_id():
    a = body(320)
    twin = a.copy()
    twin[:, :2] += 4.0  # the same body from a second face crop
    system = InteractionSystem(config=SystemConfig())
    img = scene([(a, RED)])
    events = []
    for i in range(10):
        events += system.step(
            Frame(i / 30, (640, 480), (PersonObservation(joints=a), PersonObservation(joints=twin)), i, img)
        )
    assert [e["person"] for e in events if e["type"] == "person_appeared"] == [0]


@pytest.mark.parametrize("before, after", [("astronaut", "coffee"), ("astronaut", "rocket"), ("chelsea", "coffee")])
def test_a_cut_between_real_photos_retires_the_id_and_a_still_does_not(before, after):
    from skimage import data

    a, b = (cv2.cvtColor(getattr(data, n)(), cv2.COLOR_RGB2BGR) for n in (before, after))
    j = body(200, 150, 80)
    tr = PersonTracker()
    ids = [tr.update(i / 30, [j], a)[0] for i in range(10)] + [tr.update((10 + i) / 30, [j], b)[0] for i in range(10)]
    assert ids == [0] * 10 + [1] * 10 and tr.scene_cuts == 1


def test_a_person_hidden_for_half_a_second_keeps_the_id_while_a_jump_between_frames_does_not():
    # the cameraman of the OpenPose video: unseen 0.54 s behind passers-by, back 2.5 shoulder widths on
    tr = PersonTracker()
    assert tr.update(0.0, [body(300)]) == [0]
    for i in range(1, 16):  # 30 FPS, nobody seen
        assert tr.update(i / 30, []) == []
    assert tr.update(16 / 30, [body(550)]) == [0]
    # the same distance from one frame to the next is somebody else
    tr = PersonTracker()
    assert tr.update(0.0, [body(300)]) == [0]
    assert tr.update(1 / 30, [body(550)]) == [1]


def _absent_and_back(colour_back, away_s, cut=False):
    """A red-shirted person for 2 s, nobody for ``away_s``, then someone in ``colour_back`` at the same place
    for 2 s (10 FPS): the ids each time."""
    tr = PersonTracker()
    first = [tr.update(i / 10, [body(300)], scene([(body(300), RED)]))[0] for i in range(20)]
    t = 2.0
    while t < 2.0 + away_s:
        tr.update(t, [], scene([], background=(200, 200, 200) if cut else (90, 90, 90)))
        t += 0.1
    back = [tr.update(t + i / 10, [body(310)], scene([(body(310), colour_back)])) for i in range(20)]
    return first, [b[0] for b in back], tr


def test_a_person_who_comes_back_within_the_window_gets_their_id_back():
    first, back, tr = _absent_and_back(RED, away_s=4.0)
    assert set(first) == set(back) == {first[0]} and tr.reidentified == 1


@pytest.mark.parametrize(
    "colour,away_s,cut",
    [(BLUE, 4.0, False), (RED, SystemConfig().reid_window_s + 5.0, False), (RED, 4.0, True)],
    ids=["other", "late", "cut"],
)
def test_someone_else_or_too_late_or_after_a_cut_is_a_new_id(colour, away_s, cut):
    first, back, tr = _absent_and_back(colour, away_s, cut)
    assert set(back) == {back[0]} and back[0] != first[0] and tr.reidentified == 0


def test_the_returning_person_leaves_and_appears_again_under_the_same_id():
    s = InteractionSystem(config=SystemConfig(gate="open"))
    events = []
    for i in range(60):
        t = i / 10
        present = not 20 <= i < 45
        people = (PersonObservation(joints=body(300)),) if present else ()
        img = scene([(body(300), RED)] if present else [])
        events += s.step(Frame(t, (640, 480), people, i, image=img))
    kinds = [(e["type"], e["person"]) for e in events if e["type"].startswith("person")]
    assert kinds == [("person_appeared", 0), ("person_left", 0), ("person_appeared", 0)]


NAVY, WHITE, GREEN = (90, 30, 20), (230, 230, 230), (40, 120, 40)


def striped(stripes, cx=300.0, gain=1.0, seed=0):
    """A grey frame with one person whose shirt has horizontal stripes 12 px high in ``stripes`` (BGR),
    under a light of ``gain``, with sensor noise (6 grey levels): the person and the frame."""
    rng = np.random.default_rng(seed)
    img = np.full((480, 640, 3), 90, np.uint8)
    j = body(cx)
    x0, y0, x1, y1 = int(j[2, 0]), int(j[2, 1]), int(j[5, 0]), int(j[8, 1])
    rows = np.arange(y1 - y0)
    shirt = np.asarray(stripes, float)[(rows // 12) % len(stripes)][:, None, :].repeat(x1 - x0, axis=1)
    img[y0:y1, x0:x1] = np.clip(shirt * gain + rng.normal(0.0, 6.0, shirt.shape), 0, 255).astype(np.uint8)
    return j, img


def _away_and_back(stripes_back, away_s, gain_back=0.8):
    """A person in a navy and white striped shirt for 2 s (10 FPS), nobody for ``away_s`` (1 FPS: the
    tracker retires by time, not by frames), then a person in ``stripes_back`` a little to the side under a
    dimmer light for 2 s, with the tracker at the defaults: the ids before and after."""
    tr = PersonTracker()
    empty = np.full((480, 640, 3), 90, np.uint8)
    first = []
    for i in range(20):
        j, img = striped([NAVY, WHITE], seed=i)
        first += tr.update(i / 10, [j], img)
    t = 1.9
    while t + 1.0 < 1.9 + away_s:
        t += 1.0
        assert tr.update(t, [], empty) == []
    t = 1.9 + away_s
    back = []
    for i in range(20):
        j, img = striped(stripes_back, cx=330.0, gain=gain_back, seed=100 + i)
        back += tr.update(t + i / 10, [j], img)
    return first, back, tr


def test_the_default_window_is_a_minute():
    assert SystemConfig().reid_window_s == PersonTracker().reid_window_s == 60.0


def test_a_person_back_after_45_s_gets_their_old_id_at_the_defaults():
    first, back, tr = _away_and_back([NAVY, WHITE], away_s=45.0)
    assert set(first) == set(back) == {0} and tr.reidentified == 1


@pytest.mark.parametrize(
    "stripes", [[NAVY], [GREEN, WHITE], [NAVY, RED]], ids=["plain", "other-colour", "other-stripe"]
)
def test_someone_dressed_otherwise_in_the_same_spot_after_45_s_is_a_new_id(stripes):
    first, back, tr = _away_and_back(stripes, away_s=45.0)
    assert set(first) == {0} and set(back) == {1} and tr.reidentified == 0


def test_the_same_person_back_after_the_window_is_a_new_id():
    first, back, tr = _away_and_back([NAVY, WHITE], away_s=SystemConfig().reid_window_s + 1.0)
    assert set(first) == {0} and set(back) == {1} and tr.reidentified == 0


def test_a_returning_person_gets_their_own_id_when_others_left_too():
    # three people leave one after the other; within the window every retired id competes for the one who
    # comes back: the nearest in colour (and no stranger's) is theirs
    tr = PersonTracker()
    shirts = {0: [NAVY, WHITE], 1: [GREEN, WHITE], 2: [RED]}
    t = 0.0
    for pid, stripes in shirts.items():
        for i in range(10):
            j, img = striped(stripes, seed=10 * pid + i)
            assert tr.update(t, [j], img) == [pid]
            t += 0.1
        t += 5.0  # nobody for 5 s: the id retires
    j, img = striped([GREEN, WHITE], cx=330.0, gain=0.8, seed=99)
    assert tr.update(t + 20.0, [j], img) == [1] and tr.reidentified == 1


def test_a_person_who_turned_round_is_known_again_by_the_side_they_show():
    # seen 1 s from the front (navy and white stripes), then 1 s from the back (plain navy), away 30 s, back
    # facing the camera: one of the id's last views is the front (its running average is mostly the back)
    tr = PersonTracker()
    for i in range(20):
        j, img = striped([NAVY, WHITE] if i < 10 else [NAVY], seed=i)
        assert tr.update(i / 10, [j], img) == [0]
    j, img = striped([NAVY, WHITE], cx=330.0, gain=0.8, seed=50)
    average = tr._tracks[0].colour
    assert bhattacharyya_distance(torso_histogram(img, j), average) > tr.reid_max_colour_distance
    assert tr.update(31.9, [j], img) == [0] and tr.reidentified == 1
