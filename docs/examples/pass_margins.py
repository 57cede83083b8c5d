"""A simulated pass and its stability margins (thesis eq. 3.1, Fig. 3.14).

The Chapter 3 first pass (Table 3.4: 2,500 rpm, 12.7 mm radial and 5 mm axial depth,
0.6 mm/tooth, down milling) is simulated from rest for two tool revolutions with the
mechanistic milling force at the machining point M, once undamped (as the thesis) and
once with 5 % modal damping. For each contact the worst lift-off value Delta_z [m] and
macro-slip value [N] over the window are printed; > 0 is unstable. docs/mechanics.md
explains why the undamped pass comes out unstable here where the thesis found it stable
(our second mode sits on the second tooth-passing harmonic).
Run: ``python docs/examples/pass_margins.py``.
"""

import numpy as np

from fixture_nodes.model import FixtureModel, load_config, MillingCondition, simulate_operation
from fixture_nodes.resources import config_dir

config = load_config(config_dir() / 'deng2006_ch3.yaml')
condition = MillingCondition.from_operation(config.operation)
point = config.operation.machining_point           # [m] M of the first pass

models = {zeta: FixtureModel(config, damping_ratio=zeta) for zeta in (0.0, 0.05)}
results = {zeta: simulate_operation(m, condition, point, revolutions=2)
           for zeta, m in models.items()}

undamped, damped = results[0.0], results[0.05]
print(f'{condition.spindle_speed * 30 / np.pi:.0f} rpm, tooth passing '
      f'{condition.tooth_passing_frequency:.1f} Hz, {undamped.time.size} samples over '
      f'{undamped.time[-1] * 1e3:.1f} ms, peak force '
      + ', '.join(f'{f:.0f}' for f in np.abs(undamped.force).max(axis=0)) + ' N')
print(f'{"contact":<8} {"lift-off [um]":>14} {"slip [N]":>9}   {"5 % damping:":>13} '
      f'{"lift-off":>9} {"slip":>8}')
for i, name in enumerate(models[0.0].names):
    u, d = undamped.margins, damped.margins
    print(f'{name:<8} {u.liftoff[i] * 1e6:14.2f} {u.slip[i]:9.1f}   {"":>13} '
          f'{d.liftoff[i] * 1e6:9.2f} {d.slip[i]:8.1f}')
print('undamped:', 'stable' if undamped.margins.stable else 'UNSTABLE',
      '| 5 % damping:', 'stable' if damped.margins.stable else 'UNSTABLE')

# The simulation starts from rest: at the first sample the part has not moved, and the
# static solution holds it, so every contact is stable there (eq. 3.1 at q = 0).
assert np.all(undamped.motion[0] == 0)
rest = models[0.0].criteria().evaluate(np.zeros((1, 6)))
assert rest.stable and np.all(rest.liftoff < 0) and np.all(rest.slip < 0)

# Here 5 % damping lowers every contact's worst slip value.
assert np.all(damped.margins.slip < undamped.margins.slip)
# The dynamic response, not the static load, makes the pass unstable.
assert not undamped.margins.stable
