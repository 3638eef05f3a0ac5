"""Running the system over a source: events out as JSON lines, an optional
annotated video or window, a progress line and a summary."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any, Iterable, TextIO

from ..observations import Frame
from .events import Event
from .system import InteractionSystem

__all__ = ["Progress", "run_system"]


class Progress:
    """One self-overwriting stderr line: frames done and processing rate."""

    def __init__(self, stream: TextIO, every_s: float = 0.5):
        self.stream, self.every_s = stream, every_s
        self._t0 = self._last = time.perf_counter()

    def update(self, frames: int, t_s: float, force: bool = False) -> None:
        now = time.perf_counter()
        if not force and now - self._last < self.every_s:
            return
        self._last = now
        rate = frames / max(now - self._t0, 1e-9)
        self.stream.write(f"\r{frames} frames, source time {t_s:7.1f} s, {rate:8.1f} frames/s")
        self.stream.flush()

    def close(self) -> None:
        self.stream.write("\n")
        self.stream.flush()


RATE_FRAMES = 30  # frames whose times give the annotated video's rate
DEFAULT_FPS = 30.0  # a single frame has no rate


def source_fps(times_s: list[float]) -> float:
    """Frames per second from frame times (s): frames - 1 over the time they span."""
    if len(times_s) < 2 or not times_s[-1] > times_s[0]:
        return DEFAULT_FPS
    return (len(times_s) - 1) / (times_s[-1] - times_s[0])


def _open_writer(held: list, save_video: Path | None, show: bool):
    from .annotate import FrameWriter

    writer = FrameWriter(save_video, show, held[0][2], fps=source_fps([t for t, _, _ in held]))
    for _, img, _ in held:
        writer.write(img)
    held.clear()
    return writer


def run_system(system: InteractionSystem, frames: Iterable[Frame], out: TextIO, progress: Progress | None = None,
               save_video: Path | None = None, show: bool = False) -> dict[str, Any]:
    writer = None
    counts = {"events": 0, "gestures": 0, "robot_actions": 0}
    last_events: list[Event] = []

    def emit(events: list[Event]) -> None:
        for e in events:
            out.write(json.dumps(e.to_dict()) + "\n")
            counts["events"] += 1
            counts["gestures"] += e["type"] == "gesture"
            counts["robot_actions"] += e["type"] == "robot_action"
        out.flush()

    annotating = save_video is not None or show
    if annotating:
        from .annotate import draw_frame
    held: list = []  # (t_s, annotated image, size) until the writer opens
    t0 = time.perf_counter()
    n = 0
    try:
        for f in frames:
            ev = system.step(f)
            emit(ev)
            n += 1
            if annotating:
                last_events = (last_events + ev)[-6:]
                img = draw_frame(f, system, last_events)
                if writer is None:
                    # the writer opens once the source's rate is known: from the first frames' times
                    # (a video file's own rate; a camera's measured rate)
                    held.append((f.t_s, img, f.image_size))
                    if len(held) >= RATE_FRAMES:
                        writer = _open_writer(held, save_video, show)
                else:
                    writer.write(img)
            if progress is not None:
                progress.update(n, f.t_s)
        emit(system.finish())
        if writer is None and held:
            writer = _open_writer(held, save_video, show)
    finally:
        if writer is not None:
            writer.close()
        if progress is not None:
            progress.update(n, system.t, force=True)
            progress.close()
    wall = time.perf_counter() - t0
    return {"frames": n, "wall_s": wall, "fps": n / wall if wall > 0 else 0.0, **counts}
