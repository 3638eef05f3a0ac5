"""ROS 2 on the wire without a ROS 2 install: Cyclone DDS's Python binding
(``pip install 'hri_intent[ros2]'``: ``cyclonedds``) with ROS 2's conventions,
so that a ROS 2 node of any middleware (rmw_cyclonedds, rmw_fastrtps) sees
this process as one of its own:

* a ROS topic ``/a/b`` is the DDS topic ``rt/a/b``; a type ``pkg/Name`` is
  ``pkg::msg::dds_::Name_``, its fields as the ROS 2 ``.msg`` in ``msg/ros2/``
  (one IDL struct per message, unkeyed, final);
* samples are plain CDR (XCDR1, little-endian, encapsulation ``00 01``): a
  writer that offered XCDR2 only would be matched by Humble's readers and
  deliver nothing, so the data representation QoS names XCDR1 alone;
* QoS as ROS 2's profiles (:data:`QOS_TABLE`): the default (reliable,
  volatile, keep last 10) for streams, transient-local keep-last-1 for
  latched topics (a person's ``face_id``, ``body_id``; ``/humans/persons/known``);
* the node announces itself on ``ros_discovery_info`` (rmw_dds_common's
  ParticipantEntitiesInfo: the participant's GUID and, for its one node, the
  GUIDs of its readers and writers) each time they change, transient-local,
  so ``ros2 node list`` and ``ros2 node info`` show it. The GUID field is 24
  bytes up to Humble and 16 from Iron on: ``ROS_DISTRO`` (or the caller)
  chooses;
* the domain is ``ROS_DOMAIN_ID`` (0 when unset, as ROS 2), the network
  Cyclone DDS's own configuration: ``CYCLONEDDS_URI`` (README: ROS 2).

One :class:`Ros2Node` per process (:func:`acquire_node`) carries the sink,
an image source and the robot's topics, as one ROS 2 node would.
"""

from __future__ import annotations

import functools
import logging
import os
import re
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from . import RosUnavailable
from .messages import definition

log = logging.getLogger("hri_intent")

__all__ = [
    "cyclonedds",
    "dds_topic",
    "dds_type_name",
    "dds_type",
    "to_dds",
    "from_dds",
    "QosProfile",
    "DEFAULT_QOS",
    "LATCHED_QOS",
    "SENSOR_QOS",
    "QOS_TABLE",
    "domain_id",
    "gid_size",
    "Ros2Node",
    "matched_subscriptions",
    "wait_for_readers",
    "acquire_node",
    "release_node",
]

DISCOVERY_TOPIC = "ros_discovery_info"  # rmw_dds_common's graph topic (no "rt/": not a ROS topic)
NODE_NAME, NODE_NAMESPACE = "hri_intent", "/"
# Distributions whose rmw_dds_common/Gid holds 24 bytes (RMW_GID_STORAGE_SIZE before Iron).
GID_24_DISTROS = ("ardent", "bouncy", "crystal", "dashing", "eloquent", "foxy", "galactic", "humble")


def cyclonedds():
    """The cyclonedds module, or the one-line error naming the extra."""
    try:
        import cyclonedds.domain  # noqa: F401
        import cyclonedds.idl  # noqa: F401
        import cyclonedds.pub  # noqa: F401
        import cyclonedds.sub  # noqa: F401
    except ImportError as e:
        raise RosUnavailable(
            "--ros2 and ros2: sources need the ros2 extra: pip install 'hri_intent[ros2]' (cyclonedds 11.0.1; "
            "on Linux aarch64, where PyPI has no wheel, build it against the robot's Cyclone DDS: README, ROS 2)"
        ) from e
    import cyclonedds as module

    return module


def dds_topic(ros_topic: str) -> str:
    """ROS 2's DDS name of a ROS topic: ``/humans/persons/tracked`` -> ``rt/humans/persons/tracked``."""
    if not ros_topic.startswith("/"):
        raise ValueError(f"not an absolute ROS topic: {ros_topic!r}")
    return "rt" + ros_topic


