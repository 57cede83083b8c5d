"""The live suite in-process: a probe node that publishes inputs and collects every output,
and wrench batches of the Ch. 3 cut."""


from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
import rclpy
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from fixture_msgs.msg import (
    AccelBatch,
    AccelComparison,
    ClampState,
    ContactMargins,
    FixtureState,
    WorkpieceMotionBatch,
    WrenchBatch,
)
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.ros import seconds_to_stamp

from conftest import CONFIG_DIR, wait  # noqa: F401 - the node tests take it from here

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'
DT = 1e-4
BATCH = 100
T0 = 1000.0
DEEP = QoSProfile(depth=10000, history=HistoryPolicy.KEEP_LAST,
                  reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
DEEP_LATCHED = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)


class Probe:
    """Publishes inputs and collects every output of the suite."""

    def __init__(self, context):
        self.node = rclpy.create_node('probe', context=context)
        self.motion, self.accel, self.margins, self.states, self.diag, self.compare = \
            [], [], [], [], [], []
        n = self.node
        n.create_subscription(WorkpieceMotionBatch, '/cell/workpiece/motion_batch',
                              self.motion.append, DEEP)
        n.create_subscription(AccelBatch, '/cell/accelerometer/predicted_batch',
                              self.accel.append, DEEP)
        n.create_subscription(ContactMargins, '/cell/contacts/margins', self.margins.append,
                              DEEP)
        n.create_subscription(FixtureState, '/cell/fixture/state', self.states.append,
                              DEEP_LATCHED)
        n.create_subscription(DiagnosticArray, '/diagnostics',
                              lambda m: self.diag.extend(m.status), DEEP)
        n.create_subscription(AccelComparison, '/cell/accelerometer/comparison',
                              self.compare.append, DEEP)
        self.wrench = n.create_publisher(WrenchBatch, '/cell/dynamometer/wrench_batch', DEEP)
        self.clamps = n.create_publisher(ClampState, '/cell/clamps/state', DEEP)
        self.measured = n.create_publisher(AccelBatch, '/cell/accelerometer/accel_batch', DEEP)

    def messages(self, level=None):
        return [s.message for s in self.diag if level is None or s.level == level]



def wrench_batches(config, n_batches, scale=1.0, frame='dynamometer'):
    cond = MillingCondition.from_operation(config.operation)
    t = np.arange(n_batches * BATCH) * DT
    force, _ = milling_forces(cond, t)
    force = force * scale
    out = []
    for k in range(n_batches):
        msg = WrenchBatch(sample_period=DT)
        msg.header.frame_id = frame
        msg.header.stamp = seconds_to_stamp(T0 + k * BATCH * DT)
        f = force[k * BATCH:(k + 1) * BATCH]
        msg.force_x, msg.force_y, msg.force_z = (f[:, j].tolist() for j in range(3))
        out.append(msg)
    return out, force
