"""Running the system over a source: events out as JSON lines, an optional
annotated video or window, a progress bar and a summary."""

from __future__ import annotations

import json
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any, TextIO

from ..observations import Frame
from ..progress import ProgressBar
from .events import Event
from .system import InteractionSystem

__all__ = ["run_system"]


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


def run_system(
    system: InteractionSystem,
    frames: Iterable[Frame],
    out: TextIO,
    progress: ProgressBar | None = None,
    save_video: Path | None = None,
    show: bool = False,
    sinks: Sequence[Any] = (),
) -> dict[str, Any]:
    """``sinks`` (e.g. hri_intent.ros's publishers): ``on_frame(frame, system)``
    after each step, ``on_events(events)`` with each batch of events, ``close()`` at the end."""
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
        for s in sinks:
            s.on_events(events)

    annotating = save_video is not None or show
    if annotating:
        from .annotate import draw_frame
    held: list = []  # (t_s, annotated image, size) until the writer opens
    t0 = time.perf_counter()
    n = 0
    try:
        for f in frames:
            ev = system.step(f)
            for s in sinks:
                s.on_frame(f, system)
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
                progress.update(n, f"source time {f.t_s:.1f} s")
        emit(system.finish())
        if writer is None and held:
            writer = _open_writer(held, save_video, show)
    finally:
        for s in sinks:
            s.close()
        if writer is not None:
            writer.close()
        if progress is not None:
            progress.close()
    wall = time.perf_counter() - t0
    return {"frames": n, "wall_s": wall, "fps": n / wall if wall > 0 else 0.0, **counts}
