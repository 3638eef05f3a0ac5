"""Faults of the camera, video and image-folder sources: frames that do not decode or are
unusable, truncated and corrupt files, absurd container frame rates, cameras that stop.

The MediaPipe front end is stubbed (the sources' logic is per image, not per person)."""

from __future__ import annotations

import logging
import threading
import time
from contextlib import closing

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")
pytest.importorskip("mediapipe")

from hri_intent.observations import Frame, RecordingError, SourceStats, TooManyBadFrames  # noqa: E402
from hri_intent.vision import sources  # noqa: E402
from hri_intent.vision.front_end import MediaPipeFrontEnd  # noqa: E402

W, H = 160, 120  # px


class StubFrontEnd:
    """Frames without people, the image attached: what the sources give the front end."""

    def process(self, image_bgr, t_s, index=0):
        return Frame(t_s, (image_bgr.shape[1], image_bgr.shape[0]), (), index, image=image_bgr)

    def close(self):
        pass


@pytest.fixture
def warnings_logged():
    """The warnings the package logs (its own handler: the CLI turns the logger's propagation off)."""
    records: list[str] = []
    handler = logging.Handler(logging.WARNING)
    handler.emit = lambda r: records.append(r.getMessage())
    log = logging.getLogger("hri_intent")
    log.addHandler(handler)
    yield records
    log.removeHandler(handler)


def numbered(n: int) -> np.ndarray:
    """A textured image with its number modulo 13 in a grey square's brightness (a video codec keeps it)."""
    img = np.random.default_rng(n).integers(0, 256, (H, W, 3), dtype=np.uint8)
    img[:32, :32] = 20 * (n % 13)
    return img


def number_of(img: np.ndarray) -> int:
    return int(round(img[4:28, 4:28].mean() / 20))


def write_video(path, n: int, fps: float, fourcc: str = "mp4v") -> None:
    w = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*fourcc), fps, (W, H))
    assert w.isOpened()
    for i in range(n):
        w.write(numbered(i))
    w.release()


def read_all(path, stats=None):
    return list(sources.video_frames(path, stats=stats, front_end=StubFrontEnd()))


# ---------------------------------------------------------------- video files


def test_undecodable_frames_in_the_middle_of_a_video_are_skipped_and_the_rest_read(tmp_path, warnings_logged):
    good = tmp_path / "good.mp4"
    write_video(good, 40, 15)
    data = bytearray(good.read_bytes())
    mid, n = len(data) // 2, len(data) // 10
    data[mid : mid + n] = np.random.default_rng(0).integers(0, 256, n, dtype=np.uint8).tobytes()
    bad = tmp_path / "garbage.mp4"
    bad.write_bytes(bytes(data))

    stats = SourceStats()
    frames = read_all(bad, stats)
    undecodable = stats.bad.get("undecodable video frame", 0)
    assert undecodable >= 1 and len(frames) + undecodable == 40  # every frame after the garbage too
    assert frames[-1].index == 39 and all(f.t_s == pytest.approx(f.index / 15) for f in frames)
    assert sum("cannot be decoded" in m for m in warnings_logged) == 1  # the first only
    assert not any("ended after" in m for m in warnings_logged)


def test_a_truncated_video_warns_that_it_ended_early(tmp_path, warnings_logged):
    whole = tmp_path / "whole.avi"
    write_video(whole, 40, 15, "MJPG")
    data = whole.read_bytes()
    cut = tmp_path / "cut.avi"
    cut.write_bytes(data[: int(len(data) * 0.6)])  # its header still says 40 frames

    assert len(read_all(whole)) == 40 and not warnings_logged
    frames = read_all(cut)
    assert 15 < len(frames) < 30
    assert warnings_logged == [f"{cut}: ended after {len(frames)} of 40 frames (truncated or corrupt?)"]


class EditedCapture:
    """A real capture whose frames and frame rate a test edits."""

    def __init__(self, real, path, frame=None, fps=None):
        self._cap, self._frame, self._fps, self._i = real(str(path)), frame, fps, -1

    def isOpened(self):
        return self._cap.isOpened()

    def get(self, prop):
        return self._fps if prop == cv2.CAP_PROP_FPS and self._fps is not None else self._cap.get(prop)

    def read(self):
        ok, img = self._cap.read()
        self._i += 1
        return (ok, self._frame(self._i, img)) if ok and self._frame else (ok, img)

    def release(self):
        self._cap.release()


