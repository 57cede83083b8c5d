"""What every node of the suite shares: QoS profiles, parameters, diagnostics, and the
translation between fixture_msgs and the model's plain data. Nothing physical here."""

from __future__ import annotations

import array
from collections.abc import Callable
import math

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, Quaternion
import numpy as np
from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from fixture_msgs.msg import MassProperties
from fixture_msgs.msg import Tool as ToolMsg
from fixture_msgs.msg import ToolPath as ToolPathMsg
from fixture_nodes.model.config import Tool
from fixture_nodes.model.toolpath import ToolPath

FIXTURE_FRAME = 'fixture'

# Latched topics (tool path, mass properties): late joiners get the last message.
LATCHED = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Sensor streams and predictions: reliable, deep enough for a burst of batches.
STREAM = QoSProfile(depth=100, history=HistoryPolicy.KEEP_LAST,
                    reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE)

# Inputs that a replay must not lose: reliable and keep-all, so that a publisher faster than
# the node waits (DDS flow control) instead of overwriting unread samples.
LOSSLESS = QoSProfile(depth=1000, history=HistoryPolicy.KEEP_ALL,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR


def declare(node: Node, name: str, default, description: str, *, low=None, high=None,
            read_only: bool = False):
    """Declare a parameter with a descriptor (and a range for numbers); return its value."""
    descriptor = ParameterDescriptor(description=description, read_only=read_only)
    if isinstance(default, bool):
        pass
    elif isinstance(default, float) and (low is not None or high is not None):
        descriptor.floating_point_range = [FloatingPointRange(
            from_value=float(-math.inf if low is None else low),
            to_value=float(math.inf if high is None else high), step=0.0)]
    elif isinstance(default, int) and (low is not None or high is not None):
        descriptor.integer_range = [IntegerRange(
            from_value=int(-2 ** 31 if low is None else low),
            to_value=int(2 ** 31 - 1 if high is None else high), step=1)]
    return node.declare_parameter(name, default, descriptor).value


def on_set(node: Node, checks: dict[str, Callable[[object], str | None]]) -> None:
    """Install a validation callback: ``checks[name](value)`` returns a reason to refuse."""
    def callback(params: list[Parameter]) -> SetParametersResult:
        for p in params:
            check = checks.get(p.name)
            reason = check(p.value) if check else None
            if reason:
                return SetParametersResult(successful=False, reason=f'{p.name}: {reason}')
        return SetParametersResult(successful=True)
    node.add_on_set_parameters_callback(callback)


class CellNode(Node):
    """A Node with lean QoS-event handling, for the nodes on the stream's path.

    rclpy gives every publisher and subscription two default event handlers (incompatible
    QoS and type), each a waitable that the executor visits on every spin: with ~40 of
    them a spin costs about twice as much. Here publishers get none and subscriptions only
    the incompatible-QoS warning (the subscriber's side of every mismatch).
    """

    def create_publisher(self, *args, event_callbacks=None, **kwargs):
        if event_callbacks is None:
            event_callbacks = PublisherEventCallbacks(use_default_callbacks=False)
        return super().create_publisher(*args, event_callbacks=event_callbacks, **kwargs)

    def create_subscription(self, msg_type, topic, callback, qos_profile, *args,
                            event_callbacks=None, **kwargs):
        if event_callbacks is None:
            def warn(event, topic=topic):
                self.get_logger().warning(
                    f'{topic}: a publisher offers an incompatible QoS (policy '
                    f'{event.last_policy_kind}); nothing is received from it')
            event_callbacks = SubscriptionEventCallbacks(incompatible_qos=warn,
                                                         use_default_callbacks=False)
        return super().create_subscription(msg_type, topic, callback, qos_profile, *args,
                                           event_callbacks=event_callbacks, **kwargs)


class Diagnostics:
    """Publishes one DiagnosticStatus per node on /diagnostics (on change and at 1 Hz)."""

    def __init__(self, node: Node, name: str, hardware_id: str = 'fixture-cell'):
        self.node = node
        self.name = f'{node.get_name()}: {name}'
        self.hardware_id = hardware_id
        self.pub = node.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.level, self.message, self.values = OK, 'starting', {}
        node.create_timer(1.0, self.publish)

    def set(self, level: int, message: str, log: bool = True, **values) -> None:
        changed = (level, message) != (self.level, self.message)
        self.level, self.message = level, message
        self.values.update({k: str(v) for k, v in values.items()})
        if changed:
            if log:     # one call site per severity: rclpy refuses to mix them
                logger = self.node.get_logger()
                if level == OK:
                    logger.info(message)
                elif level == WARN:
                    logger.warning(message)
                else:
                    logger.error(message)
            self.publish()

    def publish(self) -> None:
        status = DiagnosticStatus(level=self.level, name=self.name, message=self.message,
                                  hardware_id=self.hardware_id,
                                  values=[KeyValue(key=k, value=v)
                                          for k, v in sorted(self.values.items())])
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.node.get_clock().now().to_msg()
        self.pub.publish(msg)


def float_array(values) -> array.array:
    """A float64[] message field from a 1-D array: array('d') is taken by the generated
    setter without its per-element checks (~10x faster than a list for 100 samples)."""
    out = array.array('d')
    out.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
    return out


def stamp_to_seconds(stamp: Time) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def seconds_to_stamp(seconds: float) -> Time:
    sec = math.floor(seconds)
    return Time(sec=int(sec), nanosec=int(round((seconds - sec) * 1e9)) % 1_000_000_000)


def toolpath_from_msg(msg: ToolPathMsg) -> ToolPath:
    """The model's ToolPath from the message (validated; ValueError names the problem)."""
    if msg.header.frame_id not in ('', FIXTURE_FRAME):
        raise ValueError(f'tool path frame {msg.header.frame_id!r} is not {FIXTURE_FRAME!r}')
    t = msg.tool
    path = ToolPath(
        operation_id=msg.operation_id,
        tool=Tool(t.id, t.diameter, t.flute_length, t.corner_radius, t.flutes, t.helix_angle),
        spindle_speed=msg.spindle_speed, feed_rate=msg.feed_rate,
        x=np.asarray(msg.x, dtype=float), y=np.asarray(msg.y, dtype=float),
        z=np.asarray(msg.z, dtype=float),
        time_from_start=np.asarray(msg.time_from_start, dtype=float),
        pass_index=np.asarray(msg.pass_index, dtype=np.uint32),
        cutting=np.asarray(msg.cutting, dtype=bool))
    path.validate()
    return path


def toolpath_to_msg(path: ToolPath) -> ToolPathMsg:
    t = path.tool
    msg = ToolPathMsg(operation_id=path.operation_id,
                      tool=ToolMsg(id=t.id, diameter=t.diameter, flute_length=t.flute_length,
                                   corner_radius=t.corner_radius, flutes=t.flutes,
                                   helix_angle=t.helix_angle),
                      spindle_speed=path.spindle_speed, feed_rate=path.feed_rate,
                      x=path.x.tolist(), y=path.y.tolist(), z=path.z.tolist(),
                      time_from_start=path.time_from_start.tolist(),
                      pass_index=[int(p) for p in path.pass_index],
                      cutting=[bool(c) for c in path.cutting])
    msg.header.frame_id = FIXTURE_FRAME
    return msg


def mass_properties_msg(schedule, row: int, stamp: Time) -> MassProperties:
    """MassProperties of one geometry schedule row."""
    msg = MassProperties()
    msg.header.stamp = stamp
    msg.header.frame_id = FIXTURE_FRAME
    msg.mass = float(schedule.mass[row])
    c = schedule.center_of_mass[row]
    msg.center_of_mass = Point(x=float(c[0]), y=float(c[1]), z=float(c[2]))
    msg.inertia = schedule.inertia[row].ravel().tolist()
    q = schedule.principal_axes[row]
    msg.principal_axes = Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]),
                                    w=float(q[3]))
    msg.mass_rate = float(schedule.mass_rate[row])
    msg.inertia_rate = schedule.inertia_rate[row].ravel().tolist()
    msg.volume = float(schedule.volume[row])
    msg.removed_fraction = float(schedule.removed_fraction[row])
    msg.pass_index = int(schedule.pass_index[row])
    m = schedule.machining_point[row]
    msg.machining_point = Point(x=float(m[0]), y=float(m[1]), z=float(m[2]))
    msg.time_from_start = float(schedule.time[row])
    msg.increment = int(row)
    return msg


