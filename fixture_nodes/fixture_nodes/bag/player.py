"""Replay a rosbag2 bag (MCAP or sqlite3, directory or single file) onto the ROS graph.

Messages are read with rosbags as raw CDR and published unchanged through rclpy
publishers of the recorded types; ``/clock`` (rosgraph_msgs/Clock) follows the bag time.
Modes: real time (default), ``--rate FACTOR``, ``--as-fast-as-possible`` (reliable, deep
history, paced by subscriber acknowledgements so reliable subscribers lose nothing).

Usable in-process (:class:`BagPlayer`); the ``bag_player`` and ``fixture-cell play``
commands are :mod:`fixture_nodes.cli.bags`.
"""

from collections.abc import Callable, Iterator, Sequence
import dataclasses
import importlib
import pathlib
import threading
import time
from typing import Any, TextIO

import numpy as np
from rclpy.context import Context
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosbags.interfaces import Connection, Qos, QosDurability, QosReliability
from rosbags.rosbag2 import Reader
from rosbags.rosbag2.metadata import parse_qos

PROG = 'bag_player'
CLOCK_TOPIC = '/clock'
DEFAULT_DEPTH = 100
FAST_DEPTH = 1000
# Contract topics with transient-local durability, used when a bag recorded no QoS for them.
LATCHED_TOPICS = frozenset({'/cell/tool/path', '/cell/workpiece/mass_properties'})
# [s] per publisher, at the end of playback: the subscribers' acknowledgement of the tail
# (a busy node acknowledges late; a publisher destroyed before that loses what it holds).
FINAL_ACK_TIMEOUT = 60.0


class BagError(Exception):
    """A bag that cannot be played; the message is one line naming the file."""


def message_class(msgtype: str) -> type:
    """The rclpy message class of 'pkg/msg/Name' (also accepts 'pkg/Name').

    Raises ``LookupError`` when the type is not importable.
    """
    try:
        from rosidl_runtime_py.utilities import get_message
    except ImportError:
        get_message = None
    if get_message is not None:
        try:
            return get_message(msgtype)
        except (AttributeError, ModuleNotFoundError, ValueError) as exc:
            raise LookupError(msgtype) from exc
    parts = msgtype.split('/')
    if len(parts) == 2:
        parts = [parts[0], 'msg', parts[1]]
    if len(parts) != 3 or not all(parts):
        raise LookupError(msgtype)
    package, kind, name = parts
    try:
        cls = getattr(importlib.import_module(f'{package}.{kind}'), name)
    except (ImportError, AttributeError) as exc:
        raise LookupError(msgtype) from exc
    if not hasattr(cls, '_TYPE_SUPPORT') and not hasattr(cls, 'get_fields_and_field_types'):
        raise LookupError(msgtype)
    return cls


def offered_profiles(offers: Any) -> list[Qos]:
    """Recorded offered QoS profiles as rosbags ``Qos`` objects.

    ``offers`` may be YAML text (rosbag2 metadata before version 9), a list of dicts or a
    list of ``Qos`` objects (what rosbags' readers give); unreadable entries are dropped.
    """
    if not offers:
        return []
    if isinstance(offers, str):
        try:
            return parse_qos(offers)
        except Exception:   # noqa: BLE001 - bad YAML or missing keys: no usable profile
            return []
    result = []
    for item in offers:
        if isinstance(item, Qos):
            result.append(item)
        elif isinstance(item, dict):
            try:
                result.extend(parse_qos([item]))
            except Exception:   # noqa: BLE001
                continue
    return result