def test_unusable_video_frames_are_skipped(tmp_path, monkeypatch):
    path = tmp_path / "v.mp4"
    write_video(path, 10, 15)
    broken = {3: np.zeros((0, 0, 3), np.uint8), 5: np.zeros((H, W), np.uint8), 7: np.zeros((H, W, 3), np.float32)}
    real = cv2.VideoCapture
    monkeypatch.setattr(cv2, "VideoCapture", lambda p: EditedCapture(real, p, lambda i, img: broken.get(i, img)))

    stats = SourceStats()
    frames = read_all(path, stats)
    assert [f.index for f in frames] == [0, 1, 2, 4, 6, 8, 9]
    assert stats.bad == {"unusable video frame": 3} and stats.frames == 7
    assert "frame 3 is an empty 0x0 image" in stats.skipped[0] and "float32" in stats.skipped[2]


def test_the_front_end_refuses_an_unusable_image_with_a_recording_error():
    with MediaPipeFrontEnd() as fe:
        for img, says in ((np.zeros((0, 0, 3), np.uint8), "0x0"), (np.zeros((H, W, 3), np.float32), "float32")):
            with pytest.raises(RecordingError, match=says):
                fe.process(img, 0.0)


# ---------------------------------------------------------------- frame rates


def test_a_container_frame_rate_of_0_3125_fps_is_replaced_by_the_default(tmp_path, warnings_logged):
    path = tmp_path / "slow.mp4"
    write_video(path, 12, 0.3125)
    cap = cv2.VideoCapture(str(path))
    said = cap.get(cv2.CAP_PROP_FPS)
    cap.release()
    assert said == pytest.approx(0.3125, abs=0.001)  # what OpenCV reports of such a file

    frames = read_all(path)
    # its frames' timestamps are 3.2 s apart too: neither is a rate a person is tracked at
    assert [f.t_s for f in frames] == pytest.approx([i / 30 for i in range(12)])
    assert [number_of(f.image) for f in frames] == list(range(12))  # the frames read ahead too, in order
    assert len(warnings_logged) == 1
    assert str(path) in warnings_logged[0] and f"{said:g} FPS" in warnings_logged[0]
    assert "using the default 30 FPS" in warnings_logged[0]
    assert sources.video_fps(path) == 30.0


def test_an_absurd_container_frame_rate_is_replaced_by_the_frames_timestamps(tmp_path, monkeypatch, warnings_logged):
    path = tmp_path / "v.mp4"
    write_video(path, 12, 15)
    real = cv2.VideoCapture
    monkeypatch.setattr(cv2, "VideoCapture", lambda p: EditedCapture(real, p, fps=1000.0))  # a broken header

    frames = read_all(path)
    assert [f.t_s for f in frames] == pytest.approx([i / 15 for i in range(12)])
    assert warnings_logged == [
        f"{path}: the container says 1000 FPS (outside 1-240); using 15 FPS from the frames' timestamps"
    ]
    assert sources.video_fps(path) == pytest.approx(15)


# ---------------------------------------------------------------- image folders


def test_unreadable_images_of_a_folder_are_bad_frames(tmp_path, warnings_logged):
    for i in range(6):
        p = tmp_path / f"img_{i:02d}.png"
        if i in (1, 3, 4):
            p.write_bytes(b"not a png")
        else:
            cv2.imwrite(str(p), numbered(i))

    stats = SourceStats()
    frames = list(sources.image_folder_frames(tmp_path, fps=10, stats=stats, front_end=StubFrontEnd()))
    assert [f.index for f in frames] == [0, 2, 5] and stats.bad == {"unreadable image": 3}
    assert sum("not a readable image" in m for m in warnings_logged) == 1  # logged once, the rest counted
    with pytest.raises(TooManyBadFrames, match="img_04.png"):  # two in a row: broken, not noisy
        list(sources.image_folder_frames(tmp_path, stats=SourceStats(max_bad_in_row=2), front_end=StubFrontEnd()))


# ---------------------------------------------------------------- cameras


class FakeDevice:
    """A camera: a script of reads ("ok", "fail", or an image to deliver as it is) shared by
    every capture opened on it; ``opens`` says which openings succeed (default: all)."""

    def __init__(self, script, opens=None, read_s=0.005):
        self.script, self.opens, self.read_s = list(script), list(opens or []), read_s
        self.delivered = 0
        self.opened_at: list[float] = []
        self.captures: list[FakeCapture] = []

    def open(self, index):
        assert index == 0
        self.opened_at.append(time.monotonic())
        cap = FakeCapture(self, self.opens.pop(0) if self.opens else True)
        self.captures.append(cap)
        return cap