def fixture_state_msg(model, stamp: Time):
    """FixtureState of a :class:`fixture_nodes.model.system.FixtureModel`."""
    from fixture_msgs.msg import FixtureState
    st = model.static
    msg = FixtureState()
    msg.header.stamp = stamp
    msg.header.frame_id = FIXTURE_FRAME
    msg.contact_name = list(model.names)
    msg.contact_role = [e.role for e in model.config.elements]
    msg.normal_force = st.normal_force.tolist()
    msg.tangential_force_x = st.tangential_force[:, 0].tolist()
    msg.tangential_force_y = st.tangential_force[:, 1].tolist()
    d, k = st.contact_deformation, model.local_stiffness
    msg.deformation_x, msg.deformation_y, msg.deformation_z = (d[:, j].tolist() for j in range(3))
    msg.stiffness_x, msg.stiffness_y, msg.stiffness_z = (k[:, j].tolist() for j in range(3))
    msg.stiffness_matrix = model.stiffness_matrix.ravel().tolist()
    msg.mass_matrix = model.mass_matrix.ravel().tolist()
    msg.mass_rate_matrix = model.mass_rate_matrix.ravel().tolist()
    msg.natural_frequencies = model.natural_frequencies.tolist()
    msg.equilibrium_residual = float(st.residual)
    msg.clamp_force = model.clamp_forces.tolist()
    c = model.mass_state.center_of_mass
    msg.center_of_mass = Point(x=float(c[0]), y=float(c[1]), z=float(c[2]))
    msg.mass = float(model.mass_state.mass)
    msg.friction = float(model.friction)
    return msg


