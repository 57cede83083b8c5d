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


# Live sensor drivers (force/torque amplifiers, IMUs) publish with the sensor-data profile:
# best effort, keep last. A reliable subscription cannot connect to them; this one can (and
# to reliable publishers too, at the cost of losing samples when it falls behind).
SENSOR = QoSProfile(depth=1000, history=HistoryPolicy.KEEP_LAST,
                    reliability=ReliabilityPolicy.BEST_EFFORT,
                    durability=DurabilityPolicy.VOLATILE)

INPUT_PROFILES = {'reliable': LOSSLESS, 'best_effort': SENSOR}


def input_qos(choice: str) -> QoSProfile:
    """The subscription profile of a stream input: ``reliable`` (keep all: replays,
    lossless) or ``best_effort`` (sensor data: live drivers)."""
    try:
        return INPUT_PROFILES[choice]
    except KeyError:
        raise ValueError(f'QoS {choice!r} is not one of {", ".join(INPUT_PROFILES)}') from None


def describe(qos) -> str:
    """A QoS profile in words: ``reliable, transient_local, keep_last 1000`` (the history
    is left out where unknown, as in the endpoint info of a remote publisher)."""
    words = [qos.reliability.name.lower(), qos.durability.name.lower()]
    if qos.history == HistoryPolicy.KEEP_LAST:
        words.append(f'keep_last {qos.depth}')
    elif qos.history == HistoryPolicy.KEEP_ALL:
        words.append('keep_all')
    return ', '.join(words)


def qos_compatible(publisher, subscription) -> bool:
    """Can a publisher with this profile serve a subscription with that one?"""
    from rclpy.qos import qos_check_compatible, QoSCompatibility
    return qos_check_compatible(publisher, subscription)[0] != QoSCompatibility.ERROR


# tf2_ros's broadcaster profiles, so that every TF listener hears the view node: /tf is
# STREAM's (reliable, volatile, depth 100), /tf_static LATCHED's (transient local, depth 1).
TF = STREAM
TF_STATIC = LATCHED
