"""Timeline: a value applies at and after its stamp, whatever the insertion order."""

import itertools

from fixture_nodes.model.stream.timeline import NEVER, Timeline


def test_values_apply_from_their_stamp_in_any_insertion_order():
    entries = [(10, 'a'), (20, 'b'), (30, 'c')]
    for order in itertools.permutations(entries):
        line = Timeline('initial')
        for stamp, value in order:
            line.add(stamp, value)
        assert [line.at(t) for t in (5, 10, 19, 20, 29, 30, 99)] == \
            ['initial', 'a', 'a', 'b', 'b', 'c', 'c']
        assert list(line.between(10, 30)) == [(20, 'b'), (30, 'c')]
        assert line.watermark == 30 and line.seen


def test_forget_keeps_the_value_in_force_and_restart_keeps_the_latest():
    line = Timeline(0)
    for k in range(1, 6):
        line.add(10 * k, k)
    line.forget(35)
    assert line.at(35) == 3 and line.at(0) == 2 and line.stamps == [30, 40, 50]
    line.restart()
    assert line.at(-(10 ** 12)) == 5 and line.watermark == NEVER and len(line) == 0
