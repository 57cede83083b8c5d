"""The stability alarm: episodes of margins windows in data time, an off-delay to clear."""

import numpy as np
import pytest

from fixture_nodes.model.mechanics.stability import LIFTOFF, SLIP, STICK
from fixture_nodes.model.stream import MarginWindow
from fixture_nodes.model.stream.alarm import StabilityAlarm

WINDOW = 10_000_000         # [ns] 10 ms windows


def window(k: int, status) -> MarginWindow:
    """Window k (end k * 10 ms) with ``status`` per contact; the worst samples 3 ms before
    its end."""
    status = np.asarray(status, dtype=np.uint8)
    n = len(status)
    end = k * WINDOW
    when = np.full(n, end - 3_000_000, dtype=np.int64)
    return MarginWindow(end - WINDOW + 100_000, end, np.zeros(n), np.zeros(n), status,
                        when, when, 100)


def changes(alarm, statuses, first: int = 1):
    return [(k, c) for k, s in enumerate(statuses, first)
            if (c := alarm.update(window(k, s))) is not None]


def test_a_flickering_cut_is_one_alarm_that_grows_and_clears_after_the_hold():
    """Unstable every other window for 0.2 s: one 'raised', a 'grown' when C1 joins and
    when L1's slip turns to lift-off, nothing for the stable windows in between or for
    the repeats; 'cleared' by the first stable window 0.5 s (50 windows) after the last
    unstable one, not one window earlier."""
    alarm = StabilityAlarm(0.5)
    flicker = [[SLIP, STICK] if k % 2 == 0 else [STICK, STICK] for k in range(20)]
    flicker[10] = [SLIP, SLIP]
    flicker[14] = [LIFTOFF, STICK]
    stable = [[STICK, STICK]] * 60
    got = changes(alarm, flicker + stable)
    assert [(k, c.kind) for k, c in got] == [(1, 'raised'), (11, 'grown'), (15, 'grown'),
                                             (19 + 50, 'cleared')]
    raised, grown, lift, cleared = (c for _, c in got)
    assert raised.unstable == ((0, SLIP),) and raised.since == 1 * WINDOW - 3_000_000
    assert grown.unstable == ((0, SLIP), (1, SLIP))
    assert lift.unstable == ((0, SLIP), (0, LIFTOFF), (1, SLIP))
    assert cleared.last == 19 * WINDOW and cleared.windows == 10 and not alarm.active
    # A new instability after the clear is a new episode, with only its own contacts.
    again = alarm.update(window(200, [STICK, LIFTOFF]))
    assert again.kind == 'raised' and again.unstable == ((1, LIFTOFF),)
    assert again.windows == 1 and again.since == 200 * WINDOW - 3_000_000


def test_no_hold_clears_at_the_first_stable_window():
    alarm = StabilityAlarm(0.0)
    got = changes(alarm, [[SLIP], [STICK], [SLIP], [SLIP], [STICK]])
    assert [(k, c.kind) for k, c in got] == [(1, 'raised'), (2, 'cleared'), (3, 'raised'),
                                             (5, 'cleared')]


def test_an_episode_lasts_while_the_data_does_not_show_the_hold():
    """The hold is data time: stable windows 0.49 s after the last unstable one do not
    clear it, however long they take to arrive."""
    alarm = StabilityAlarm(0.5)
    assert changes(alarm, [[LIFTOFF]] + [[STICK]] * 49)[0][1].kind == 'raised'
    assert alarm.active
    assert alarm.update(window(51, [STICK])).kind == 'cleared'


@pytest.mark.parametrize('hold', [-0.1, float('nan')])
def test_a_hold_below_zero_or_nan_is_refused(hold):
    with pytest.raises(ValueError, match='alarm hold'):
        StabilityAlarm(hold)
