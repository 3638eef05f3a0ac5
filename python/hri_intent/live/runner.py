"""Running the system over a source: events out as JSON lines, an optional
annotated video or window, a progress bar and a summary.

Every way a run ends is one way: the end of the source, a requested stop
(:class:`StopSignals`: SIGINT, SIGTERM, SIGHUP) or a source that gives up
(too many bad frames) all classify the movements in progress, let everybody
still in view leave (``person_left``), write the summary and finish the
video and the sinks (a bag), so what was recorded stays readable. Events are
written a whole line at a time (:class:`JsonLinesWriter`); a write that fails
(a full disk) is an :class:`~hri_intent.observations.OutputError` naming the
file, and the run still finishes the other outputs.
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import os
import signal
import threading
import time
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any, BinaryIO, TextIO

from ..observations import Frame, OutputError
from ..progress import ProgressBar
from .events import Event
from .system import InteractionSystem

__all__ = ["run_system", "StopSignals", "JsonLinesWriter"]

log = logging.getLogger("hri_intent")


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


class StopSignals:
    """SIGINT, SIGTERM and SIGHUP (Ctrl-C, systemd, ``docker stop``, roslaunch, a closed terminal) ask the run
    to stop: the run loop ends after the frame in hand, or at once while it waits for the source (a camera, a
    ROS topic), and finishes as at the end of the source. A second signal ends the process at once
    (exit 128 + the signal's number: 130, 143, 129). A context manager: the previous handlers come back at the
    end. Signals reach only the main thread: elsewhere it does nothing."""

    SIGNALS = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))

    def __init__(self) -> None:
        self.signum: int | None = None  # the signal that asked to stop
        self._waiting = False  # the run loop waits for the source's next frame
        self._previous: dict[int, Any] = {}

    @property
    def requested(self) -> bool:
        return self.signum is not None

    def _handle(self, signum: int, _frame: Any) -> None:
        if self.signum is not None:
            os._exit(128 + signum)  # the second signal: the user insists
        self.signum = signum
        log.info(f"{signal.Signals(signum).name}: stopping (finishing the outputs; a second signal ends at once)")
        if self._waiting:
            raise StopRequested

    @contextlib.contextmanager
    def waiting(self) -> Iterator[None]:
        """The block in which a signal interrupts at once (the wait for a frame)."""
        self._waiting = True
        try:
            yield
        finally:
            self._waiting = False

    def __enter__(self) -> StopSignals:
        if threading.current_thread() is threading.main_thread():
            for s in self.SIGNALS:
                self._previous[s] = signal.signal(s, self._handle)
        return self

    def __exit__(self, *exc: object) -> None:
        for s, h in self._previous.items():
            signal.signal(s, h)
        self._previous.clear()


class StopRequested(Exception):
    """Raised by :class:`StopSignals` into a wait for the source's next frame."""


class JsonLinesWriter:
    """JSON lines to a stream, each line whole or not at all: to a binary file (``open(path, "wb",
    buffering=0)``, as the CLI opens ``--events``) each line is written straight to the file, and a line that
    fails is taken back (the file cut at the end of the last whole line); to a text stream (stdout) each line
    is one write, flushed. A failed write is an OutputError naming ``name`` and the cause."""

    def __init__(self, out: TextIO | BinaryIO, name: str):
        self.out, self.name = out, name
        self.lines = 0
        self._binary = not isinstance(out, io.TextIOBase)
        self._end = out.tell() if self._binary and out.seekable() else None

    def write(self, record: dict) -> None:
        line = json.dumps(record) + "\n"
        try:
            if self._binary:
                data = memoryview(line.encode("utf-8"))
                while data:
                    n = self.out.write(data)
                    data = data[n:]
            else:
                self.out.write(line)
                self.out.flush()
        except BrokenPipeError:
            raise
        except OSError as e:
            self._take_back()
            raise OutputError(f"cannot write the events to {self.name}: {e.strerror or e}") from None
        self.lines += 1
        if self._end is not None:
            self._end += len(line.encode("utf-8"))

    def _take_back(self) -> None:
        if self._end is not None:
            with contextlib.suppress(OSError, ValueError):
                os.ftruncate(self.out.fileno(), self._end)


def run_system(
    system: InteractionSystem,
    frames: Iterable[Frame],
    out: TextIO | JsonLinesWriter,
    progress: ProgressBar | None = None,
    save_video: Path | None = None,
    show: bool = False,
    sinks: Sequence[Any] = (),
    stop: StopSignals | None = None,
    max_seconds: float | None = None,
) -> dict[str, Any]:
    """``sinks`` (e.g. hri_intent.ros's publishers): ``on_frame(frame, system)``
    after each step, ``on_events(events)`` with each batch of events, ``close()`` at the end.
    ``stop``: the signals that end the run early (the CLI's); the summary's ``stopped`` names the signal.
    ``max_seconds``: the run ends after the frame this many seconds of source time after the first.
    Every output is finished however the run ends; the first error (a failed write, a source that gave up)
    is raised after that."""
    writer = None
    lines = out if isinstance(out, JsonLinesWriter) else JsonLinesWriter(out, getattr(out, "name", "the output"))
    counts = {"events": 0, "gestures": 0, "robot_actions": 0}
    last_events: list[Event] = []

    def emit(events: list[Event]) -> None:
        for s in sinks:
            s.on_events(events)
        for e in events:
            lines.write(e.to_dict())
            counts["events"] += 1
            counts["gestures"] += e["type"] == "gesture"
            counts["robot_actions"] += e["type"] == "robot_action"

    annotating = save_video is not None or show
    if annotating:
        from .annotate import draw_frame
    held: list = []  # (t_s, annotated image, size) until the writer opens
    t0 = time.perf_counter()
    n = 0
    stop = stop or StopSignals()  # never entered: nothing asks to stop
    it = iter(frames)
    failure: BaseException | None = None
    t_first: float | None = None
    try:
        while not stop.requested:
            try:
                with stop.waiting():
                    f = next(it)
            except (StopIteration, StopRequested):
                break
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
            t_first = f.t_s if t_first is None else t_first
            if max_seconds is not None and f.t_s - t_first >= max_seconds:
                break
    except Exception as e:  # the source gave up, or a write failed: finish what can be finished, then say why
        failure = e
    finally:
        with contextlib.suppress(Exception):
            close = getattr(it, "close", None)  # the source lets go of the camera / graphs now
            if close is not None:
                close()
        try:
            if failure is None or not isinstance(failure, OutputError):
                emit(system.finish())
            if writer is None and held:
                writer = _open_writer(held, save_video, show)
        except Exception as e:
            failure = failure or e
        for closing in [*(s.close for s in sinks), *([writer.close] if writer is not None else []), system.close]:
            try:
                closing()
            except Exception as e:  # a video or bag that cannot be finished is reported, the others still close
                failure = failure or e
        if progress is not None:
            progress.close()
    wall = time.perf_counter() - t0
    summary = {"frames": n, "wall_s": wall, "fps": n / wall if wall > 0 else 0.0, **counts}
    summary["stopped"] = signal.Signals(stop.signum).name if stop.requested else None
    if failure is not None:
        failure.summary = summary  # type: ignore[attr-defined]
        raise failure
    return summary
