"""The stream core: the suite's live computation as pure functions of stamped data.

:class:`DynamicsStream` turns wrench samples and state changes into predicted motion,
accelerometer signal and fixture states; :class:`StabilityStream` turns motion and
fixture states into margin windows; :mod:`~fixture_nodes.model.stream.inputs` reads and
checks the contract's messages. The nodes are adapters around them, and an offline replay
runs them directly, so a replay at any speed or offline gives the same outputs.
"""

from fixture_nodes.model.stream.dynamics import (
    DynamicsStream,
    ERROR,
    MotionOutput,
    Notice,
    OK,
    StateOutput,
    STREAMS,
    WARN,
)
from fixture_nodes.model.stream.inputs import InputError, MassInput, Samples, stamp_ns
from fixture_nodes.model.stream.stability import MarginWindow, StabilityStream
from fixture_nodes.model.stream.timeline import NEVER, Timeline

__all__ = [
    'DynamicsStream', 'ERROR', 'InputError', 'MarginWindow', 'MassInput', 'MotionOutput',
    'NEVER', 'Notice', 'OK', 'Samples', 'StabilityStream', 'stamp_ns', 'StateOutput',
    'STREAMS', 'Timeline', 'WARN',
]
