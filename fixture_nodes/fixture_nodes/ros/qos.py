"""QoS profiles of the suite's topics."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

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


# State topics whose every message counts (mass properties, fixture state: each applies
# from its stamp): latched for late joiners, and a deep history so that a burst of changes
# is not collapsed to the last one before a slow reader has it.
STATE = QoSProfile(depth=1000, history=HistoryPolicy.KEEP_LAST,
                   reliability=ReliabilityPolicy.RELIABLE,
                   durability=DurabilityPolicy.TRANSIENT_LOCAL)
