"""What every node of the suite shares: QoS profiles, parameters, diagnostics, and the
translation between fixture_msgs and the model's plain data. Nothing physical here."""

from __future__ import annotations

import array
import math

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Quaternion, Vector3
import numpy as np

from fixture_msgs.msg import MassProperties
from fixture_msgs.msg import Tool as ToolMsg
from fixture_msgs.msg import ToolPath as ToolPathMsg
from fixture_nodes.model.machining.toolpath import ToolPath
from fixture_nodes.model.stream import inputs
from fixture_nodes.model.stream.inputs import FIXTURE_FRAME


def float_array(values) -> array.array:
    """A float64[] message field from a 1-D array: array('d') is taken by the generated
    setter without its per-element checks (~10x faster than a list for 100 samples)."""
    out = array.array('d')
    out.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
    return out


def float_arrays(block) -> list[array.array]:
    """The k columns of an (N, k) array as k float64[] message fields (one copy of the
    block, then one slice per column)."""
    block = np.asarray(block, dtype=np.float64)
    n = block.shape[0]
    out = array.array('d')
    out.frombytes(block.T.tobytes())
    return [out[j * n:(j + 1) * n] for j in range(block.shape[1])]


def set_stamp(stamp: Time, t: int) -> None:
    """Write integer nanoseconds of data time into an existing builtin_interfaces/Time (a
    message kept to be filled and published again)."""
    stamp.sec, stamp.nanosec = divmod(int(t), 1_000_000_000)


def ns_to_stamp(t: int) -> Time:
    """Integer nanoseconds of data time as a builtin_interfaces/Time."""
    sec, nanosec = divmod(int(t), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def stamp_to_seconds(stamp: Time) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def seconds_to_stamp(seconds: float) -> Time:
    sec = math.floor(seconds)
    return Time(sec=int(sec), nanosec=int(round((seconds - sec) * 1e9)) % 1_000_000_000)


def toolpath_from_msg(msg: ToolPathMsg) -> ToolPath:
    """The model's ToolPath from the message (validated; ValueError names the problem):
    the stream inputs' reader, which the offline replay uses too."""
    return inputs.tool_path(msg)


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


def mass_properties_msg(schedule, row: int, stamp: Time,
                        engagement=(math.nan, math.nan, math.nan)) -> MassProperties:
    """MassProperties of one geometry schedule row, with the ``engagement`` offset [m]
    (feed frame) of the increment being cut."""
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
    msg.engagement_offset = Vector3(x=float(engagement[0]), y=float(engagement[1]),
                                    z=float(engagement[2]))
    return msg


def fixture_state_msg(model, stamp: Time):
    """FixtureState of a :class:`fixture_nodes.model.mechanics.system.FixtureModel`."""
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
    msg.mean_pressure_ratio = model.mean_pressure_ratio.tolist()
    msg.peak_pressure_ratio = model.peak_pressure_ratio.tolist()
    msg.damping_ratio = float(model.damping_ratio)
    return msg


def static_from_fixture_state(msg):
    """(StaticSolution, local stiffness (n, 3), CG (3,), mu) from a FixtureState message:
    what the stability criteria need, without re-solving the static model."""
    from fixture_nodes.model.mechanics.statics import StaticSolution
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
