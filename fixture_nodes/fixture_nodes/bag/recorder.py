"""Record ROS topics into an MCAP rosbag2 bag (version 9) as raw CDR.

Subscriptions are raw (no deserialisation) and match the publishers' QoS (reliability and
transient-local durability); every connection carries the full message definition from
:func:`fixture_nodes.bag.io.fixture_typestore` and the publishers' offered QoS profiles.
The log time of a message is its receive time [ns since the epoch].

Usable in-process (:class:`Recorder`); ``fixture-cell record`` is :mod:`fixture_nodes.cli.bags`.
"""

from collections.abc import Sequence
import datetime
import pathlib
import threading
import time
from typing import Any, TextIO

from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosbags.interfaces import (
    Connection,
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import StoragePlugin, Writer

from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.bag.player import message_class

PROG = 'recorder'
DEFAULT_DEPTH = 1000
# Topics every node publishes; ``--all`` leaves them out.
NOISE_TOPICS = frozenset({'/rosout', '/parameter_events'})


class RecorderError(Exception):
    """A recording that cannot be made; the message is one line naming the file."""


def _qos_time(duration: Any) -> QosTime:
    ns = int(getattr(duration, 'nanoseconds', 0))
    sec, nsec = divmod(max(ns, 0), 1_000_000_000)
    return QosTime(sec, nsec)


def _member(enum: Any, policy: Any, unknown: Any) -> Any:
    name = getattr(policy, 'name', str(policy)).upper()
    return enum.__members__.get(name, unknown)


def bag_qos(profile: QoSProfile) -> Qos:
    """An rclpy QoS profile as the rosbags ``Qos`` written to the bag's metadata."""
    return Qos(
        history=_member(QosHistory, profile.history, QosHistory.UNKNOWN),
        depth=int(profile.depth),
        reliability=_member(QosReliability, profile.reliability, QosReliability.UNKNOWN),
        durability=_member(QosDurability, profile.durability, QosDurability.UNKNOWN),
        deadline=_qos_time(profile.deadline),
        lifespan=_qos_time(profile.lifespan),
        liveliness=_member(QosLiveliness, profile.liveliness, QosLiveliness.UNKNOWN),
        liveliness_lease_duration=_qos_time(profile.liveliness_lease_duration),
        avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions),
    )