def player_qos(topic: str, offers: Any, *, fast: bool = False) -> QoSProfile:
    """Publisher QoS for a bag topic from the offers recorded in the bag.

    Reliable unless every offer was best effort, transient local if any offer was (or, with
    no offers, for the contract's latched topics), depth the recorded one (at least
    100 for volatile topics). Fast playback is always reliable, volatile topics with depth
    >= 1000.
    """
    profiles = offered_profiles(offers)
    reliability = ReliabilityPolicy.RELIABLE
    if profiles and all(p.reliability == QosReliability.BEST_EFFORT for p in profiles):
        reliability = ReliabilityPolicy.BEST_EFFORT
    if profiles:
        latched = any(p.durability == QosDurability.TRANSIENT_LOCAL for p in profiles)
    else:
        latched = topic in LATCHED_TOPICS
    depths = [p.depth for p in profiles if p.depth > 0]
    depth = max(depths) if depths else DEFAULT_DEPTH
    if not latched:
        depth = max(depth, DEFAULT_DEPTH)
    if fast:
        # Late joiners of a latched topic still get only the recorded depth; fast playback
        # waits for acknowledgements every depth/2 messages, so a shallow queue loses nothing.
        reliability = ReliabilityPolicy.RELIABLE
        if not latched:
            depth = max(depth, FAST_DEPTH)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth, reliability=reliability,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def open_bag(path: str | pathlib.Path) -> Reader:
    """An open rosbags Reader on a bag directory or a single .mcap/.db3 file."""
    path = pathlib.Path(path)
    if not path.exists():
        raise BagError(f'{path}: no such file or directory')
    if path.is_dir() and not (path / 'metadata.yaml').exists():
        # A directory without rosbag2 metadata: play its single storage file if it has one.
        files = sorted(p for p in path.iterdir() if p.suffix in ('.mcap', '.db3'))
        if len(files) != 1:
            raise BagError(f'{path}: not a rosbag2 bag (no metadata.yaml and '
                           f'{len(files)} .mcap/.db3 files)')
        path = files[0]
    try:
        reader = Reader(path)
        reader.open()
    except Exception as exc:   # noqa: BLE001 - any failure of the reader is a bad bag
        mcap_file = _mcap_file(path)
        if mcap_file is not None:
            damaged = DamagedMcap(mcap_file, _bad_bag(path, exc))
            if damaged.count:
                return damaged
        raise BagError(_bad_bag(path, exc)) from None
    return reader


def _mcap_file(path: pathlib.Path) -> pathlib.Path | None:
    if path.suffix == '.mcap' and path.is_file():
        return path
    if path.is_dir():
        files = sorted(path.glob('*.mcap'))
        return files[0] if len(files) == 1 else None
    return None


class DamagedMcap:
    """A truncated or damaged MCAP file read record by record (mcap's StreamReader) up to
    the damage, with the part of rosbags' Reader interface that the player uses. ``damage``
    says what was wrong and where the readable part ends."""

    def __init__(self, path: pathlib.Path, reason: str):
        from mcap.stream_reader import StreamReader
        from rosbags.interfaces import Connection, ConnectionExtRosbag2
        from rosbags.rosbag2.metadata import parse_qos
        self.path = path
        schemas, self.connections, self._by_channel = {}, [], {}
        self.count, self.start_time, self.end_time = 0, None, None
        error = None
        with path.open('rb') as f:
            try:
                for record in StreamReader(f).records:
                    kind = type(record).__name__
                    if kind == 'Schema':
                        schemas[record.id] = record
                    elif kind == 'Channel':
                        schema = schemas.get(record.schema_id)
                        offers = record.metadata.get('offered_qos_profiles', '')
                        try:
                            qos = parse_qos(offers) if offers else []
                        except Exception:   # noqa: BLE001 - unreadable QoS: the default
                            qos = []
                        conn = Connection(
                            id=len(self.connections) + 1, topic=record.topic,
                            msgtype=schema.name if schema else '', msgdef=None, digest='',
                            msgcount=0, ext=ConnectionExtRosbag2('cdr', qos), owner=self)
                        self.connections.append(conn)
                        self._by_channel[record.id] = conn
                    elif kind == 'Message' and record.channel_id in self._by_channel:
                        self.count += 1
                        t = record.log_time
                        self.start_time = t if self.start_time is None else min(
                            self.start_time, t)
                        self.end_time = t if self.end_time is None else max(self.end_time, t)
            except Exception as exc:   # noqa: BLE001 - the damage itself
                error = exc
        self.damage = (f'{reason}; playing the {self.count} messages before the damage '
                       f'({type(error).__name__ if error else "no summary"} after bag time '
                       f'{((self.end_time or 0) - (self.start_time or 0)) * 1e-9:.3f} s)')

    def messages(self, connections=None, start=None, stop=None):
        from mcap.stream_reader import StreamReader
        wanted = {c.id for c in connections} if connections is not None else None
        with self.path.open('rb') as f:
            try:
                for record in StreamReader(f).records:
                    if type(record).__name__ != 'Message':
                        continue
                    conn = self._by_channel.get(record.channel_id)
                    if conn is None or (wanted is not None and conn.id not in wanted):
                        continue
                    t = record.log_time
                    if (start is not None and t < start) or (stop is not None and t > stop):
                        continue
                    yield conn, t, record.data
            except Exception:   # noqa: BLE001 - stop at the damage, as counted above
                return

    def close(self) -> None:
        pass


