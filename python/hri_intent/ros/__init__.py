"""ROS: the system as a ROS 1 node publishing ROS4HRI (REP-155) topics, the
same topics recorded as a ROS 2 bag (MCAP), and ROS image topics or bags as
sources.

Importing this package loads neither rospy nor mcap; each part imports what
it needs when used and a missing one is a :class:`RosUnavailable` naming
what to install. The command line uses the three functions below:
``add_arguments`` (its options), ``open_source`` (``ros:/topic`` and
``bag.mcap:/topic`` sources) and ``make_sinks`` (``--ros``,
``--record-mcap``), whose sinks the run loop feeds.

Modules: :mod:`.topics` (state -> messages, pure), :mod:`.sink` (the run
loop's hook), :mod:`.messages` (definitions, genpy), :mod:`.node` (rospy),
:mod:`.mcap_io` (MCAP), :mod:`.images` (ROS images -> the front end).
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ..extras import ExtraUnavailable
from ..vision.config import VisionConfig

__all__ = ["RosUnavailable", "add_arguments", "is_source", "open_source", "make_sinks"]


class RosUnavailable(ExtraUnavailable):
    """ROS 1 (Debian's rospy) or the mcap extra is not installed, or no ROS
    master answers: the command cannot run here (a one-line error, exit 2)."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("ROS")
    g.add_argument(
        "--ros",
        action="store_true",
        help="run as a ROS 1 node publishing the ROS4HRI topics (needs rospy and a running roscore)",
    )
    g.add_argument(
        "--record-mcap", type=Path, metavar="OUT.mcap", help="write the same topics to a ROS 2 bag (MCAP, CDR)"
    )
    g.add_argument(
        "--fast", action="store_true", help="with --ros: publish a recording as fast as it runs, not at its own pace"
    )
    g.add_argument(
        "--camera-frame",
        default="camera",
        help="frame id of the camera (optical frame: x right, y down, z forward) for headers and TF",
    )


def is_source(spec: str) -> bool:
    """A ROS image topic (``ros:/camera/image_raw``) or a bag topic (``bag.mcap:/camera/image_raw``)."""
    return spec.startswith("ros:") or ".mcap:" in spec


def open_source(
    spec: str, stats: Any = None, vision: VisionConfig | None = None, reconnect: bool = False, **vision_options
) -> Iterable[Any]:
    """Frames from a ROS image topic or an MCAP bag's image topic, through the
    MediaPipe front end with the settings ``vision`` (``vision_options``: its deprecated keywords).
    ``reconnect``: a ROS topic that falls silent is waited for, not the end of the source."""
    from .images import make_front_end

    def front_end():
        return make_front_end(vision, **vision_options)

    if spec.startswith("ros:"):
        from .node import RosImageSource

        return RosImageSource(spec[len("ros:") :], front_end, stats=stats, reconnect=reconnect)
    from .mcap_io import BagImageSource

    path, topic = spec.split(".mcap:", 1)
    return BagImageSource(path + ".mcap", topic, front_end, stats=stats)


def make_sinks(args: argparse.Namespace, frames: Any, live: bool) -> list[Any]:
    """The sinks ``--ros`` and ``--record-mcap`` ask for. A ROS node paces a
    recording (not a ``live`` camera or topic) unless ``--fast``, and a
    recording's messages wait for the node's publisher when it falls behind
    (a live source's oldest are dropped); stamps follow the source's own
    clock when it has one (``frames.origin_s``)."""
    sinks: list[Any] = []
    clock = (lambda: frames.origin_s) if hasattr(frames, "origin_s") else None
    if args.ros:
        from .node import Ros1Sink

        sinks.append(
            Ros1Sink(
                camera_frame=args.camera_frame,
                pace=not (args.fast or live),
                source_origin_s=clock,
                full_wait_s=0.0 if live else 1.0,
            )
        )
    if args.record_mcap is not None:
        from .mcap_io import McapSink

        sinks.append(McapSink(args.record_mcap, camera_frame=args.camera_frame, source_origin_s=clock))
    return sinks
