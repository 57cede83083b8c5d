"""The light Ch. 3 cut of the clamp planner tests (nodes/ and cli/): coefficients of the
"measured" cut, a recorded wrench bag of it, and the library plan of a pass."""

import dataclasses

import numpy as np
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import StoragePlugin, Writer

from fixture_msgs.msg import WrenchBatch
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.model.clamping import ClampProblem, optimize_clamps, pass_load
from fixture_nodes.model.machining.milling import CuttingCoefficients as Coefficients
from fixture_nodes.model.machining.milling import milling_forces, PRESETS
from fixture_nodes.ros import seconds_to_stamp

RATE, BATCH = 10_000.0, 100
# A softer cut than the preset (the light Ch. 3 cut at the preset is near the clamps' limit).
TRUTH = Coefficients(*(PRESETS['al7075_t6_carbide'].as_array()
                       * np.array([0.8, 0.9, 0.8, 1.2, 0.8, 1.5])))


def library_plan(config, condition, pass_index, schedule=None, record=None,
                 liftoff_margin=0.0, slip_margin=0.0, first_plan=None):
    """The library's clamp plan (ray search) of a pass, over the clamps' force ranges."""
    lo = np.array([e.force_range[0] for e in config.clamps])
    hi = np.array([e.force_range[1] for e in config.clamps])
    load = pass_load(config, condition, pass_index, schedule if pass_index > 1 else None,
                     record=record)
    return optimize_clamps(ClampProblem(config, load, lo, hi, liftoff_margin, slip_margin,
                                        damping_ratio=0.04), 'ray', first_plan=first_plan)


def write_wrench_bag(bag, config, condition, seconds=0.3):
    """A bag of the cut with the TRUTH coefficients: ``seconds`` of WrenchBatch at RATE."""
    store = fixture_typestore()
    n = int(seconds * RATE)
    t = np.arange(n) / RATE
    force, torque = milling_forces(dataclasses.replace(condition, coefficients=TRUTH), t)
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conn = writer.add_connection('/cell/dynamometer/wrench_batch',
                                     'fixture_msgs/msg/WrenchBatch', typestore=store)
        for k in range(0, n, BATCH):
            f, g = force[k:k + BATCH], torque[k:k + BATCH]
            msg = WrenchBatch(sample_period=1.0 / RATE, force_x=f[:, 0].tolist(),
                              force_y=f[:, 1].tolist(), force_z=f[:, 2].tolist(),
                              torque_x=g[:, 0].tolist(), torque_y=g[:, 1].tolist(),
                              torque_z=g[:, 2].tolist())
            msg.header.frame_id = config.sensors['dynamometer'].frame_id
            msg.header.stamp = seconds_to_stamp(100.0 + t[k])
            writer.write(conn, int((100.0 + t[k]) * 1e9), serialize_message(msg))