def _bad_bag(path: pathlib.Path, exc: BaseException) -> str:
    """'PATH: cannot read STORAGE_FILE: reason', on one line."""
    what = 'bag'
    if path.is_dir():
        files = sorted(p.name for p in path.iterdir() if p.suffix in ('.mcap', '.db3'))
        if len(files) == 1:
            what = files[0]
    reason = ' '.join(str(exc).split()) or type(exc).__name__
    return f'{path}: cannot read {what}: {reason}'


BATCH_TYPES = frozenset({'fixture_msgs/msg/WrenchBatch', 'fixture_msgs/msg/AccelBatch'})
# [s] of data per coalesced batch by default (fast playback for validation and the demo).
DEFAULT_COALESCE = 0.1


class Coalescer:
    """Consecutive WrenchBatch / AccelBatch messages of one topic merged into fewer, longer
    ones (fast playback only: fewer executor wake-ups per sample downstream).

    Two batches merge when they have the same frame, sample period and torque presence,
    valid array lengths, and the second's sample stamps are exactly those the first's
    would continue with (``stamp + round(k * period)`` [ns]), so a node sees the same
    samples at the same stamps; a merged batch holds at most ``span`` [s] of data.
    Messages of other topics pass at once (a state message may so overtake the batches
    held before it; the nodes order by stamp, and live nodes prefer states early).
    Messages that cannot be decoded or merged, or hold a NaN/inf sample, pass unchanged,
    in their topic's order (so a node rejects that batch alone, never good data with it).
    """

    def __init__(self, span: float):
        from fixture_nodes.bag.io import fixture_typestore
        self.span = float(span)
        self.store = fixture_typestore()
        self.merged = 0                     # input batches that went into a longer one
        # topic -> (connection, log time, first raw, messages, samples)
        self._held: dict[str, tuple[Connection, int, bytes, list, int]] = {}

    def feed(self, conn: Connection, t_ns: int, raw: bytes
             ) -> Iterator[tuple[Connection, int, bytes]]:
        """What to publish now, given the next bag message (in bag order)."""
        if conn.msgtype not in BATCH_TYPES:
            yield conn, t_ns, raw
            return
        try:
            msg = self.store.deserialize_cdr(bytes(raw), conn.msgtype)
            n = self._length(msg)
        except Exception:   # noqa: BLE001 - not ours to judge: the node says what is wrong
            msg, n = None, -1
        held = self._held.get(conn.topic)
        if held is not None and (n <= 0 or not self._continues(held, msg, n)):
            yield self._flush(conn.topic)
            held = None
        if n <= 0:
            yield conn, t_ns, raw
        elif held is None:
            self._held[conn.topic] = (conn, t_ns, raw, [msg], n)
        else:
            self._held[conn.topic] = held[:3] + (held[3] + [msg], held[4] + n)

    def flush(self) -> Iterator[tuple[Connection, int, bytes]]:
        """Everything still held (end of playback)."""
        for topic in list(self._held):
            yield self._flush(topic)

    @staticmethod
    def _length(msg: Any) -> int:
        """Samples of a batch with consistent arrays, else -1."""
        if msg.__msgtype__.endswith('WrenchBatch'):
            n = len(msg.force_x)
            torque = {len(msg.torque_x), len(msg.torque_y), len(msg.torque_z)}
            ok = len(msg.force_y) == len(msg.force_z) == n and torque <= {0, n} and \
                len(torque) == 1
        else:
            n = len(msg.accel_x)
            ok = len(msg.accel_y) == len(msg.accel_z) == n
        period = float(msg.sample_period)
        if not (ok and period > 0.0 and period == period):
            return -1
        # A batch with a NaN/inf sample passes alone: the node rejects it, and only it.
        fields = ((msg.force_x, msg.force_y, msg.force_z, msg.torque_x, msg.torque_y,
                   msg.torque_z) if msg.__msgtype__.endswith('WrenchBatch')
                  else (msg.accel_x, msg.accel_y, msg.accel_z))
        return n if all(np.isfinite(np.asarray(f, dtype=float)).all() for f in fields) else -1

    def _continues(self, held: tuple, msg: Any, n: int) -> bool:
        first, last, count = held[3][0], held[3][-1], held[4]
        period = float(first.sample_period)
        if (msg.header.frame_id != first.header.frame_id or float(msg.sample_period) != period
                or (count + n) * period > self.span + 0.5 * period):
            return False
        if msg.__msgtype__.endswith('WrenchBatch') and \
                (len(msg.torque_x) > 0) != (len(last.torque_x) > 0):
            return False
        start = first.header.stamp.sec * 1_000_000_000 + first.header.stamp.nanosec
        stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        k = np.arange(count, count + n)
        mine = stamp + np.round((k - count) * period * 1e9).astype(np.int64)
        return bool(np.array_equal(mine, start + np.round(k * period * 1e9).astype(np.int64)))

    def _flush(self, topic: str) -> tuple[Connection, int, bytes]:
        conn, t_ns, raw, msgs, _ = self._held.pop(topic)
        if len(msgs) == 1:
            return conn, t_ns, raw
        out = msgs[0]
        fields = (('force_x', 'force_y', 'force_z', 'torque_x', 'torque_y', 'torque_z')
                  if conn.msgtype.endswith('WrenchBatch') else ('accel_x', 'accel_y',
                                                                'accel_z'))
        for f in fields:
            setattr(out, f, np.concatenate([np.asarray(getattr(m, f), dtype=np.float64)
                                            for m in msgs]))
        self.merged += len(msgs)
        return conn, t_ns, self.store.serialize_cdr(out, conn.msgtype).tobytes()


