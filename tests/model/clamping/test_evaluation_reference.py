"""The clamp planner's evaluations and plans are those of the planner before the static
Newton was compiled (main at be439bc, stored in tests/data/clamping_reference.json), to
rounding: random passes of tests/clampcases.py, each problem evaluated at seeded random
clamp forces in turn (each static solve warm-started from the previous one, as in a plan),
and the default plan of some of them.

An evaluation is the static solution (equal to about 1e-16 of the load:
test_statics_reference.py) pushed through stiffness, modes and the response over the
pass; one unit in the last place of a normal force moves its lift-off and slip values
(normalised, LIFTOFF_SCALE and SLIP_SCALE) by about 3e-12, so they are compared to 1e-10.
A plan is the end of a search whose line searches stop on the stability boundary, where a
value within rounding of 0 decides the next step: the path (the evaluation count) may
change with the last bits, as it does for the numpy code between an AVX-512 and an AVX2
machine (3 of the 20 passes), so the plan's forces and norm are compared (to 1e-8), not the
count.

Regenerate (only when the model changes, and say so): ``python
tests/model/clamping/test_evaluation_reference.py``."""

import functools
import json
import pathlib
import sys

import numpy as np
import pytest

from fixture_nodes.model.clamping import optimize_clamps

ROOT = pathlib.Path(__file__).resolve().parents[3]
REFERENCE = ROOT / 'tests' / 'data' / 'clamping_reference.json'
EVALUATED = 6        # passes whose evaluations are compared
POINTS = 8           # evaluations per pass
PLANNED = (0, 1, 2, 3)   # passes whose plans are compared (1: the path changes, not the plan)


@functools.cache
def cases():
    from clampcases import random_cases
    return random_cases(max(EVALUATED, max(PLANNED) + 1))


def evaluations(index):
    """The evaluations of pass ``index`` at its seeded points, in order."""
    problem = cases()[index].problem()
    rng = np.random.default_rng(index)
    points = problem.lower + rng.random((POINTS, problem.lower.size)) * (
        problem.upper - problem.lower)
    out = []
    for x in points:
        e = problem.evaluate(x)
        out.append({'feasible': e.feasible, 'kind': e.kind, 'limiting': e.limiting,
                    'frequency': e.lowest_frequency,
                    'constraints': None if e.constraints is None else e.constraints.tolist()})
    return out


def plan(index):
    p = optimize_clamps(cases()[index].problem(), 'ray')
    return {'forces': p.forces.tolist(), 'objective': p.objective, 'feasible': p.feasible,
            'evaluations': p.evaluations}


@functools.cache
def stored():
    return json.loads(REFERENCE.read_text())


@pytest.mark.parametrize('index', range(EVALUATED))
def test_evaluations_are_the_numpy_newtons_to_rounding(index):
    """Stable or not, which contact limits and how, the lowest natural frequency (to
    1e-12) and every contact's lift-off and slip value (to 1e-10 of max(|value|, 1))."""
    kinds = set()
    for a, b in zip(evaluations(index), stored()['evaluations'][str(index)], strict=True):
        assert (a['feasible'], a['kind'], a['limiting']) == (
            b['feasible'], b['kind'], b['limiting'])
        if b['constraints'] is None:             # the static model failed: no values
            assert a['constraints'] is None
            continue
        assert a['frequency'] == pytest.approx(b['frequency'], rel=1e-12)
        scale = np.maximum(np.abs(b['constraints']), 1.0)
        assert np.max(np.abs(np.subtract(a['constraints'], b['constraints'])) / scale) <= 1e-10
        kinds.add(a['feasible'])
    assert kinds, 'nothing was compared'


@pytest.mark.parametrize('index', PLANNED)
def test_plans_are_the_numpy_newtons_to_rounding(index):
    """The default plan's forces and norm to 1e-8, and whether it is stable."""
    a, b = plan(index), stored()['plans'][str(index)]
    assert a['feasible'] == b['feasible']
    np.testing.assert_allclose(a['forces'], b['forces'], rtol=1e-8)
    assert a['objective'] == pytest.approx(b['objective'], rel=1e-8)


def record() -> None:
    sys.path.insert(0, str(ROOT / 'tests'))
    data = {'evaluations': {str(i): evaluations(i) for i in range(EVALUATED)},
            'plans': {str(i): plan(i) for i in PLANNED}}
    REFERENCE.write_text(json.dumps(data, indent=1) + '\n')
    print(f'wrote {REFERENCE}', file=sys.stderr)


if __name__ == '__main__':
    record()
