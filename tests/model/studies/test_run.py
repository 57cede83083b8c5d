"""Running studies (thesis Ch. 6): the Table 6.5 trends, and local, process and Dask
execution giving the same table."""

import numpy as np
import pytest

from fixture_nodes.model import studies as study

from conftest import CONFIG_DIR

STUDIES = CONFIG_DIR / 'studies'
FACTORIAL = STUDIES / 'deng2006_ch6_factorial.yaml'
SENSITIVITY = STUDIES / 'deng2006_ch6_sensitivity.yaml'


def reduced(path=FACTORIAL, **operation):
    """The committed spec with a cheaper operation evaluation (every 8th pass)."""
    import yaml
    data = yaml.safe_load(path.read_text())
    data['operation'].update({'passes': {'every': 8}, **operation})
    return study.parse_spec(data, path)


@pytest.fixture(scope='module')
def factorial():
    return study.run_study(reduced(), workers=1)


def by_levels(result):
    return {tuple(sorted(r.case.items())): r for r in result.results}


def test_clamp_force_raises_the_lift_off_margin(factorial):
    """Table 6.5: 5,000 N always lifts less than 3,000 N, all else equal (in the thesis by
    7-11 um, here by 1-9 um; the clamp preload presses every contact harder)."""
    cases = by_levels(factorial)
    pairs = 0
    for key, low in cases.items():
        if dict(key)['clamp_force'] != 3000.0:
            continue
        high = cases[tuple(sorted({**dict(key), 'clamp_force': 5000.0}.items()))]
        assert high.worst_liftoff < low.worst_liftoff - 0.5e-6, dict(key)
        pairs += 1
    assert pairs == 8


def pairs_3000_5000(result):
    """(3,000 N case, the same case at 5,000 N) for every pair of the factorial."""
    cases = by_levels(result)
    return [(low, cases[tuple(sorted({**dict(key), 'clamp_force': 5000.0}.items()))])
            for key, low in cases.items() if dict(key)['clamp_force'] == 3000.0]


@pytest.mark.parametrize('static, zeta', [('clamp-loads', 0.05), ('frictionless', 0.0)])
def test_unstable_at_3000_N_is_stable_at_5000_N(static, zeta):
    """Thesis Table 6.5: every case unstable at Fc = 3,000 N is stable at 5,000 N. It holds
    with the clamps as known normal loads (static variant clamp-loads, the one whose
    lift-off at rest matches the thesis's mu 0.25 cases) at the measured level of damping
    (5 %), and, undamped as the thesis, with a frictionless preload; each with unstable
    cases at 3,000 N, so the statement is not vacuous (docs/thesis.md, Table 6.5)."""
    spec = study.fix_factor(study.fix_factor(reduced(), 'static', static),
                            'damping_ratio', zeta)
    pairs = pairs_3000_5000(study.run_study(spec))
    assert len(pairs) == 8
    unstable = [(low, high) for low, high in pairs if not low.stable]
    assert len(unstable) >= 4
    for low, high in unstable:
        assert high.stable, (low.case, high.worst_slip, high.slip_contact)


def test_exact_optimum_undamped_does_not_give_the_trend(factorial):
    """The documented reason the default model misses the trend: with the exact optimum
    (contacts on the friction cone) and no damping, the response from rest slips by
    hundreds of N at 5,000 N as well (near-resonant tooth-passing harmonics)."""
    pairs = pairs_3000_5000(factorial)
    assert all(not high.stable and high.worst_slip > 50.0 for _, high in pairs)


def test_clamp_force_lowers_slip_with_damping():
    """With the measured level of damping (zeta 5 %, thesis Ch. 4-5) the clamp force
    effect of Table 6.5 is there: 5,000 N slips less than 3,000 N in every pair."""
    import yaml
    data = yaml.safe_load(FACTORIAL.read_text())
    data['factors'] = {'friction': [0.25, 0.35], 'layout': [1, 2],
                       'clamp_force': [3000, 5000], 'damping_ratio': [0.05]}
    data['case_order'] = ['layout', 'clamp_force', 'friction', 'damping_ratio']
    data['operation'].update({'passes': {'every': 8}})
    result = study.run_study(study.parse_spec(data, FACTORIAL))
    cases = by_levels(result)
    for key, low in cases.items():
        if dict(key)['clamp_force'] == 3000.0:
            high = cases[tuple(sorted({**dict(key), 'clamp_force': 5000.0}.items()))]
            assert high.worst_slip < low.worst_slip - 20.0, dict(key)


def test_processes_and_dask_give_the_serial_table():
    distributed = pytest.importorskip('dask.distributed')
    import yaml
    data = yaml.safe_load(FACTORIAL.read_text())
    data['factors'] = {'friction': [0.25, 0.35], 'clamp_force': [3000, 5000]}
    data.pop('case_order')
    data['operation'].update({'passes': 'first-last', 'positions': [0.5]})
    spec = study.parse_spec(data, FACTORIAL)
    serial = study.run_study(spec)
    local = study.run_study(spec, workers=2)
    # One thread in the process: threadpoolctl's BLAS limit is per process, and cases in
    # concurrent threads of one process race on it (differences of ~1e-7 relative).
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = study.run_study(spec, client=client)
    assert remote.executor.startswith('dask')
    for other in (local, remote):
        assert [r.case for r in other.results] == [r.case for r in serial.results]
        for a, b in zip(serial.results, other.results, strict=True):
            np.testing.assert_allclose(b.liftoff, a.liftoff, rtol=1e-12, atol=1e-15)
            np.testing.assert_allclose(b.slip, a.slip, rtol=1e-12, atol=1e-9)
    assert serial.results[0].worst_slip != serial.results[1].worst_slip   # cases differ