class FakeCapture:
    def __init__(self, device, opened):
        self.device, self.opened = device, opened

    def isOpened(self):
        return self.opened

    def read(self):
        time.sleep(self.device.read_s)
        if not self.opened or not self.device.script:
            return False, None
        step = self.device.script.pop(0)
        if isinstance(step, np.ndarray):
            return True, step
        if step == "fail":
            return False, None
        self.device.delivered += 1
        return True, numbered(self.device.delivered)

    def release(self):
        self.opened = False


def camera(device, stats, **kw):
    return sources.camera_frames(0, stats=stats, front_end=StubFrontEnd(), capture_factory=device.open, **kw)


def test_a_camera_that_stops_delivering_ends_the_source_with_a_recording_error():
    device = FakeDevice(["ok"] * 5 + ["fail"] * 20 + ["ok"] * 5)
    stats, frames = SourceStats(), []
    with pytest.raises(RecordingError, match="^camera 0 stopped delivering frames$"):
        for f in camera(device, stats):
            frames.append(f)
    assert len(frames) == stats.frames and stats.frames + stats.dropped == 5  # the frames before, then the error
    assert len(device.captures) == 1 and not device.captures[0].opened  # released


def test_with_reconnect_a_lost_camera_is_reopened_and_logged_once_per_outage(monkeypatch, warnings_logged):
    monkeypatch.setattr(sources, "_REOPEN_DELAYS_S", (0.001,))
    device = FakeDevice(["ok"] * 5 + ["fail"] * 20 + ["ok"] * 5)
    stats, frames = SourceStats(), []
    with closing(camera(device, stats, reconnect=True, max_s=10.0)) as source:
        for f in source:
            frames.append(f)
            if number_of(f.image) == 10:  # the newest image is never dropped: the last one comes
                break
    assert len(frames) == stats.frames and stats.frames + stats.dropped == 10
    assert len(warnings_logged) == 2 and warnings_logged[0] == "camera 0 lost; reopening"
    assert warnings_logged[1].startswith("camera 0 back after ")
    assert len(device.captures) > 1 and not any(c.opened for c in device.captures[:-1])  # released before reopening
    assert not stats.bad  # the failed reads of an outage are no bad frames


def test_a_lost_camera_is_reopened_after_0_5_1_and_2_s():
    device = FakeDevice(["ok"] * 3 + ["fail"] * 5 + ["ok"] * 3, opens=[True, False, False, True])
    t_of = {}
    with closing(camera(device, SourceStats(), reconnect=True, max_s=15.0)) as source:
        for f in source:
            t_of[number_of(f.image)] = f.t_s
            if number_of(f.image) == 6:
                break
    waits = np.diff(device.opened_at[1:])  # from the first reopening to the next ones
    assert len(device.opened_at) == 4 and waits == pytest.approx([1.0, 2.0], abs=0.3)
    # the outage: 5 failed reads 0.05 s apart, then 0.5 + 1 + 2 s of waits; 3 and 6 are never dropped
    assert t_of[6] - t_of[3] == pytest.approx(0.2 + 0.5 + 1 + 2, abs=0.4)


def test_a_camera_s_failed_reads_and_unusable_frames_are_bad_frames():
    empty = np.zeros((0, 0, 3), np.uint8)
    device = FakeDevice(["ok"] * 3 + ["fail"] * 2 + ["ok", empty] + ["ok"] * 3, read_s=0.02)
    stats, frames = SourceStats(), []
    with pytest.raises(RecordingError, match="stopped delivering frames"):  # the script's end
        for f in camera(device, stats):
            frames.append(f)
    assert stats.bad == {"failed camera read": 2, "unusable camera frame": 1}
    assert stats.frames + stats.dropped == 7 == device.delivered


def test_a_camera_whose_read_blocks_ends_the_source_after_2_s():
    release = threading.Event()

    class Blocking(FakeCapture):
        def read(self):
            if self.device.delivered == 3:
                release.wait(10.0)  # a read that hangs (OpenCV's timeout is longer)
            return super().read()

    device = FakeDevice(["ok"] * 4)
    cap = Blocking(device, True)
    stats, frames, t0 = SourceStats(), [], time.monotonic()
    try:
        with pytest.raises(RecordingError, match="camera 0 stopped delivering frames"):
            for f in sources.camera_frames(0, stats=stats, front_end=StubFrontEnd(), capture_factory=lambda i: cap):
                frames.append(f)
        assert 1.9 < time.monotonic() - t0 < 4.0 and stats.frames + stats.dropped == 3
    finally:
        release.set()