def dds_type_name(msg_type: str) -> str:
    """ROS 2's DDS type name: ``hri_msgs/IdsList`` -> ``hri_msgs::msg::dds_::IdsList_``."""
    pkg, name = msg_type.split("/")
    return f"{pkg}::msg::dds_::{name}_"


# ------------------------------------------------------------------ types from the .msg files

_PRIMITIVES = ("bool", "byte", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64")
_FLOATS = ("float32", "float64")
_FIELD = re.compile(r"^(?P<base>[A-Za-z][\w/]*)(?:<=(?P<strbound>\d+))?(?:\[(?P<le><=)?(?P<n>\d*)\])?$")


@dataclass(frozen=True)
class _Field:
    name: str
    base: str  # a primitive, "string", or "pkg/Type"
    shape: str  # "scalar", "array" (n elements), "sequence" (at most n when n, else unbounded)
    n: int = 0
    string_bound: int = 0

    @property
    def nested(self) -> bool:
        return "/" in self.base


def _fields(msg_type: str, text: str) -> list[_Field]:
    """The fields of a ROS 2 .msg text (constants and comments skipped, defaults ignored)."""
    pkg = msg_type.split("/")[0]
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line or re.match(r"^\S+\s+\w+\s*=", line):
            continue
        typ, name = line.split()[:2]
        m = _FIELD.match(typ)
        if m is None:
            raise ValueError(f"{msg_type}: field type {typ!r} not understood")
        base = m["base"]
        if base == "Header":
            base = "std_msgs/Header"
        elif base not in (*_PRIMITIVES, *_FLOATS, "string") and "/" not in base:
            base = f"{pkg}/{base}"
        if m["n"] is None and not typ.endswith("[]"):
            shape, n = "scalar", 0
        elif m["le"] or m["n"] == "":
            shape, n = "sequence", int(m["n"] or 0)
        else:
            shape, n = "array", int(m["n"])
        out.append(_Field(name, base, shape, n, int(m["strbound"] or 0)))
    return out


def gid_size(distro: str | None = None) -> int:
    """Bytes of rmw_dds_common/Gid in a ROS 2 distribution (``ROS_DISTRO`` when not given): 24 up to Humble,
    else 16."""
    distro = (distro if distro is not None else os.environ.get("ROS_DISTRO", "")).strip().lower()
    return 24 if distro in GID_24_DISTROS else 16


def _text(msg_type: str, gid_bytes: int) -> str:
    text = definition(msg_type, 2)
    if msg_type == "rmw_dds_common/Gid":
        text = text.replace("uint8[16]", f"uint8[{gid_bytes}]")
    return text


@functools.cache
def _spec(msg_type: str, gid_bytes: int = 16) -> tuple[_Field, ...]:
    return tuple(_fields(msg_type, _text(msg_type, gid_bytes)))


@functools.cache
def dds_type(msg_type: str, gid_bytes: int = 16) -> type:
    """The cyclonedds IDL struct of a ROS 2 message ``pkg/Type`` (from ``msg/ros2/``), made once.
    ``gid_bytes``: rmw_dds_common/Gid's size (:func:`gid_size`), for the graph's messages."""
    cyclonedds()
    from cyclonedds.idl import annotations, make_idl_struct, types

    prim = {
        "bool": bool,
        "byte": types.uint8,
        "char": types.uint8,  # ROS 2's char is an unsigned byte
        "int8": types.int8,
        "uint8": types.uint8,
        "int16": types.int16,
        "uint16": types.uint16,
        "int32": types.int32,
        "uint32": types.uint32,
        "int64": types.int64,
        "uint64": types.uint64,
        "float32": types.float32,
        "float64": types.float64,
    }

    def annotation(f: _Field) -> Any:
        if f.nested:
            t: Any = dds_type(f.base, gid_bytes)
        elif f.base == "string":
            t = types.bounded_str[f.string_bound] if f.string_bound else str
        else:
            t = prim[f.base]
        if f.shape == "array":
            return types.array[t, f.n]  # of uint8: read and written as bytes
        if f.shape == "sequence":
            return types.sequence[t, f.n] if f.n else types.sequence[t]
        return t

    pkg, name = msg_type.split("/")
    cls = make_idl_struct(
        f"{pkg}_{name}_", dds_type_name(msg_type), {f.name: annotation(f) for f in _spec(msg_type, gid_bytes)}
    )
    annotations.final(cls)
    cls._ros_type, cls._gid_bytes = msg_type, gid_bytes
    _octets_as_bytes(cls, [f.name for f in _spec(msg_type, gid_bytes) if f.shape == "sequence" and not f.n])
    return cls


def _octets_as_bytes(cls: type, names: list[str]) -> None:
    """An unbounded uint8[] (image data) read and written as one bytes object, not a list of ints (a
    camera image is a million of them). The binding's XTypes description needs the field declared as
    a sequence of uint8, so its codec for the field is swapped for the binding's bytes codec, which
    puts the same CDR on the wire (length, then the octets); where the binding is laid out otherwise
    the list stays (slower, the same bytes)."""
    try:
        from cyclonedds.idl._machinery import BytesMachine, PlainCdrV2SequenceOfPrimitiveMachine
    except ImportError:  # another release of the binding: lists of ints
        return

    idl = cls.__idl__
    idl.populate()
    octets = [f.name for f in _spec(cls._ros_type, cls._gid_bytes) if f.base in ("uint8", "byte", "char")]
    for machine in (getattr(idl, "v1_machine", None), getattr(idl, "v2_machine", None)):
        members = getattr(machine, "members_machines", None)
        if not isinstance(members, dict):
            continue
        for name in names:
            if name in octets and isinstance(members.get(name), PlainCdrV2SequenceOfPrimitiveMachine):
                members[name] = BytesMachine()


def _default(f: _Field, gid_bytes: int) -> Any:
    octets = f.base in ("uint8", "byte", "char")
    if f.shape == "sequence":
        return b"" if octets and not f.n else []
    if f.shape == "array":
        if octets:
            return bytes(f.n)
        return [_scalar_default(f, gid_bytes) for _ in range(f.n)]
    return _scalar_default(f, gid_bytes)


def _scalar_default(f: _Field, gid_bytes: int) -> Any:
    if f.nested:
        return to_dds(dds_type(f.base, gid_bytes), {})
    if f.base == "string":
        return ""
    if f.base == "bool":
        return False
    return 0.0 if f.base in _FLOATS else 0


def to_dds(cls: type, value: Mapping[str, Any]) -> Any:
    """An instance of ``cls`` (:func:`dds_type`) from a :mod:`.topics` dict (ROS 2 field names; a missing
    field takes its zero value)."""
    gid_bytes = cls._gid_bytes
    kwargs = {}
    for f in _spec(cls._ros_type, gid_bytes):
        if f.name not in value:
            kwargs[f.name] = _default(f, gid_bytes)
            continue
        v = value[f.name]
        octets = f.base in ("uint8", "byte", "char")
        if f.nested:
            sub = dds_type(f.base, gid_bytes)
            v = to_dds(sub, v) if f.shape == "scalar" else [to_dds(sub, x) for x in v]
        elif octets and f.shape != "scalar" and not (f.shape == "sequence" and f.n):
            v = bytes(v)
        elif f.base in _FLOATS:
            v = float(v) if f.shape == "scalar" else [float(x) for x in v]
        elif f.shape != "scalar":
            v = list(v)
        kwargs[f.name] = v
    return cls(**kwargs)


def from_dds(sample: Any) -> dict[str, Any]:
    """A received sample as a plain dict (nested messages too; octet fields stay bytes)."""
    out = {}
    for f in _spec(type(sample)._ros_type, type(sample)._gid_bytes):
        v = getattr(sample, f.name)
        if f.nested:
            v = from_dds(v) if f.shape == "scalar" else [from_dds(x) for x in v]
        elif isinstance(v, bytearray):
            v = bytes(v)
        out[f.name] = v
    return out


# ------------------------------------------------------------------ QoS


@dataclass(frozen=True)
class QosProfile:
    """The policies a ROS 2 QoS profile sets (the rest are DDS's defaults, as rmw leaves them)."""

    reliable: bool = True
    transient_local: bool = False
    depth: int = 10

    def qos(self, user_data: bytes = b"") -> Any:
        cyclonedds()
        from cyclonedds.qos import Policy, Qos
        from cyclonedds.util import duration

        policies = [
            Policy.Reliability.Reliable(duration(milliseconds=100)) if self.reliable else Policy.Reliability.BestEffort,
            Policy.Durability.TransientLocal if self.transient_local else Policy.Durability.Volatile,
            Policy.History.KeepLast(self.depth),
            # plain CDR only: Humble's readers (Cyclone DDS 0.9, Fast DDS 2.6) deliver nothing of XCDR2
            Policy.DataRepresentation(use_cdrv0_representation=True),
        ]
        if user_data:
            policies.append(Policy.Userdata(user_data))
        return Qos(*policies)

    def describe(self) -> str:
        return (
            f"{'reliable' if self.reliable else 'best effort'}, "
            f"{'transient local' if self.transient_local else 'volatile'}, keep last {self.depth}"
        )


DEFAULT_QOS = QosProfile()  # rmw_qos_profile_default
LATCHED_QOS = QosProfile(transient_local=True, depth=1)  # ROS 2's "latched": a late subscriber gets the last
SENSOR_QOS = QosProfile(reliable=False, depth=1)  # a reader of camera images: matches reliable and best-effort writers
# What each published topic offers (README: ROS 2); a topic not listed is a stream with the default.
QOS_TABLE = {
    "/humans/{bodies,faces,persons}/tracked": DEFAULT_QOS,
    "/humans/persons/known": LATCHED_QOS,
    "/humans/persons/<id>/engagement_status": DEFAULT_QOS,
    "/humans/persons/<id>/{body_id,face_id}": LATCHED_QOS,
    "/humans/bodies/<id>/skeleton2d": DEFAULT_QOS,
    "/tf": DEFAULT_QOS,
    "/hri_intent/potential_intent": DEFAULT_QOS,
    "/hri_intent/events": DEFAULT_QOS,
    "/hri_intent/robot/actions": DEFAULT_QOS,
    "ros_discovery_info": LATCHED_QOS,
}


def domain_id() -> int:
    """``ROS_DOMAIN_ID`` (0 when unset or empty, as ROS 2); one line for a value that is not a domain."""
    raw = os.environ.get("ROS_DOMAIN_ID", "").strip()
    if not raw:
        return 0
    if not raw.isdigit() or int(raw) > 232:
        raise RosUnavailable(f"ROS_DOMAIN_ID={raw!r} is not a ROS 2 domain id (0..232)")
    return int(raw)


# ------------------------------------------------------------------ the node


def _gid(guid: Any, size: int) -> bytes:
    """A DDS GUID (uuid.UUID: the 12-byte prefix and the 4-byte entity id, in order) as rmw's gid."""
    return guid.bytes.ljust(size, b"\0")


class Ros2Node:
    """One DDS participant as one ROS 2 node (``/hri_intent``): its writers and
    readers by ROS topic, announced on ``ros_discovery_info``. Thread-safe."""

    def __init__(self, name: str = NODE_NAME, namespace: str = NODE_NAMESPACE, distro: str | None = None):
        cyclonedds()
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.qos import Policy, Qos

        self.name, self.namespace = name, namespace
        self.domain_id = domain_id()
        self.gid_bytes = gid_size(distro)
        self._lock = threading.RLock()
        try:
            # enclave: what rmw puts in a participant's user data (ROS 2 security's default enclave)
            self.participant = DomainParticipant(self.domain_id, qos=Qos(Policy.Userdata(b"enclave=/;")))
        except Exception as e:  # a bad CYCLONEDDS_URI, no usable interface: Cyclone says why in its log
            raise RosUnavailable(f"cannot join DDS domain {self.domain_id} (check CYCLONEDDS_URI): {e}") from None
        self._topics: dict[str, list[Any]] = {}  # DDS topic name -> [Topic, users]
        self._writers: dict[int, Any] = {}  # id(writer) -> writer, in creation order
        self._readers: dict[int, Any] = {}
        self._closed = False
        info_type = dds_type("rmw_dds_common/ParticipantEntitiesInfo", self.gid_bytes)
        self._info_type = info_type
        self._info_topic = self._topic(DISCOVERY_TOPIC, info_type)
        from cyclonedds.pub import DataWriter

        self._info_writer = DataWriter(self.participant, self._info_topic, LATCHED_QOS.qos())
        self.announce()

    @property
    def guid(self) -> Any:
        return self.participant.guid

    def _topic(self, name: str, cls: type) -> Any:
        from cyclonedds.topic import Topic

        entry = self._topics.get(name)
        if entry is None:
            entry = self._topics[name] = [Topic(self.participant, name, cls), 0]
        entry[1] += 1
        return entry[0]

    def _drop_topic(self, name: str) -> None:
        entry = self._topics.get(name)
        if entry is not None:
            entry[1] -= 1
            if entry[1] <= 0:
                _delete(self._topics.pop(name)[0])

    def writer(self, ros_topic: str, msg_type: str, profile: QosProfile = DEFAULT_QOS) -> Any:
        """A writer of ``msg_type`` on ``ros_topic`` with the QoS ``profile``, announced."""
        from cyclonedds.pub import DataWriter

        with self._lock:
            name = dds_topic(ros_topic)
            w = DataWriter(self.participant, self._topic(name, dds_type(msg_type)), profile.qos())
            w._ros_topic, w._dds_topic, w._profile = ros_topic, name, profile
            self._writers[id(w)] = w
            self.announce()
            return w

    def reader(
        self,
        ros_topic: str,
        msg_type: str,
        profile: QosProfile = DEFAULT_QOS,
        on_sample: Callable[[Any], None] | None = None,
    ) -> Any:
        """A reader of ``msg_type`` on ``ros_topic``, announced; ``on_sample(sample)`` is called (on Cyclone's
        thread) for each sample as it arrives, which it takes (a writer's end, a sample without data, is not
        passed on)."""
        from cyclonedds.core import Listener
        from cyclonedds.sub import DataReader

        with self._lock:
            name = dds_topic(ros_topic)
            listener = None
            if on_sample is not None:
                from cyclonedds.internal import InvalidSample

                def on_data_available(reader: Any) -> None:
                    for s in reader.take(N=64):
                        if not isinstance(s, InvalidSample):  # a writer gone: no data
                            on_sample(s)

                listener = Listener(on_data_available=on_data_available)
            r = DataReader(self.participant, self._topic(name, dds_type(msg_type)), profile.qos(), listener=listener)
            r._ros_topic, r._dds_topic, r._listener_ref = ros_topic, name, listener
            self._readers[id(r)] = r
            self.announce()
            return r

    def delete(self, entity: Any) -> None:
        """A writer or reader of this node ends (its topic too once nobody uses it)."""
        with self._lock:
            if self._writers.pop(id(entity), None) is None and self._readers.pop(id(entity), None) is None:
                return
            _delete(entity)
            self._drop_topic(entity._dds_topic)
            self.announce()

    def announce(self) -> None:
        """Tell the ROS 2 graph this node's readers and writers (rmw_dds_common ParticipantEntitiesInfo)."""
        with self._lock:
            if self._closed:
                return
            n = self.gid_bytes
            node = {
                "node_namespace": self.namespace,
                "node_name": self.name,
                "reader_gid_seq": [{"data": _gid(r.guid, n)} for r in self._readers.values()],
                "writer_gid_seq": [{"data": _gid(w.guid, n)} for w in self._writers.values()],
            }
            info = {"gid": {"data": _gid(self.guid, n)}, "node_entities_info_seq": [node]}
            self._info_writer.write(to_dds(self._info_type, info))

    def remote_subscriptions(self, dds_topic_names: set[str]) -> dict[str, set[Any]]:
        """The GUIDs of the alive DDS readers of other participants on these topics, by topic."""
        from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsSubscription
        from cyclonedds.core import InstanceState, ReadCondition, SampleState, ViewState

        with self._lock:
            if not hasattr(self, "_sub_reader"):
                self._sub_reader = BuiltinDataReader(self.participant, BuiltinTopicDcpsSubscription)
                self._sub_alive = ReadCondition(self._sub_reader, SampleState.Any | ViewState.Any | InstanceState.Alive)
            samples = self._sub_reader.read(N=10_000, condition=self._sub_alive)
        out: dict[str, set[Any]] = {t: set() for t in dds_topic_names}
        for s in samples:
            if s.topic_name in out and s.participant_key != self.guid:
                out[s.topic_name].add(s.key)
        return out

    def close(self) -> None:
        """Leave the domain: every reader and writer ends, then the participant."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            for e in [*self._readers.values(), *self._writers.values()]:
                _delete(e)
            self._readers.clear()
            self._writers.clear()
            _delete(self._info_writer)
            for entry in self._topics.values():
                _delete(entry[0])
            self._topics.clear()
            if hasattr(self, "_sub_reader"):
                _delete(self._sub_alive)
                _delete(self._sub_reader)
            _delete(self.participant)


def matched_subscriptions(writer: Any) -> set[Any]:
    """The GUIDs of the readers matched by a writer."""
    out = set()
    for h in writer.get_matched_subscriptions():
        data = writer.get_matched_subscription_data(h)
        if data is not None:
            out.add(data.key)
    return out


def wait_for_readers(node: Ros2Node, writers: list[Any], timeout_s: float, settle_s: float = 0.5) -> list[str]:
    """Wait until every reader on the network for the writers' topics has been matched for ``settle_s``
    (discovery is asynchronous: a reader is seen a moment after our participant appears, and the reader's
    side learns of our writer a moment after ours matched it; a volatile reader drops what a writer wrote
    before that), at most ``timeout_s``; the ROS topics of the readers still unmatched, said in one warning
    (a QoS or type they ask for that is not offered)."""
    by_name = {w._dds_topic: w for w in writers}
    t0 = time.monotonic()
    matched_since: float | None = None
    while True:
        remote = node.remote_subscriptions(set(by_name))
        missing = [name for name, readers in remote.items() if readers - matched_subscriptions(by_name[name])]
        now = time.monotonic()
        matched_since = None if missing else (now if matched_since is None else matched_since)
        if (matched_since is not None and now - matched_since >= settle_s) or now - t0 >= timeout_s:
            break
        time.sleep(0.05)
    topics = [by_name[n]._ros_topic for n in missing]
    if topics:
        log.warning(
            f"ROS 2 readers of {', '.join(topics)} did not match in {timeout_s:g} s "
            "(a QoS or type they ask for that is not offered: README, ROS 2)"
        )
    return topics


def _delete(entity: Any) -> None:
    """End a DDS entity now (cyclonedds deletes an entity when its Python object goes; this does not wait
    for that). Deleting twice is harmless: the binding forgets an entity once deleted."""
    entity.__del__()


_node: Ros2Node | None = None
_users = 0
_node_lock = threading.Lock()


def acquire_node(distro: str | None = None) -> Ros2Node:
    """The process's ROS 2 node, made at the first call; each call is paired with :func:`release_node`."""
    global _node, _users
    with _node_lock:
        if _node is None:
            _node = Ros2Node(distro=distro)
        _users += 1
        return _node


def release_node() -> None:
    """The last user gone, the node leaves the domain."""
    global _node, _users
    with _node_lock:
        _users -= 1
        if _users <= 0 and _node is not None:
            _node.close()
            _node, _users = None, 0
