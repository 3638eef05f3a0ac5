"""Malformed files the readers meet in a deployment: an OpenPose frame file, an OpenFace row, a thesis CSV
row, a camera calibration, a model bundle. A file the live source can do without is skipped and counted
(SourceStats.bad_frame) and the source goes on; a file the run cannot start without is one error line
(rc 2). Joints no reader can trust are missing joints."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from hri_intent.cli import main
from hri_intent.io.openface import read_openface_csv
from hri_intent.io.openpose import read_openpose_folder
from hri_intent.io.recordings import read_thesis_recording
from hri_intent.io.sources import openpose_frames, thesis_csv_frames
from hri_intent.observations import RecordingError, SourceStats, TooManyBadFrames

DEMO = Path(__file__).resolve().parents[2] / "python" / "hri_intent" / "data" / "demo_recording.csv"
POSE_HEADER = [f"people/pose_keypoints_2d/{i}" for i in range(75)]
OPENFACE_HEADER = (
    "frame, face_id, timestamp, confidence, success, gaze_0_x, gaze_0_y, gaze_0_z, gaze_1_x, gaze_1_y, "
    "gaze_1_z, pose_Tx, pose_Ty, pose_Tz, pose_Rx, pose_Ry, pose_Rz"
)


def body(cx=320.0):
    j = np.zeros((25, 3))
    j[[0, 1, 2, 5, 8], :] = [[cx, 140, 0.9], [cx, 200, 0.9], [cx - 50, 200, 0.9], [cx + 50, 200, 0.9], [cx, 350, 0.9]]
    return j


def frame_json(*people):
    return json.dumps({"version": 1.3, "people": [{"pose_keypoints_2d": p.ravel().tolist()} for p in people]})


def openpose_folder(root, n=5, bad=None):
    """``n`` frame files of one person; ``bad``: {index: file text} in place of those frames."""
    root.mkdir()
    for i in range(n):
        (root / f"f_{i:012d}_keypoints.json").write_text((bad or {}).get(i, frame_json(body())))
    return root


# ------------------------------------------------------------ OpenPose frame files

UNREADABLE = {
    "nested 100000 deep": "[" * 100_000,
    "a 5000-digit number": '{"people": [{"pose_keypoints_2d": [' + "1" * 5000 + ", 0" * 74 + "]}]}",
    "a 400-digit number": '{"people": [{"pose_keypoints_2d": [' + "1" * 400 + ", 0" * 74 + "]}]}",
}


@pytest.mark.parametrize("text", UNREADABLE.values(), ids=UNREADABLE.keys())
def test_an_unreadable_openpose_file_is_one_bad_frame_not_a_lost_folder(tmp_path, text):
    folder = openpose_folder(tmp_path / "op", bad={2: text})
    stats = SourceStats()
    frames = list(openpose_frames(folder, fps=10, stats=stats))
    assert [f.index for f in frames] == [0, 1, 3, 4] and all(len(f.people) == 1 for f in frames)
    assert stats.bad == {"unreadable OpenPose file": 1} and "f_000000000002" in stats.skipped[0]
    assert "\n" not in stats.skipped[0] and len(stats.skipped[0]) < 300
    frames, errors = read_openpose_folder(folder, on_error="skip")
    assert len(frames) == 4 and len(errors) == 1


def test_a_huge_openpose_file_is_refused_by_its_size(tmp_path):
    huge = '{"people": [], "pad": "' + "x" * (17 * 1024 * 1024) + '"}'
    stats = SourceStats()
    frames = list(openpose_frames(openpose_folder(tmp_path / "op", bad={0: huge}), fps=10, stats=stats))
    assert len(frames) == 4 and stats.bad == {"unreadable OpenPose file": 1} and "bytes" in stats.skipped[0]


def test_a_folder_of_bad_files_stops_after_max_bad_frames_in_a_row(tmp_path):
    folder = openpose_folder(tmp_path / "op", n=12, bad={i: "{" for i in range(2, 12)})
    got = []
    with pytest.raises(TooManyBadFrames, match="5 bad frames in a row"):
        for f in openpose_frames(folder, fps=10, stats=SourceStats(max_bad_in_row=5)):
            got.append(f.index)
    assert got == [0, 1]


def test_the_run_command_goes_on_past_an_unreadable_openpose_file(tmp_path, capsys):
    folder = openpose_folder(tmp_path / "op", n=30, bad={10: UNREADABLE["nested 100000 deep"]})
    assert main(["run", "--source", str(folder), "--robot", "none", "--no-progress", "--fps", "10"]) == 0
    out = capsys.readouterr()
    assert json.loads(out.out.splitlines()[0])["type"] == "person_appeared"
    assert "29 frames" in out.err and "1 bad frame (1 unreadable OpenPose file)" in out.err


# ------------------------------------------------------------ joints no reader can trust


def test_sanitize_joints_makes_untrustworthy_joints_missing():
    from hri_intent.body25 import sanitize_joints

    j = body()
    j[10] = (4e-320, 4e-320, 4e-320)  # subnormal: bit garbage
    j[11] = (1e300, 200, 0.9)  # beyond any image
    j[12] = (300, np.nan, 0.9)
    j[13] = (300, 200, 5.0)  # not a confidence
    j[14] = (300, 200, -0.2)
    j[15] = (300, 200, np.inf)
    j[16] = (0, 7, 1.0)  # on the image's edge: kept
    j[17] = (-3, 7, 0.0)  # found with no confidence: kept
    out = sanitize_joints(j)
    assert np.all(out[10:16] == 0) and np.array_equal(out[16:18], j[16:18])
    assert np.array_equal(out[:10], j[:10]) and out is not j
    assert np.array_equal(sanitize_joints(np.stack([j, j])), np.stack([out, out]))


def test_denormal_and_absurd_skeletons_in_openpose_files_are_nobody(tmp_path):
    ghost = np.full((25, 3), 4e-320)  # a row of subnormal numbers: no person
    far = body()
    far[:, :2] = 1e300
    unsure = body()
    unsure[:, 2] = 5.0
    bad = {i: frame_json(body(), ghost, far, unsure) for i in range(5)}
    frames = list(openpose_frames(openpose_folder(tmp_path / "op", bad=bad), fps=10))
    assert [len(f.people) for f in frames] == [1] * 5


def write_thesis_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([*POSE_HEADER, "time"])
        w.writerows(rows)
    return path


def test_denormal_rows_of_a_thesis_csv_are_frames_with_nobody(tmp_path):
    rows = [[*body().ravel(), i / 10] if i % 2 else [*(["4e-320"] * 75), i / 10] for i in range(10)]
    p = write_thesis_csv(tmp_path / "rec.csv", rows)
    assert [len(f.people) for f in thesis_csv_frames(p)] == [0, 1] * 5
    assert np.all(read_thesis_recording(p).joints[::2] == 0)


# ------------------------------------------------------------ thesis CSV rows

BAD_CSV_ROWS = {
    "not a number": lambda row: ["abc", *row[1:]],
    "too few columns": lambda row: row[:10],
    "time 1e300": lambda row: [*row[:-1], "1e300"],
    "time nan": lambda row: [*row[:-1], "nan"],
    "time -inf": lambda row: [*row[:-1], "-inf"],
}


@pytest.mark.parametrize("spoil", BAD_CSV_ROWS.values(), ids=BAD_CSV_ROWS.keys())
def test_a_bad_thesis_csv_row_is_skipped_and_counted(tmp_path, spoil):
    rows = [[*body().ravel(), f"{i / 10:.1f}"] for i in range(6)]
    rows[3] = spoil(rows[3])
    p = write_thesis_csv(tmp_path / "rec.csv", rows)
    stats = SourceStats()
    frames = list(thesis_csv_frames(p, stats=stats))
    assert [f.t_s for f in frames] == [0.0, 0.1, 0.2, 0.4, 0.5]
    assert stats.bad == {"unreadable CSV row": 1} and "rec.csv:5" in stats.skipped[0]
    with pytest.raises(RecordingError, match="rec.csv:5"):
        read_thesis_recording(p)


def test_one_absurd_time_costs_the_demo_one_frame_not_the_recording(tmp_path):
    from hri_intent.live.robot import RecordingRobot
    from hri_intent.live.system import InteractionSystem

    with DEMO.open(newline="") as f:
        rows = list(csv.reader(f))
    rows[5][rows[0].index("time")] = "1e300"
    p = tmp_path / "demo.csv"
    with open(p, "w", newline="") as f:
        csv.writer(f).writerows(rows)

    def gestures(path):
        system = InteractionSystem(robot=RecordingRobot())
        events = list(system.run(thesis_csv_frames(path)))
        return [e["label"] for e in events if e["type"] == "gesture"], system.frames

    (clean, n_clean), (spoiled, n_spoiled) = gestures(DEMO), gestures(p)
    assert len(clean) == 4 and spoiled == clean and n_spoiled == n_clean - 1


# ------------------------------------------------------------ OpenFace rows


def openface_row(frame="2", timestamp="0.1", tz="900"):
    return f"{frame}, 0, {timestamp}, 0.98, 1, 0, 0, -1, 0, 0, -1, 10, -50, {tz}, 0.05, 0.02, 0.0"


BAD_OPENFACE_ROWS = {
    "frame inf": openface_row(frame="inf"),
    "frame nan": openface_row(frame="nan"),
    "frame 1e300": openface_row(frame="1e300"),
    "frame -1": openface_row(frame="-1"),
    "timestamp 1e300": openface_row(timestamp="1e300"),
    "timestamp nan": openface_row(timestamp="nan"),
    "not a number": openface_row(tz="abc"),
    "too few columns": "2, 0, 0.1",
}


@pytest.mark.parametrize("row", BAD_OPENFACE_ROWS.values(), ids=BAD_OPENFACE_ROWS.keys())
def test_a_bad_openface_row_is_skipped_and_counted(tmp_path, row):
    p = tmp_path / "of.csv"
    p.write_text("\n".join([OPENFACE_HEADER, openface_row(frame="1"), row, openface_row(frame="3")]) + "\n")
    stats = SourceStats()
    rows = read_openface_csv(p, stats=stats)
    assert sorted(rows) == [1, 3] and rows[3].face is not None
    assert stats.bad == {"unreadable OpenFace row": 1} and "of.csv:3" in stats.skipped[0]
    with pytest.raises(RecordingError, match="of.csv:3"):  # without stats: an error naming the line
        read_openface_csv(p)


def test_the_run_command_goes_on_past_an_openface_frame_inf(tmp_path, capsys):
    folder = openpose_folder(tmp_path / "op", n=20)
    of = tmp_path / "of.csv"
    of.write_text("\n".join([OPENFACE_HEADER, openface_row(frame="inf"), openface_row(frame="2")]) + "\n")
    args = ["run", "--source", str(folder), "--openface", str(of), "--robot", "none", "--no-progress", "--fps", "10"]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert (
        "20 frames" in err
        and "1 bad frame (1 unreadable OpenFace row)" in err
        and "frame inf is not a frame number" in err
    )


# ------------------------------------------------------------ camera calibration

# (a missing file, one without camera_matrix and NaN or zero focal lengths were one line already)
CALIBRATIONS = {
    "not YAML": ("c.yaml", "this is : not : yaml : [\n"),
    "binary": ("c.yaml", bytes(range(256)) * 2),
    "a scalar camera_matrix": ("c.yaml", "%YAML:1.0\n---\ncamera_matrix: 5\n"),
    "a short OpenCV matrix": (
        "c.yaml",
        "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0. ]\n",
    ),
    "a subnormal focal length": ("c.json", '{"camera_matrix": [[4e-320, 0, 320], [0, 500, 240], [0, 0, 1]]}'),
    "not a pinhole's last row": ("c.json", '{"camera_matrix": [[500, 0, 320], [0, 500, 240], [0, 0, 0]]}'),
    "nested 5000 deep": ("c.json", '{"camera_matrix": ' + "[" * 5000 + "]" * 5000 + "}"),
    "over 1 MB": (
        "c.json",
        '{"camera_matrix": [[500, 0, 320], [0, 500, 240], [0, 0, 1]], "pad": "' + "x" * 2**20 + '"}',
    ),
}


@pytest.mark.parametrize("name,content", CALIBRATIONS.values(), ids=CALIBRATIONS.keys())
def test_a_bad_camera_calibration_is_one_error_line(tmp_path, name, content):
    from hri_intent.vision.calibration import load_camera_calib

    p = tmp_path / name
    p.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(RecordingError) as e:
        load_camera_calib(p)
    assert str(p) in str(e.value) and "\n" not in str(e.value)


def test_a_camera_calibration_that_is_a_folder_is_one_error_line(tmp_path):
    from hri_intent.vision.calibration import load_camera_calib

    (tmp_path / "c.yaml").mkdir()
    with pytest.raises(RecordingError, match="folder"):
        load_camera_calib(tmp_path / "c.yaml")


def test_the_run_command_refuses_an_unparsable_calibration_with_rc_2(tmp_path):
    pytest.importorskip("mediapipe")
    import subprocess
    import sys

    import cv2

    images = tmp_path / "images"
    images.mkdir()
    cv2.imwrite(str(images / "a.png"), np.zeros((48, 64, 3), np.uint8))
    calib = tmp_path / "c.yaml"
    calib.write_text("this is : not : yaml : [\n")
    args = ["run", "--source", str(images), "--camera-calib", str(calib), "--robot", "none", "--no-progress"]
    r = subprocess.run([sys.executable, "-m", "hri_intent", *args], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip().splitlines()[-1].startswith(f"hri-intent: error: {calib}: not an OpenCV YAML")


# ------------------------------------------------------------ model bundles

# The peak is the process's own VmHWM: getrusage's ru_maxrss would start from the forking parent's (pytest's)
# resident size, which Linux carries over exec.
RSS_SCRIPT = """
import os, sys
from hri_intent.bundle import BundleError, load_bundle
def status_kb(key):
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith(key + ":"))
try:
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")  # the peak restarts here: what the import freed again does not count
except OSError:
    pass
