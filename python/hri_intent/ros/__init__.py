"""ROS: the system as a ROS 1 node or a ROS 2 node publishing ROS4HRI
(REP-155) topics, the same topics recorded as a ROS 2 bag (MCAP), ROS image
topics or bags as sources, and the robot's side of the behaviour on ROS.

Importing this package loads neither rospy, cyclonedds nor mcap; each part
imports what it needs when used and a missing one is a :class:`RosUnavailable`
naming what to install. The command line uses the functions below:
``add_arguments`` (its options), ``open_source`` (``ros:/topic``,
``ros2:/topic`` and ``bag.mcap:/topic`` sources), ``make_sinks`` (``--ros``,
``--ros2``, ``--record-mcap``), whose sinks the run loop feeds, and
``make_robot`` (``--robot ros``).

Modules: :mod:`.topics` (state -> messages, pure), :mod:`.sink` (the run
loop's hook), :mod:`.messages` (definitions, genpy), :mod:`.node` (ROS 1,
rospy), :mod:`.dds` (ROS 2's conventions on DDS, cyclonedds), :mod:`.ros2`
(the ROS 2 sink and image source), :mod:`.robot` (the robot's topics),
:mod:`.mcap_io` (MCAP), :mod:`.images` (ROS images -> the front end).
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ..extras import ExtraUnavailable
from ..vision.config import VisionConfig

__all__ = ["RosUnavailable", "add_arguments", "is_source", "is_live", "open_source", "make_sinks", "make_robot"]


class RosUnavailable(ExtraUnavailable):
    """ROS 1 (Debian's rospy), the ros2 extra or the mcap extra is not installed,
    no ROS master answers, or DDS cannot start: the command cannot run here (a
    one-line error, exit 2)."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("ROS")
    g.add_argument(
        "--ros",
        action="store_true",
        help="run as a ROS 1 node publishing the ROS4HRI topics (needs rospy and a running roscore)",
    )
    g.add_argument(
        "--ros2",
        action="store_true",
        help="run as a ROS 2 node publishing the ROS4HRI topics on DDS (needs the ros2 extra; no ROS 2 install; "
        "ROS_DOMAIN_ID, CYCLONEDDS_URI)",
    )
    g.add_argument(
        "--ros2-distro",
        default=None,
        metavar="DISTRO",
        help="the ROS 2 distribution of the robot (humble, jazzy, ...; default: $ROS_DISTRO, else jazzy): "
        "the layout of the node's ros_discovery_info",
    )
    g.add_argument(
        "--record-mcap", type=Path, metavar="OUT.mcap", help="write the same topics to a ROS 2 bag (MCAP, CDR)"
    )
    g.add_argument(
        "--fast",
        action="store_true",
        help="with --ros / --ros2: publish a recording as fast as it runs, not at its own pace",
    )
    g.add_argument(
        "--camera-frame",
        default="camera",
        help="frame id of the camera (optical frame: x right, y down, z forward) for headers and TF",
    )


def is_source(spec: str) -> bool:
    """A ROS 1 or ROS 2 image topic (``ros:/camera/image_raw``, ``ros2:/camera/image_raw``) or a bag
    topic (``bag.mcap:/camera/image_raw``)."""
    return spec.startswith(("ros:", "ros2:")) or ".mcap:" in spec


def is_live(spec: str) -> bool:
    """A ROS image topic: frames come at the camera's pace, never waited for."""
    return spec.startswith(("ros:", "ros2:"))


def open_source(
    spec: str,
    stats: Any = None,
    vision: VisionConfig | None = None,
    reconnect: bool = False,
    distro: str | None = None,
    **vision_options,
) -> Iterable[Any]:
    """Frames from a ROS image topic or an MCAP bag's image topic, through the
    MediaPipe front end with the settings ``vision`` (``vision_options``: its deprecated keywords).
    ``reconnect``: a ROS topic that falls silent is waited for, not the end of the source; ``distro``: a
    ROS 2 source's distribution (``--ros2-distro``)."""
    from .images import make_front_end

    def front_end():
        return make_front_end(vision, **vision_options)

    if spec.startswith("ros:"):
        from .node import RosImageSource

        return RosImageSource(spec[len("ros:") :], front_end, stats=stats, reconnect=reconnect)
    if spec.startswith("ros2:"):
        from .ros2 import Ros2ImageSource

        return Ros2ImageSource(spec[len("ros2:") :], front_end, stats=stats, reconnect=reconnect, distro=distro)
    from .mcap_io import BagImageSource

    path, topic = spec.split(".mcap:", 1)
    return BagImageSource(path + ".mcap", topic, front_end, stats=stats)


def make_sinks(args: argparse.Namespace, frames: Any, live: bool) -> list[Any]:
    """The sinks ``--ros``, ``--ros2`` and ``--record-mcap`` ask for. A ROS node paces a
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
    if getattr(args, "ros2", False):
        from .ros2 import Ros2Sink

        sinks.append(
            Ros2Sink(
                camera_frame=args.camera_frame,
                pace=not (args.fast or live),
                source_origin_s=clock,
                ack_wait_s=0.0 if live else 1.0,
                distro=args.ros2_distro,
            )
        )
    if args.record_mcap is not None:
        from .mcap_io import McapSink

        sinks.append(McapSink(args.record_mcap, camera_frame=args.camera_frame, source_origin_s=clock))
    return sinks


def make_robot(args: argparse.Namespace) -> Any:
    """``--robot ros``: the behaviour's actions and the hand's touch on the ROS the run uses (``--ros``,
    ``--ros2``, or both); a one-line error with neither."""
    ros1, ros2 = bool(getattr(args, "ros", False)), bool(getattr(args, "ros2", False))
    if not (ros1 or ros2):
        raise RosUnavailable("--robot ros needs --ros (ROS 1) or --ros2 (ROS 2): the ROS its topics are on")
    from .robot import RosRobot

    return RosRobot(ros1=ros1, ros2=ros2, distro=getattr(args, "ros2_distro", None))