def subscription_qos(offers: Sequence[QoSProfile], depth: int = DEFAULT_DEPTH,
                     keep_all: bool = False) -> QoSProfile:
    """A subscription QoS compatible with every offered one and as strong as they allow.

    Reliable if every publisher is reliable, transient local if every publisher is; keep
    the last ``depth`` messages not yet taken, or all of them (``keep_all``).
    """
    reliable = bool(offers) and all(
        p.reliability == ReliabilityPolicy.RELIABLE for p in offers)
    latched = bool(offers) and all(
        p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in offers)
    return QoSProfile(
        history=HistoryPolicy.KEEP_ALL if keep_all else HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


class Recorder:
    """Record topics to an MCAP bag; :meth:`start` begins, :meth:`stop` closes the bag.

    With ``node`` the subscriptions and the discovery timer live on that node and the caller
    spins it; otherwise a node 'recorder' is created on ``context`` and spun on a thread of
    its own. ``topics`` are recorded once they have a publisher; ``all_topics`` records
    every topic discovered (except /rosout and /parameter_events), checked every
    ``discovery_period`` [s]. Each subscription keeps the last ``depth`` messages not yet
    taken (``keep_all``: every one, for a recording that must lose nothing to a busy
    executor, e.g. a replay's).

    ``log_time``: 'receive' (rosbag2's convention) or 'header': the MCAP log time of a
    message whose first field is a std_msgs/Header (or a Time, like /clock), or a sequence
    of such messages (TFMessage, MarkerArray: the first one's), is its stamp, so that a
    replay's outputs line up with its inputs in one time base (data time); other messages
    keep the receive time. A write that fails (disk full, read-only) stops the recording
    with the reason in :attr:`error`, never in the executor.
    """

    def __init__(self, output: str | pathlib.Path, topics: Sequence[str] | None = None, *,
                 all_topics: bool = False, node: Node | None = None,
                 context: Context | None = None, discovery_period: float = 0.5,
                 depth: int = DEFAULT_DEPTH, keep_all: bool = False,
                 log: TextIO | None = None, log_time: str = 'receive') -> None:
        if log_time not in ('receive', 'header'):
            raise ValueError(f"log_time must be 'receive' or 'header', got {log_time!r}")
        self.log_time = log_time
        self.error: str | None = None
        self._stamped: dict[str, int | None] = {}
        self._first_stamp: int | None = None      # [ns] first data stamp ('header')
        self._held: list[tuple[str, bytes]] = []  # stamp-0 messages before it
        if not topics and not all_topics:
            raise ValueError('give topics or all_topics=True')
        self.output = pathlib.Path(output)
        self.topics = list(topics or [])
        self.all_topics = all_topics
        self.discovery_period = discovery_period
        self.depth, self.keep_all = depth, keep_all
        self.log = log
        self.counts: dict[str, int] = {}
        self.types: dict[str, str] = {}
        self.warnings: list[str] = []
        self._node = node
        self._context = context
        self._own_node = node is None
        self._executor: SingleThreadedExecutor | None = None
        self._thread: threading.Thread | None = None
        self._writer: Writer | None = None
        self._connections: dict[str, Connection] = {}
        self._subscriptions: dict[str, Any] = {}
        self._skipped: set[str] = set()
        self._timer = None
        self._lock = threading.RLock()
        self._started_at = 0.0
        self.elapsed = 0.0

    @property
    def node(self) -> Node:
        """The node that holds the subscriptions (after :meth:`start`)."""
        assert self._node is not None, 'start() first'
        return self._node

    @property
    def bag_file(self) -> pathlib.Path:
        """The MCAP file inside the output directory."""
        return self.output / f'{self.output.name}.mcap'

    def start(self) -> 'Recorder':
        """Open the bag (refusing an existing path) and subscribe what is already there."""
        if self.output.exists():
            raise RecorderError(f'{self.output}: exists already, not overwriting')
        writer = Writer(self.output, version=9, storage_plugin=StoragePlugin.MCAP)
        try:
            writer.open()
        except Exception as exc:   # noqa: BLE001 - permissions, missing parent, ...
            raise RecorderError(f'{self.output}: cannot create bag: {exc}') from None
        self._writer = writer
        self._started_at = time.monotonic()
        if self._own_node:
            self._node = Node('recorder', context=self._context)
            self._executor = SingleThreadedExecutor(context=self._context)
            self._executor.add_node(self._node)
        self._timer = self.node.create_timer(self.discovery_period, self.discover)
        self.discover()
        if self._executor is not None:
            self._thread = threading.Thread(target=self._spin, name='recorder', daemon=True)
            self._thread.start()
        return self

    def stop_discovery(self) -> None:
        """Subscribe what has appeared and stop looking for new topics (a caller that knows
        every publisher exists, e.g. a replay once its nodes are up: no more graph queries
        and wake-ups every ``discovery_period``)."""
        self.discover()
        with self._lock:
            # Cancelled, not destroyed: the caller's thread is not the executor's, and a
            # timer destroyed under a spinning EventsExecutor can make its spin_once raise.
            # stop() destroys it.
            if self._timer is not None:
                self._timer.cancel()

    def _spin(self) -> None:
        executor = self._executor
        assert executor is not None
        while self._writer is not None and executor.context.ok():
            try:
                executor.spin_once(timeout_sec=0.05)
            except Exception:   # noqa: BLE001 - shutting down underneath the executor
                if self._writer is not None and executor.context.ok():
                    raise
                return

    def _warn(self, text: str) -> None:
        self.warnings.append(text)
        if self.log is not None:
            self.log.write(f'{PROG}: warning: {text}\n')
            self.log.flush()

    def discover(self) -> None:
        """Subscribe every wanted topic that has appeared since the last call."""
        with self._lock:
            if self._writer is None or self._node is None:
                return
            node = self._node
            wanted = None if self.all_topics else set(self.topics)
            for topic, types in node.get_topic_names_and_types():
                if topic in self._subscriptions or topic in self._skipped:
                    continue
                if wanted is not None and topic not in wanted:
                    continue
                if wanted is None and topic in NOISE_TOPICS:
                    continue
                offers = [i.qos_profile for i in node.get_publishers_info_by_topic(topic)]
                if not offers:
                    continue   # only subscribers so far: the QoS to match is unknown
                self._subscribe(topic, types, offers)

    def _subscribe(self, topic: str, types: Sequence[str], offers: Sequence[QoSProfile]) -> None:
        msgtype = types[0]
        if len(types) > 1:
            self._warn(f'topic {topic} has several types {", ".join(types)}; '
                       f'recording {msgtype}')
        store = fixture_typestore()
        try:
            cls = message_class(msgtype)
        except LookupError:
            cls = None
        if cls is None or msgtype not in store.fielddefs:
            self._warn(f'skipping topic {topic}: unknown message type {msgtype}')
            self._skipped.add(topic)
            return
        assert self._writer is not None
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, typestore=store,
            offered_qos_profiles=[bag_qos(p) for p in offers])
        self.counts[topic] = 0
        self.types[topic] = msgtype
        self._stamped[topic] = _stamp_offset(store, msgtype)

        if self.log_time == 'receive':
            def callback(raw: bytes, info: Any, topic: str = topic) -> None:
                self._write(topic, raw, info)
        else:
            # No message info: rclpy's EventsExecutor (7.1.5) fails on a callback that takes
            # it (SystemError in spin_once), and log time 'header' needs it only for a
            # message without a stamp (then the time it is taken, instead of received).
            def callback(raw: bytes, topic: str = topic) -> None:   # type: ignore[misc]
                self._write(topic, raw, None)

        self._subscriptions[topic] = self.node.create_subscription(
            cls, topic, callback, subscription_qos(offers, self.depth, self.keep_all),
            raw=True)

    def _write(self, topic: str, raw: bytes, info: Any) -> None:
        stamp = 0
        offset = self._stamped.get(topic)
        if self.log_time == 'header' and offset and len(raw) >= offset + 8:
            # CDR: 4 bytes of encapsulation, (a sequence's uint32 length,) then the stamp
            # (int32 sec, uint32 nanosec).
            order = 'little' if raw[1] == 1 else 'big'
            sec = int.from_bytes(raw[offset:offset + 4], order, signed=True)
            stamp = sec * 1_000_000_000 + int.from_bytes(raw[offset + 4:offset + 8], order)
        with self._lock:
            if self.log_time == 'header' and offset:
                if stamp <= 0:
                    # Stamp 0: published before any data (a preset, a first status). It is
                    # logged at the first data time, so the file keeps one time base.
                    if self._first_stamp is None:
                        self._held.append((topic, raw))
                        return
                    stamp = self._first_stamp
                elif self._first_stamp is None:
                    self._first_stamp = stamp
                    held, self._held = self._held, []
                    for held_topic, held_raw in held:
                        self._write_at(held_topic, held_raw, stamp)
            if stamp <= 0 and isinstance(info, dict):
                stamp = int(info.get('received_timestamp') or 0)
            if stamp <= 0:
                stamp = time.time_ns()
            self._write_at(topic, raw, stamp)

    def _write_at(self, topic: str, raw: bytes, stamp: int) -> None:
        if self._writer is None:
            return
        try:
            self._writer.write(self._connections[topic], stamp, raw)
        except OSError as exc:
            self._fail(f'{self.output}: writing {topic} failed: {exc.strerror or exc}')
            return
        self.counts[topic] += 1

    def write_raw(self, topic: str, msgtype: str, raw: bytes, log_time: int,
                  offered_qos: Sequence[Qos] = ()) -> None:
        """Write a serialised message that did not come over DDS (e.g. a replay's inputs,
        copied from the source bag), at ``log_time`` [ns]."""
        with self._lock:
            if self._writer is None:
                return
            if topic not in self._connections:
                self._connections[topic] = self._writer.add_connection(
                    topic, msgtype, typestore=fixture_typestore(),
                    offered_qos_profiles=list(offered_qos))
                self.counts[topic] = 0
                self.types[topic] = msgtype
            try:
                self._writer.write(self._connections[topic], log_time, raw)
            except OSError as exc:
                self._fail(f'{self.output}: writing {topic} failed: {exc.strerror or exc}')
                return
            self.counts[topic] += 1

    def _fail(self, reason: str) -> None:
        """Stop writing after an output error; the bag is closed as far as it goes."""
        self.error = reason
        self._warn(reason)
        writer, self._writer = self._writer, None
        try:
            writer.close()
        except Exception:   # noqa: BLE001 - the disk that failed the write may fail this too
            pass

    def stop(self) -> dict[str, int]:
        """Stop recording and close the bag (idempotent); returns messages per topic."""
        with self._lock:
            held, self._held = self._held, []
            for topic, raw in held:         # no data came: at the time they were taken
                self._write_at(topic, raw, time.time_ns())
            writer, self._writer = self._writer, None
            if writer is None:
                return dict(self.counts)
            self.elapsed = time.monotonic() - self._started_at
            node = self._node
            if node is not None:
                if self._timer is not None:
                    node.destroy_timer(self._timer)
                    self._timer = None
                for sub in self._subscriptions.values():
                    node.destroy_subscription(sub)
                self._subscriptions.clear()
            writer.close()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
            self._thread = None
        if self._executor is not None:
            self._executor.shutdown()
            self._executor = None
        if self._own_node and self._node is not None:
            self._node.destroy_node()
            self._node = None
        return dict(self.counts)

    def __enter__(self) -> 'Recorder':
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def summary(self) -> str:
        """Messages per topic, several lines."""
        total = sum(self.counts.values())
        lines = [f'{PROG}: recorded {total} messages on {len(self.counts)} topics '
                 f'in {self.elapsed:.1f} s to {self.output}']
        width = max((len(t) for t in self.counts), default=0)
        for topic in sorted(self.counts):
            lines.append(f'  {topic:<{width}}  {self.counts[topic]:8d}  {self.types[topic]}')
        return '\n'.join(lines)


def default_output() -> str:
    """rosbag2's default bag name: rosbag2_YYYY_MM_DD-HH_MM_SS."""
    return datetime.datetime.now().strftime('rosbag2_%Y_%m_%d-%H_%M_%S')


def _stamp_offset(store, msgtype: str) -> int | None:
    """Where the CDR of ``msgtype`` holds its data stamp: 4 when the first field is a Header
    or a Time, 8 when it is a sequence of messages that start with one (after the length;
    an empty sequence has none), else None."""
    stamped = ('std_msgs/msg/Header', 'builtin_interfaces/msg/Time')
    kind, detail = store.fielddefs[msgtype][1][0][1]
    if kind.name == 'NAME':
        return 4 if detail in stamped else None
    if kind.name == 'SEQUENCE' and detail[0][0].name == 'NAME' and detail[1] == 0:
        inner = store.fielddefs[detail[0][1]][1][0][1]
        return 8 if inner[0].name == 'NAME' and inner[1] in stamped else None
    return None
