"""``hri-intent evaluate-footage`` on synthetic footage built from skimage's
astronaut: the manifest format, the matching of tracks to persons, the table."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")
pytest.importorskip("mediapipe")

from hri_intent.cli import main  # noqa: E402
from hri_intent.evaluation.footage import FootagePerson, _matched_ids, _owner, load_manifest  # noqa: E402
from hri_intent.observations import Frame, RecordingError  # noqa: E402


@pytest.fixture(scope="module")
def footage(tmp_path_factory):
    from skimage import data

    d = tmp_path_factory.mktemp("footage")
    astro = cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR)
    cv2.imwrite(str(d / "astronaut.png"), astro)
    # a clip: the astronaut for 2 s, then a cut to an empty scene for 1 s (15 FPS)
    w = cv2.VideoWriter(str(d / "clip.mp4"), cv2.VideoWriter_fourcc(*"mp4v"), 15, (512, 512))
    coffee = cv2.resize(cv2.cvtColor(data.coffee(), cv2.COLOR_RGB2BGR), (512, 512))
    for i in range(45):
        w.write(astro if i < 30 else coffee)
    w.release()
    manifest = {
        "items": [
            {
                "source": "astronaut.png",
                "still_s": 2.0,
                "persons": [{"name": "astronaut", "boxes": {"0": [60, 0, 500, 512]}, "facing": "all"}],
            },
            {
                "source": "clip.mp4",
                "persons": [
                    {
                        "name": "astronaut",
                        "boxes": {"0": [60, 0, 500, 512], "29": [60, 0, 500, 512]},
                        "facing": [[0, 29]],
                    }
                ],
            },
        ]
    }
    (d / "manifest.json").write_text(json.dumps(manifest))
    return d


def test_manifest_boxes_interpolate_and_tracks_match_by_joints():
    p = FootagePerson("a", (0, 10), ((0, 0, 100, 100), (100, 0, 200, 100)), None)
    assert p.box_at(0) == (0, 0, 100, 100) and p.box_at(5) == (50, 0, 150, 100) and p.box_at(10) == (100, 0, 200, 100)
    assert p.box_at(-1) is None and p.box_at(11) is None  # outside its key frames: not in view
    j = np.zeros((25, 3))
    j[[0, 1, 2, 5], :2] = [[60, 20], [60, 40], [40, 40], [80, 40]]
    assert _owner(j, (p,), 0) == 0 and _owner(j, (p,), 10) is None  # the box moved away from the joints


def _body_beside_its_head(head_x: float, body_x: float) -> np.ndarray:
    """BODY_25 joints: nose, eyes and ears around ``head_x``, the rest of the body around ``body_x``."""
    from hri_intent.body25 import HEAD_JOINTS

    j = np.zeros((25, 3))
    for i in range(25):
        j[i] = (head_x + (i % 3 - 1) * 5, 40, 0.9) if i in HEAD_JOINTS else (body_x + (i % 5 - 2) * 8, 80 + 8 * i, 0.9)
    return j


def test_a_track_belongs_to_the_person_whose_box_holds_its_face():
    from hri_intent.evaluation.footage import face_point

    own = FootagePerson("own", (0,), ((0, 0, 100, 300),), None)
    neighbour = FootagePerson("neighbour", (0,), ((100, 0, 200, 300),), None)
    persons = (own, neighbour)
    # the skeleton's body landed on the neighbour (20 of its 25 joints), its head on the own person
    j = _body_beside_its_head(head_x=60, body_x=150)
    assert _owner(j, persons, 0) == 1  # by the joints alone: the neighbour
    head = face_point(j, None, None)
    assert 55 <= head[0] <= 65 and _owner(j, persons, 0, head) == 0  # by the face: the own person
    # a face in nobody's box (a box drawn by eye that cuts the head): the joints decide
    assert _owner(j, persons, 0, np.array([300.0, 40.0])) == 1
    # overlapping boxes that both hold the face: the one that holds most of the joints
    wide = (FootagePerson("left", (0,), ((0, 0, 140, 300),), None), neighbour)  # 9 of the 25 joints
    assert _owner(j, wide, 0, np.array([120.0, 40.0])) == 1 and _owner(j, wide, 0, np.array([60.0, 40.0])) == 0
    # no head joints and no face: no face position, the joints decide
    body_only = j.copy()
    body_only[[0, 15, 16, 17, 18]] = 0
    assert face_point(body_only, None, None) is None


def test_a_face_observation_is_placed_in_the_image_through_the_intrinsics():
    from hri_intent.evaluation.footage import FootageItem, face_point, run_item
    from hri_intent.observations import FaceObservation
    from hri_intent.vision.calibration import camera_matrix

    K = camera_matrix((640, 480), 60.0)
    f = K[0, 0]
    # a face 2 m away that the camera sees at (60, 40) px, on a skeleton whose head joints are at x = 150:
    # the face is placed where it projects
    face = FaceObservation(np.array([(60 - 320) * 2.0 / f, (40 - 240) * 2.0 / f, 2.0]), np.eye(3))
    j = _body_beside_its_head(head_x=150, body_x=150)
    assert face_point(j, face, K) == pytest.approx([60, 40])
    assert face_point(j, face, None)[0] == pytest.approx(150, abs=5)  # without intrinsics: the head joints

    class System:  # the part of InteractionSystem that run_item reads
        def __init__(self):
            self.t, self.people = -1.0, {}

        def step(self, frame):
            from types import SimpleNamespace

            self.t = frame.t_s
            self.people = {
                1: SimpleNamespace(last_t=frame.t_s, joints=_body_beside_its_head(60, 150), face=None),
                2: SimpleNamespace(last_t=frame.t_s, joints=j, face=face),
            }
            return []

        def finish(self):
            return []

    own = FootagePerson("own", (0,), ((0, 0, 100, 300),), None)
    item = FootageItem(Path("clip.mp4"), (own, FootagePerson("neighbour", (0,), ((100, 0, 200, 300),), None)), False)
    # track 1: no face this frame, its head joints on the own person and its body on the neighbour;
    # track 2: all its joints on the neighbour, its face (measured) on the own person
    frames = [Frame(k / 30, (640, 480), ()) for k in range(3)]
    run = run_item(item, System(), frames, 30.0, intrinsics=lambda size: camera_matrix(size, 60.0))
    assert run.owners == [{1: 0, 2: 0}] * 3
    run = run_item(item, System(), frames, 30.0)  # without intrinsics track 2's head joints decide
    assert run.owners == [{1: 0, 2: 1}] * 3


def test_a_match_holds_while_its_track_stays_on_the_person():
    # person 0 is seen by track 5, then track 2 shows on the same body now and then (no switch), then
    # track 5 is lost and track 2 takes over (one switch), then track 5 comes back beside 2 (no switch)
    owners = [{5: 0}, {5: 0, 2: 0}, {5: 0}, {2: 0, 5: 0}, {}, {2: 0, 7: None}, {2: 0}, {2: 0, 5: 0}, {9: 1}]
    assert _matched_ids(owners, 0) == [5, 5, 5, 5, 2, 2, 2]
    assert _matched_ids(owners, 1) == [9] and _matched_ids(owners, 3) == []


def test_bad_manifests_give_one_line_errors(tmp_path, capsys):
    bad = tmp_path / "m.json"
    for text, msg in (
        ("{", "not valid JSON"),
        ('{"items": [{"source": "x.txt"}]}', "neither an image nor a video"),
        ('{"items": [{"source": "a.png", "persons": [{"boxes": {"0": [5, 5, 1, 1]}}]}]}', "x1 > x0"),
    ):
        bad.write_text(text)
        with pytest.raises(RecordingError, match=msg):
            load_manifest(bad)
        assert main(["evaluate-footage", str(bad)]) == 2
        assert "hri-intent: error:" in capsys.readouterr().err


def test_evaluate_footage_on_the_astronaut(footage, tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["evaluate-footage", str(footage / "manifest.json"), "--json", str(out), "--workers", "2"]) == 0
    table = capsys.readouterr().out
    assert "astronaut.png" in table and "intent recall 2/2" in table
    r = json.loads(out.read_text())
    still, clip = r["items"]
    assert still["frames"] == 60  # a still played as 2 s at 30 FPS
    for item in (still, clip):
        (p,) = item["persons"]
        assert p["should_engage"] and p["on_time"] and p["wrong_engagements"] == 0
        assert 1.0 <= p["engaged_s"] <= 1.5 and p["id_switches"] == 0 and p["tracks"] == 1
    assert r["summary"]["precision"] == 1.0 and r["summary"]["wrong_engagements"] == 0
    # the cut: whatever is found after it gets a new id, and nobody is engaged there
    after = {e["person"] for e in clip["events"] if e["type"] == "person_appeared" and e["frame"] >= 30}
    assert 0 not in after and clip["unlisted_engagements"] == 0


def test_evaluate_footage_mirrored_gives_the_same_summary(footage, tmp_path, capsys):
    # the footage seen mirrored left-right, its ground truth mirrored with it
    (item, _) = load_manifest(footage / "manifest.json")
    flipped = item.mirrored(512)
    assert flipped.persons[0].boxes == ((12.0, 0.0, 452.0, 512.0),) and flipped.source == item.source
    out = tmp_path / "m.json"
    assert main(["evaluate-footage", str(footage / "manifest.json"), "--mirror", "--json", str(out)]) == 0
    assert "intent recall 2/2" in capsys.readouterr().out
    r = json.loads(out.read_text())
    assert r["summary"]["precision"] == 1.0 and all(p["on_time"] for it in r["items"] for p in it["persons"])


def _gesture_run(events, frames=100):
    from hri_intent.evaluation.footage import _Run

    run = _Run(frames=frames, fps=10.0)
    run.owners = [{0: 0} for _ in range(frames)]  # one track, on the one person throughout
    run.events = [{"type": "gesture", "person": 0, "frame": int(t * 10), "t": t, "label": lab} for t, lab in events]
    return run


def test_gesture_spans_are_answered_by_the_first_event_with_an_accepted_label_and_the_rest_are_counted():
    from hri_intent.evaluation.footage import FootageItem, GestureSpan, _score_gestures
    from hri_intent.evaluation.tables import summarise_footage_gestures

    wave = GestureSpan("wave", "right", 1.0, 4.0, ("wave_right",))
    bow = GestureSpan("bow", "both", 6.0, 7.0, ("bow",), borderline=True)
    item = FootageItem(Path("clip.mp4"), (FootagePerson("p", (), (), None, (wave, bow)),), False)
    # a handshake at the wave's start (wrong label), the wave at 2.5 s, a second wave (inside: wrong), a
    # bow 1 s after its span (answered within the grace), a wave at 9.5 s (false)
    run = _gesture_run(
        [(1.2, "handshake_right"), (2.5, "wave_right"), (3.0, "wave_right"), (8.0, "bow"), (9.5, "wave_right")]
    )
    spans, wrong, false = _score_gestures(item, run)
    assert [s["answered"] for s in spans] == [True, True]
    assert spans[0]["after_start_s"] == pytest.approx(1.5) and spans[0]["after_end_s"] == pytest.approx(-1.5)
    assert [w["label"] for w in wrong] == ["handshake_right", "wave_right"] and [f["t"] for f in false] == [9.5]
    summary = summarise_footage_gestures(
        [
            {
                "gestures": [e["label"] for e in run.events],
                "gesture_spans": spans,
                "wrong_gestures": wrong,
                "false_gestures": false,
            }
        ]
    )
    w = summary["classes"]["wave_right"]
    assert (w["spans"], w["answered"], w["recall"], w["events"]) == (1, 1, 1.0, 3)
    assert w["precision"] == pytest.approx(1 / 3)
    assert summary["classes"]["bow"]["spans"] == 0 and summary["classes"]["bow"]["borderline_answered"] == 1
    assert summary["classes"]["handshake_right"]["precision"] == 0.0


def test_a_manifest_person_without_boxes_is_the_whole_frame_and_gestures_are_checked(tmp_path):
    (tmp_path / "a.mp4").write_bytes(b"")
    m = tmp_path / "m.json"
    both = {"label": "wave", "arm": "both", "start_s": 0.5, "end_s": 2.0}
    m.write_text(
        json.dumps({"items": [{"source": "a.mp4", "persons": [{"name": "p", "facing": "all", "gestures": [both]}]}]})
    )
    (item,) = load_manifest(m)
    p = item.persons[0]
    assert p.box_at(123) == (-np.inf, -np.inf, np.inf, np.inf)
    assert p.gestures[0].accepted == ("wave_right", "wave_left") and p.gestures[0].gesture_class == "wave_both"
    mirrored = item.mirrored(640).persons[0].gestures[0]
    assert mirrored.arm == "both" and set(mirrored.accepted) == {"wave_right", "wave_left"}
    right = {"label": "wave", "arm": "right", "start_s": 0.5, "end_s": 2.0}
    m.write_text(json.dumps({"items": [{"source": "a.mp4", "persons": [{"name": "p", "gestures": [right]}]}]}))
    assert load_manifest(m)[0].mirrored(640).persons[0].gestures[0].accepted == ("wave_left",)
    for bad in (
        {"label": "wave", "arm": "up", "start_s": 0, "end_s": 1},
        {"label": "wave", "start_s": 2, "end_s": 1},
        {"arm": "right"},
    ):
        m.write_text(json.dumps({"items": [{"source": "a.mp4", "persons": [{"name": "p", "gestures": [bad]}]}]}))
        with pytest.raises(RecordingError, match="gesture"):
            load_manifest(m)


def _engagement_run(frames: int, tracks: dict[int, int], engaged_at: dict[int, int], fps: float = 30.0):
    """A run in which each track lies on one person throughout and some tracks are engaged at a frame."""
    from hri_intent.evaluation.footage import _Run

    run = _Run(frames=frames, fps=fps)
    run.owners = [dict(tracks) for _ in range(frames)]
    run.events = [
        {"type": "intent_changed", "person": pid, "intent": True, "t": fr / fps, "frame": fr}
        for pid, fr in engaged_at.items()
    ]
    return run


def test_results_by_category_count_recall_over_the_looking_and_false_engagements_over_the_others(tmp_path):
    from hri_intent.evaluation.footage import evaluate_item
    from hri_intent.evaluation.tables import format_footage_table, summarise_footage

    (tmp_path / "a.png").write_bytes(b"")
    persons = [
        {"name": "engaged", "boxes": {"0": [0, 0, 100, 300]}, "facing": "all", "category": "look_frontal"},
        {"name": "missed", "boxes": {"0": [100, 0, 200, 300]}, "facing": "all", "category": "look_frontal"},
        {"name": "profile, engaged", "boxes": {"0": [200, 0, 300, 300]}, "facing": [], "category": "profile"},
        {"name": "back, not engaged", "boxes": {"0": [300, 0, 400, 300]}, "facing": [], "category": "back"},
        {"name": "uncategorised", "boxes": {"0": [400, 0, 500, 300]}, "facing": []},
    ]
    m = tmp_path / "m.json"
    m.write_text(json.dumps({"items": [{"source": "a.png", "persons": persons}]}))
    (item,) = load_manifest(m)
    assert [p.category for p in item.persons] == ["look_frontal", "look_frontal", "profile", "back", None]
    assert item.mirrored(640).persons[2].category == "profile"  # mirroring keeps the categories
    run = _engagement_run(90, {1: 0, 2: 1, 3: 2, 4: 3, 5: 4}, {1: 30, 3: 40})
    result = evaluate_item(item, run)
    assert [p["category"] for p in result["persons"]] == ["look_frontal", "look_frontal", "profile", "back", None]
    summary = summarise_footage([result])
    cats = summary["categories"]
    assert list(cats) == ["look_frontal", "profile", "back", "(none)"]  # the manifest's order, "(none)" last
    front, profile, back, none = cats.values()
    assert (front["persons"], front["looking"], front["engaged"], front["engaged_on_time"]) == (2, 2, 1, 1)
    assert front["recall"] == 0.5 and front["precision"] == 1.0 and front["false_rate"] is None
    assert (profile["false_engaged"], profile["not_looking"], profile["precision"]) == (1, 1, 0.0)
    assert profile["recall"] is None and back["false_rate"] == 0.0 and back["precision"] is None
    assert none["persons"] == 1 and none["false_engaged"] == 0
    table = format_footage_table([result], summary)
    overall = table.index("intent recall 1/2")
    by_category = table.index("by category")
    assert overall < by_category  # the table by category comes after the overall figures
    rows = {line.split("  ")[0]: line.split() for line in table[by_category:].splitlines()[3:]}
    assert rows["look_frontal"][1:] == ["2", "2", "1", "1/2", "0.50", "0/0", "-", "1.00"]
    assert rows["profile"][1:] == ["1", "0", "1", "0/0", "-", "1/1", "1.00", "0.00"]
    assert rows["(none)"][1:] == ["1", "0", "0", "0/0", "-", "0/1", "0.00", "-"]
    assert rows["all listed persons"][3:] == ["5", "2", "2", "1/2", "0.50", "1/3", "0.33", "0.50"]


def test_a_manifest_without_categories_gives_no_table_by_category(tmp_path):
    from hri_intent.evaluation.footage import evaluate_item
    from hri_intent.evaluation.tables import format_footage_table, summarise_footage

    (tmp_path / "a.png").write_bytes(b"")
    m = tmp_path / "m.json"
    m.write_text(json.dumps({"items": [{"source": "a.png", "persons": [{"name": "p", "facing": "all"}]}]}))
    (item,) = load_manifest(m)
    result = evaluate_item(item, _engagement_run(60, {1: 0}, {1: 30}))
    summary = summarise_footage([result])
    assert list(summary["categories"]) == ["(none)"] and summary["categories"]["(none)"]["recall"] == 1.0
    table = format_footage_table([result], summary)
    assert "by category" not in table and table.rstrip().endswith("gesture events 0")
    for bad in (3, "", ["back"]):
        m.write_text(json.dumps({"items": [{"source": "a.png", "persons": [{"name": "p", "category": bad}]}]}))
        with pytest.raises(RecordingError, match="category"):
            load_manifest(m)
