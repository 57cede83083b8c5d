"""The Chapter 3 fixture at rest: static contact forces (thesis eq. 3.19) and natural
frequencies (eq. 3.3, 3.26), with independent checks of both.

The block (72.9 kg) sits on six locators and is pressed by two clamps (7,861 N and
5,527 N). The static model finds the contact forces of minimum complementary energy;
here we check them against equilibrium with the configuration matrix [S] and against the
friction cones, and the natural frequencies against scipy's generalised eigenproblem of
[K] and [M]. Run: ``python docs/examples/static_and_modes.py``.
"""

import numpy as np
from scipy.linalg import eigh

from fixture_nodes.model import FixtureModel, load_config
from fixture_nodes.resources import config_dir

config = load_config(config_dir() / 'deng2006_ch3.yaml')
model = FixtureModel(config)             # the config's clamp forces, uncut part
static = model.static

print(f'{config.name}: {model.mass_state.mass:.1f} kg, clamps '
      + ', '.join(f'{e.name} {f:.0f} N' for e, f in zip(config.clamps, model.clamp_forces,
                                                         strict=True)))
print(f'{"contact":<8} {"P [N]":>9} {"|Q| [N]":>9} {"|Q|/(mu P)":>11}')
tangential = np.linalg.norm(static.tangential_force, axis=1)
for name, p, q in zip(model.names, static.normal_force, tangential, strict=True):
    print(f'{name:<8} {p:9.1f} {q:9.1f} {q / (model.friction * p):11.3f}')

# Equilibrium (eq. 3.11): the contact forces, mapped to a wrench about the CG by [S],
# balance the weight. Computed here from [S], not taken from the solver's own residual.
weight = np.concatenate((model.mass_state.mass * config.gravity, np.zeros(3)))
residual = config.configuration_matrix() @ static.forces + weight
load = static.applied_load               # [N] weight + clamp forces
print(f'equilibrium residual {np.linalg.norm(residual):.2e} N of {load:.0f} N applied')
assert np.linalg.norm(residual) <= 1e-6 * load

# Unilateral contacts and Coulomb cones: P >= 0, |Q| <= mu P.
assert np.all(static.normal_force >= -1e-9)
assert np.all(tangential <= model.friction * static.normal_force * (1 + 1e-6) + 1e-6 * load)

# Natural frequencies: the model's modal analysis against scipy's eigh(K, M).
reference = np.sqrt(eigh(model.stiffness_matrix, model.mass_matrix, eigvals_only=True))
reference /= 2 * np.pi
print('natural frequencies [Hz]:', ', '.join(f'{f:.1f}' for f in model.natural_frequencies))
assert np.allclose(model.natural_frequencies, reference, rtol=1e-9)
# The values docs/mechanics.md puts beside thesis Table 3.3 (ours are 12-21 % higher).
assert np.allclose(model.natural_frequencies,
                   [298.5, 326.5, 456.7, 512.4, 583.9, 605.2], atol=0.06)
