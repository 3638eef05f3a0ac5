"""The run loop's hook: a sink turns each processed frame and each event into
:mod:`.topics` messages and writes them (ROS 1 publishers, an MCAP file).

The run loop calls ``on_frame(frame, system)`` after ``system.step(frame)``,
``on_events(events)`` with every list of events it emits (including those of
``system.finish()``) and ``close()`` at the end.

Time: a message's stamp (ns since the epoch) is the origin plus ``t``, the
source's time (s since its start); the origin is the wall clock at the first
frame, or the source's own clock (``source_origin_s``: a ROS image topic's
or a bag's first stamp) when it has one. With ``pace`` a recording is replayed at its own pace: ``on_frame``
waits until the wall clock reaches the frame's time.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from typing import Any

from .topics import Message, event_messages, frame_messages

__all__ = ["MessageSink"]


class MessageSink:
    def __init__(
        self,
        camera_frame: str = "camera",
        pace: bool = False,
        source_origin_s: Callable[[], float | None] | None = None,
    ):
        self.camera_frame, self.pace = camera_frame, pace
        self._source_origin_s = source_origin_s
        self.origin_ns: int | None = None
        self._wall0 = self._t0 = 0.0
        self.counts: dict[str, int] = {}  # messages written per topic

    def _start(self, t: float) -> None:
        origin = self._source_origin_s() if self._source_origin_s is not None else None
        self.origin_ns = round(1e9 * origin) if origin is not None else time.time_ns() - round(1e9 * t)
        self._wall0, self._t0 = time.monotonic(), t

    def _stamp_ns(self, t: float) -> int:
        return self.origin_ns + round(1e9 * t)

    def on_frame(self, frame: Any, system: Any) -> None:
        t = float(frame.t_s)
        if t != system.t:  # the system skipped this frame (time went backwards)
            return
        if self.origin_ns is None:
            self._start(t)
        if self.pace:
            wait = self._wall0 + (t - self._t0) - time.monotonic()
            if wait > 0:
                time.sleep(wait)
        ns = self._stamp_ns(t)
        for m in frame_messages(ns, frame, system.people, self.camera_frame):
            self._put(m, ns)

    def on_events(self, events: list[Mapping[str, Any]]) -> None:
        if not events:
            return
        if self.origin_ns is None:
            self._start(float(events[0]["t"]))
        for e in events:
            for m in event_messages([e]):
                self._put(m, self._stamp_ns(float(e["t"])))
            if e["type"] == "person_left":
                self.person_left(e["person"])

    def summary(self) -> str:
        return f"{sum(self.counts.values())} messages on {len(self.counts)} topics"

    def _put(self, m: Message, t_ns: int) -> None:
        self.counts[m.topic] = self.counts.get(m.topic, 0) + 1
        self.write(m, t_ns)

    # ------------------------------------------------ for the subclasses
    def write(self, message: Message, t_ns: int) -> None:
        raise NotImplementedError

    def person_left(self, pid: int) -> None:
        """A person's id retired: its per-person topics end."""

    def close(self) -> None:
        pass
