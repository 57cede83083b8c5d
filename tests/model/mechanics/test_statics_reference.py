"""The compiled Newton (kernels.kkt_solve) gives the static solutions of the numpy Newton it
replaced, to rounding: every bundled config and static variant, a chain of random clamp
forces (a cold solve, then each warm-started from the previous solution: active-set
changes, fallbacks and polishes included), against the solutions the numpy code gave
(main at be439bc, stored in tests/data/statics_reference.json).

Not bit for bit: the numpy code's cube roots are numpy's (SIMD on a machine with AVX-512,
correctly rounded 99 % of the time; libm's otherwise), the kernel's are libm's, and the
sums run in another order, so the forces differ in the last bits (up to 6e-16 of the load
measured); the same numpy code differs as much between an AVX-512 and an AVX2 machine.

Regenerate (only when the physics changes, and say so): ``python
tests/model/mechanics/test_statics_reference.py``."""

import json
import pathlib
import sys

import numpy as np
import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.mechanics.statics import solve_static, STATIC_VARIANTS, StaticModelError
from fixture_nodes.model.mechanics.system import FixtureModel

ROOT = pathlib.Path(__file__).resolve().parents[3]
REFERENCE = ROOT / 'tests' / 'data' / 'statics_reference.json'
CONFIGS = sorted(p for p in (ROOT / 'fixture_nodes' / 'config').glob('*.yaml')
                 if p.name != 'cell_params.yaml')
SOLVES = 6      # per config and variant


def chain(path, variant):
    """The solutions (or StaticModelError messages) of the chain of one config and
    variant: random clamp forces within the force ranges (seeded), cold, then warm."""
    config = load_config(path)
    model = FixtureModel(config, yield_limit=False)
    lo = np.array([e.force_range[0] for e in config.clamps])
    hi = np.array([e.force_range[1] for e in config.clamps])
    rng = np.random.default_rng(2026)
    previous, out = None, []
    for forces in lo + rng.random((SOLVES, lo.size)) * (hi - lo):
        try:
            sol = solve_static(model.configuration, model.law, model.clamp_mask, forces,
                               model.mass_state.mass * np.asarray(config.gravity),
                               model.friction, x0=previous, yield_limit=False,
                               variant=variant)
        except StaticModelError as exc:
            out.append({'error': str(exc)})
            continue
        previous = sol.forces
        out.append({'forces': sol.forces.tolist(), 'load': sol.applied_load,
                    'energy': sol.complementary_energy, 'method': sol.method})
    return out


@pytest.mark.parametrize('variant', STATIC_VARIANTS)
@pytest.mark.parametrize('path', CONFIGS, ids=[p.stem for p in CONFIGS])
def test_static_solutions_are_the_numpy_newtons_to_rounding(path, variant):
    """Each solution equals the stored one to 1e-13 of the applied load (the energy to
    1e-13), by the same method (warm Newton, polished conic, plain conic); the same
    failures fail with the same reason."""
    stored = json.loads(REFERENCE.read_text())[f'{path.stem} {variant}']
    now = chain(path, variant)
    assert len(now) == len(stored) == SOLVES
    for a, b in zip(now, stored, strict=True):
        assert a.keys() == b.keys()
        if 'error' in b:
            assert a['error'] == b['error']
            continue
        assert a['method'] == b['method']
        error = np.max(np.abs(np.subtract(a['forces'], b['forces']))) / b['load']
        assert error <= 1e-13, f'{error:.3g} of the load'
        assert a['energy'] == pytest.approx(b['energy'], rel=1e-13)
    if (path.stem, variant) != ('deng2006_ch7', 'frictionless'):   # cannot hold: errors only
        assert any('forces' in b for b in stored), 'nothing was compared'


def record() -> None:
    data = {f'{path.stem} {variant}': chain(path, variant)
            for path in CONFIGS for variant in STATIC_VARIANTS}
    REFERENCE.write_text(json.dumps(data, indent=1) + '\n')
    print(f'wrote {REFERENCE}', file=sys.stderr)


if __name__ == '__main__':
    record()