@dataclasses.dataclass
class PlayStats:
    """What a playback did: messages per topic, bag time covered [s], wall time [s]."""

    published: dict[str, int] = dataclasses.field(default_factory=dict)
    bag_time: float = 0.0
    elapsed: float = 0.0
    loops: int = 0
    interrupted: bool = False

    @property
    def total(self) -> int:
        """Messages published on bag topics (without /clock ticks)."""
        return sum(self.published.values())


class BagPlayer(Node):
    """Publish the messages of a bag as raw CDR, timed by bag time, with /clock."""

    def __init__(self, bag: str | pathlib.Path, *, topics: Sequence[str] | None = None,
                 rate: float = 1.0, fast: bool = False, wait_for_subscribers: int = 0,
                 wait_timeout: float | None = None, start_offset: float = 0.0,
                 duration: float | None = None, loop: bool = False, clock: bool = True,
                 clock_rate: float = 100.0, progress: TextIO | None = None,
                 context: Context | None = None, coalesce: float = 0.0,
                 hold: Callable[[dict[str, int]], bool] | None = None) -> None:
        """Open ``bag`` (raises :class:`BagError`) and create one publisher per topic.

        ``rate`` is the playback speed factor, ``start_offset``/``duration`` [s] select a
        window of bag time, ``clock_rate`` [Hz] the wall rate of /clock ticks between
        messages, ``progress`` a stream for the one-line progress display (None: quiet),
        ``coalesce`` [s] > 0 merges consecutive stream batches up to that much data in fast
        playback (:class:`Coalescer`; ignored at a real-time rate), ``hold`` a callable that
        fast playback asks before each message, with the number of messages published so
        far per topic, and waits while it returns True (what the subscribers make of the
        messages is too far behind: acknowledgements pace only the subscribers; it may
        raise to end the playback).
        """
        if rate <= 0.0:
            raise ValueError('rate must be > 0')
        self.bag_path = pathlib.Path(bag)
        self._reader = open_bag(self.bag_path)
        try:
            super().__init__('bag_player', context=context)
        except BaseException:
            self._reader.close()
            raise
        self.rate = 1.0 if fast else rate
        self.fast = fast
        self.coalesce = float(coalesce) if fast else 0.0
        self.coalesced = 0              # input batches merged into longer ones
        self.hold = hold if fast else None
        self.held = 0.0                 # [s] of wall time spent waiting for ``hold``
        self.wait_for_subscribers = wait_for_subscribers
        self.wait_timeout = wait_timeout
        self.loop = loop
        self.progress = progress
        self.warnings: list[str] = []
        self._stop = threading.Event()
        self._clock_step_ns = int(1e9 * self.rate / clock_rate) if clock_rate > 0 else None
        self._last_clock: int | None = None
        self._pending: dict[str, int] = {}
        self._last_progress = 0.0

        reader = self._reader
        self.start_ns = reader.start_time + int(round(start_offset * 1e9))
        self.end_ns = reader.end_time
        if duration is not None:
            self.end_ns = min(self.end_ns, self.start_ns + int(round(duration * 1e9)))
        self._publishers_by_topic: dict[str, Publisher] = {}
        self._depth: dict[str, int] = {}
        self.connections: list[Connection] = []
        wanted = set(topics) if topics else None
        if wanted:
            missing = sorted(wanted - {c.topic for c in reader.connections})
            for topic in missing:
                self._warn(f'topic {topic} is not in {self.bag_path}')
        by_topic: dict[str, list[Connection]] = {}
        for conn in reader.connections:
            if wanted is None or conn.topic in wanted:
                by_topic.setdefault(conn.topic, []).append(conn)
        for topic, conns in by_topic.items():
            msgtype = conns[0].msgtype
            others = sorted({c.msgtype for c in conns} - {msgtype})
            if others:
                self._warn(f'topic {topic} has several types; playing {msgtype}, '
                           f'skipping {", ".join(others)}')
            try:
                cls = message_class(msgtype)
            except LookupError:
                self._warn(f'skipping topic {topic}: unknown message type {msgtype}')
                continue
            offers: list[Qos] = []
            for c in conns:
                if c.msgtype == msgtype:
                    offers.extend(offered_profiles(getattr(c.ext, 'offered_qos_profiles', [])))
            qos = player_qos(topic, offers, fast=fast)
            self._publishers_by_topic[topic] = self.create_publisher(cls, topic, qos)
            self._depth[topic] = qos.depth
            self.connections.extend(c for c in conns if c.msgtype == msgtype)
        self._clock_pub: Publisher | None = None
        if clock and CLOCK_TOPIC not in self._publishers_by_topic:
            from rosgraph_msgs.msg import Clock
            self._clock_cls = Clock
            self._clock_pub = self.create_publisher(
                Clock, CLOCK_TOPIC, QoSProfile(depth=DEFAULT_DEPTH,
                                               reliability=ReliabilityPolicy.RELIABLE))

    @property
    def damage(self) -> str | None:
        """What was wrong with a damaged MCAP file whose readable part was played (one
        line); None for a whole bag."""
        return self._reader.damage if isinstance(self._reader, DamagedMcap) else None

    @property
    def topics(self) -> list[str]:
        """The bag topics being played."""
        return list(self._publishers_by_topic)

    def stop(self) -> None:
        """Ask :meth:`play` to stop after the current message (thread and signal safe)."""
        self._stop.set()

    @property
    def stopped(self) -> bool:
        """True once :meth:`stop` has been called."""
        return self._stop.is_set()

    def _warn(self, text: str) -> None:
        self.warnings.append(text)
        self.get_logger().warning(text)

    def _all_publishers(self) -> list[Publisher]:
        pubs = list(self._publishers_by_topic.values())
        return pubs + ([self._clock_pub] if self._clock_pub is not None else [])

    def wait_for_matches(self) -> bool:
        """Wait until every publisher of a bag topic has ``wait_for_subscribers`` matched
        subscriptions (/clock is not waited for: it may have no subscriber).

        Returns False on timeout or stop.
        """
        n = self.wait_for_subscribers
        if n <= 0:
            return True
        deadline = None if self.wait_timeout is None else time.monotonic() + self.wait_timeout
        shown = False
        while not self._stop.is_set():
            short = [p.topic_name for p in self._publishers_by_topic.values()
                     if p.get_subscription_count() < n]
            if not short:
                if shown:
                    self._write('\n')
                return True
            if deadline is not None and time.monotonic() > deadline:
                if shown:
                    self._write('\n')
                return False
            if not shown:
                self._write(f'\rwaiting for {n} subscriber(s) on: {", ".join(short)}')
                shown = True
            self._stop.wait(0.02)
        return False

    def _write(self, text: str) -> None:
        if self.progress is not None:
            self.progress.write(text)
            self.progress.flush()

    def _show_progress(self, stats: PlayStats, t_ns: int, t0: float, force: bool = False) -> None:
        if self.progress is None:
            return
        now = time.monotonic()
        if not force and now - self._last_progress < 0.1:
            return
        self._last_progress = now
        span = max(self.end_ns - self.start_ns, 1)
        pct = 100.0 * min(max(t_ns - self.start_ns, 0) / span, 1.0)
        self._write(f'\r[{PROG}] bag time {(t_ns - self.start_ns) * 1e-9:9.3f} / '
                    f'{span * 1e-9:.3f} s  elapsed {now - t0:7.2f} s  '
                    f'{stats.total:8d} msgs  {pct:5.1f} %  ')

    def _publish_clock(self, t_ns: int, force: bool = False) -> None:
        # Nobody follows /clock (e.g. a replay whose nodes run on wall time): no ticks; a
        # subscriber that comes later gets the next one (/clock is volatile).
        if self._clock_pub is None or self._clock_pub.get_subscription_count() == 0:
            return
        last = self._last_clock
        if not force and last is not None and (
                t_ns <= last or (self._clock_step_ns is not None
                                 and t_ns - last < self._clock_step_ns)):
            return
        msg = self._clock_cls()
        msg.clock.sec, msg.clock.nanosec = divmod(t_ns, 1_000_000_000)
        self._clock_pub.publish(msg)
        self._last_clock = t_ns

    def _wait_acked(self, pub: Publisher, timeout: float | None) -> bool:
        deadline = None if timeout is None else time.monotonic() + timeout
        while not self._stop.is_set():
            if pub.wait_for_all_acked(Duration(seconds=0.05)):
                return True
            if deadline is not None and time.monotonic() > deadline:
                self._warn(f'{pub.topic_name}: not every message was acknowledged within '
                           f'{timeout:g} s; a subscriber may miss the last ones')
                return False
        return False

    def _messages(self) -> Iterator[tuple[Connection, int, bytes]]:
        stream = self._reader.messages(self.connections, start=self.start_ns, stop=self.end_ns)
        while True:
            try:
                item = next(stream)
            except StopIteration:
                return
            except Exception as exc:   # noqa: BLE001 - a corrupt bag, reported in one line
                raise BagError(_bad_bag(self.bag_path, exc)) from None
            yield item

    def _stream(self) -> Iterator[tuple[Connection, int, bytes]]:
        """The bag's messages, coalesced when asked (see :class:`Coalescer`)."""
        if self.coalesce <= 0.0:
            yield from self._messages()
            return
        merger = Coalescer(self.coalesce)
        try:
            for item in self._messages():
                yield from merger.feed(*item)
                if self._stop.is_set():
                    return
            yield from merger.flush()
        finally:
            self.coalesced += merger.merged

    def _sleep_until(self, target: float, t0: float, stats: PlayStats) -> None:
        """Wait until monotonic ``target`` [s], ticking /clock with the bag time."""
        tick = (self._clock_step_ns / self.rate * 1e-9) if self._clock_step_ns else 0.1
        while not self._stop.is_set():
            now = time.monotonic()
            if now >= target:
                return
            bag_now = self.start_ns + int((now - t0) * self.rate * 1e9)
            self._publish_clock(bag_now)
            self._show_progress(stats, bag_now, t0)
            self._stop.wait(min(target - now, tick))

    def play(self) -> PlayStats:
        """Play the bag (blocking) until its end, :meth:`stop` or, with ``loop``, stop only.

        Raises :class:`BagError` when the bag turns out to be corrupt while reading.
        """
        stats = PlayStats(published={t: 0 for t in self._publishers_by_topic})
        t_start = time.monotonic()
        if not self.wait_for_matches():
            stats.interrupted = self._stop.is_set()
            if not stats.interrupted:
                raise BagError(f'{self.bag_path}: timed out after {self.wait_timeout:g} s '
                               f'waiting for {self.wait_for_subscribers} subscriber(s)')
            return stats
        t_play = time.monotonic()
        try:
            while not self._stop.is_set():
                t0 = time.monotonic()
                self._last_clock = None
                self._pending = {t: 0 for t in self._publishers_by_topic}
                last_t = self.start_ns
                for conn, t_ns, raw in self._stream():
                    if not self.fast:
                        self._sleep_until(t0 + (t_ns - self.start_ns) * 1e-9 / self.rate,
                                          t0, stats)
                    if self.hold is not None and self.hold(stats.published):
                        waited = time.monotonic()
                        while self.hold(stats.published) and not self._stop.is_set():
                            self._stop.wait(0.002)
                        self.held += time.monotonic() - waited
                    if self._stop.is_set():
                        break
                    topic = conn.topic
                    pub = self._publishers_by_topic[topic]
                    self._publish_clock(t_ns, force=self._last_clock is None)
                    pub.publish(bytes(raw))
                    stats.published[topic] += 1
                    last_t = t_ns
                    stats.bag_time = max(stats.bag_time, (t_ns - self.start_ns) * 1e-9)
                    if self.fast:
                        self._pending[topic] += 1
                        if self._pending[topic] >= max(self._depth[topic] // 2, 1):
                            self._wait_acked(pub, None)
                            self._pending[topic] = 0
                    self._show_progress(stats, t_ns, t_play)
                self._publish_clock(last_t)
                stats.loops += 1
                if not self.loop:
                    break
        finally:
            stats.interrupted = self._stop.is_set()
            if stats.total:
                # Let reliable subscribers receive the tail before the publishers go away.
                for pub in self._all_publishers():
                    self._wait_acked(pub, FINAL_ACK_TIMEOUT)
            stats.elapsed = time.monotonic() - t_start
            if stats.total or stats.loops:
                self._show_progress(stats, self.start_ns + int(stats.bag_time * 1e9), t_play,
                                    force=True)
                self._write('\n')
        return stats

    def close(self) -> None:
        """Close the bag and destroy the node."""
        try:
            self._reader.close()
        finally:
            self.destroy_node()


def summary(stats: PlayStats) -> str:
    """One line: messages, topics, bag time [s], wall time [s]."""
    state = ', interrupted' if stats.interrupted else ''
    loops = f', {stats.loops} loops' if stats.loops > 1 else ''
    topics = f'{len(stats.published)} topic' + ('' if len(stats.published) == 1 else 's')
    return (f'{PROG}: played {stats.total} messages on {topics}, '
            f'{stats.bag_time:.3f} s of bag time in {stats.elapsed:.3f} s{loops}{state}')