before = status_kb("VmRSS")
try:
    load_bundle(sys.argv[1])
    print("loaded", file=sys.stderr)
except BundleError as e:
    print(e, file=sys.stderr)
print((status_kb("VmHWM") - before) * 1024 / os.path.getsize(sys.argv[1]))
"""


def load_peak_rss(path):
    """Peak resident memory of load_bundle(path) in a fresh interpreter, over the resident memory after the
    import, in file sizes; and what the load said (stderr)."""
    import subprocess
    import sys

    if not Path("/proc/self/status").is_file():
        pytest.skip("needs /proc (Linux) to read the resident set size")
    r = subprocess.run(
        [sys.executable, "-c", RSS_SCRIPT, str(path)], capture_output=True, text=True, timeout=120, check=True
    )
    return float(r.stdout), r.stderr.strip()


def test_loading_the_shipped_bundle_takes_under_4x_its_size():
    from hri_intent.bundle import default_bundle_path

    ratio, said = load_peak_rss(default_bundle_path())
    assert said == "loaded" and ratio < 4, ratio


def test_a_bloated_bundle_is_refused_by_its_counts_within_4x_its_size(tmp_path):
    from hri_intent.bundle import MAX_TRAINING_POINTS, default_bundle_path

    raw = json.loads(default_bundle_path().read_text())
    svc = raw["models"]["head_pose"]["face_direction"]["classifier"]
    n = MAX_TRAINING_POINTS + 10_000
    svc["support_vectors"] = (svc["support_vectors"] * (n // len(svc["support_vectors"]) + 1))[:n]
    svc["dual_coef"] = [(svc["dual_coef"][0] * (n // len(svc["dual_coef"][0]) + 1))[:n]]
    svc["n_support"] = [n // 2, n - n // 2]
    p = tmp_path / "bloated.json"
    p.write_text(json.dumps(raw))
    assert p.stat().st_size > 10 * 2**20
    ratio, said = load_peak_rss(p)
    assert "support_vectors: 210000 rows exceeds the limit" in said and "\n" not in said
    assert ratio < 4, ratio


@pytest.mark.parametrize(
    ("limit", "value", "message"),
    [
        ("MAX_MATRIX_VALUES", 5000, r"support_vectors: 2330 x 3 values exceeds a matrix's limit of 5000"),
        ("MAX_BUNDLE_VALUES", 10_000, "about 25925 values, more than a bundle's limit of 10000"),
        ("MAX_JSON_CONTAINERS", 50, "lists and objects besides the lists of numbers, more than a bundle's limit of 50"),
    ],
)
def test_a_bundle_over_its_budget_is_refused_by_its_counts(monkeypatch, limit, value, message):
    import hri_intent.bundle as bundle

    monkeypatch.setattr(bundle, limit, value)
    with pytest.raises(bundle.BundleError, match=message):
        bundle.load_bundle()


def test_a_bundle_with_a_key_twice_is_refused(tmp_path):
    from hri_intent.bundle import BundleError, default_bundle_path, load_bundle

    text = default_bundle_path().read_text()
    p = tmp_path / "twice.json"
    p.write_text(text.replace('"version": 1,', '"version": 1, "version": 1,', 1))
    with pytest.raises(BundleError, match="twice.json: duplicate key 'version'"):
        load_bundle(p)