def static_from_fixture_state(msg):
    """(StaticSolution, local stiffness (n, 3), CG (3,), mu) from a FixtureState message:
    what the stability criteria need, without re-solving the static model."""
    from fixture_nodes.model.statics import StaticSolution
    n = len(msg.contact_name)
    fields = ('normal_force', 'tangential_force_x', 'tangential_force_y', 'deformation_x',
              'deformation_y', 'deformation_z', 'stiffness_x', 'stiffness_y', 'stiffness_z')
    for name in fields:
        if len(getattr(msg, name)) != n:
            raise ValueError(f'FixtureState.{name} has {len(getattr(msg, name))} entries for '
                             f'{n} contacts')
    p = np.asarray(msg.normal_force, dtype=float)
    q = np.column_stack((msg.tangential_force_x, msg.tangential_force_y)).astype(float)
    d = np.column_stack((msg.deformation_x, msg.deformation_y, msg.deformation_z)).astype(float)
    k = np.column_stack((msg.stiffness_x, msg.stiffness_y, msg.stiffness_z)).astype(float)
    nan = np.full(n, np.nan)
    static = StaticSolution(
        normal_force=p, tangential_force=q, contact_deformation=d,
        element_deformation=np.full((n, 3), np.nan), residual=float(msg.equilibrium_residual),
        relative_residual=np.nan, applied_load=np.nan, complementary_energy=np.nan,
        iterations=0, friction_utilisation=nan, yield_utilisation=nan)
    c = msg.center_of_mass
    return static, k, np.array([c.x, c.y, c.z]), float(msg.friction)


def run_node(node_class, args=None, threads: int = 1) -> None:
    """Entry point body of every node: init, spin until Ctrl-C or shutdown, clean up.

    ``threads`` > 1 uses a MultiThreadedExecutor (for a node whose slow callback has its
    own callback group, e.g. the clamp planner's service)."""
    import rclpy
    from rclpy.executors import (
        ExternalShutdownException,
        MultiThreadedExecutor,
        SingleThreadedExecutor,
    )
    rclpy.init(args=args)
    node = node_class()
    executor = (MultiThreadedExecutor(num_threads=threads) if threads > 1
                else SingleThreadedExecutor())
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def load_node_config(node: Node, path: str, diagnostics: Diagnostics):
    """The node's fixture config from its ``fixture_config`` parameter, or None with an
    ERROR diagnostic naming the problem (the node stays up and reports it)."""
    from fixture_nodes.model.config import ConfigError, load_config
    try:
        if not path:
            raise ConfigError('parameter fixture_config is not set')
        return load_config(path)
    except ConfigError as exc:
        diagnostics.set(ERROR, f'no fixture config: {exc}')
        return None
