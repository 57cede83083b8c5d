"""The smallest clamp forces for one pass (thesis Ch. 7, eq. 7.1).

The Chapter 3 fixture with a light first-pass cut (0.1 mm/tooth instead of Table 3.4's
0.6 mm/tooth: at 10 kN on both clamps L3 still slips) and 4 % modal damping: the ray
search finds the clamp forces of least 2-norm that keep every contact's worst lift-off and
slip value over four tool revolutions at or below zero (eq. 3.1). We check what makes the
result an optimum on the stability boundary: it is stable, and 3 % less force along the
same direction is not. docs/clamping.md has the method and the comparison with PSO.
Run: ``python docs/examples/clamp_plan.py``.
"""

import numpy as np

from fixture_nodes.model import load_config, MillingCondition
from fixture_nodes.model.clamping import ClampProblem, optimize_clamps, pass_load
from fixture_nodes.resources import config_dir

config = load_config(config_dir() / 'deng2006_ch3.yaml')
condition = MillingCondition.from_operation(config.operation, feed_per_tooth=1e-4)
load = pass_load(config, condition, 1)          # pass 1: the uncut part at the config's M
lower = np.array([e.force_range[0] for e in config.clamps])   # [N]
upper = np.array([e.force_range[1] for e in config.clamps])   # [N] rated forces
problem = ClampProblem(config, load, lower, upper, damping_ratio=0.04)

plan = optimize_clamps(problem, 'ray')
e = plan.evaluation
names = [c.name for c in config.clamps]
print(f'pass {plan.pass_index} ({plan.method}): '
      + ', '.join(f'{n} {f:.1f} N' for n, f in zip(names, plan.forces, strict=True))
      + f', |F| = {plan.objective:.1f} N, {plan.evaluations} model evaluations')
print(f'  worst lift-off {e.liftoff * 1e6:.2f} um, worst slip {e.slip:.1f} N '
      f'(limiting: {e.kind} at {e.limiting}), lowest natural frequency '
      f'{e.lowest_frequency:.1f} Hz')
thesis = problem.evaluate([7861.0, 5527.0])     # the thesis's forces for the Table 3.4 cut
print(f'  the thesis forces 7861 / 5527 N on this cut: |F| {np.linalg.norm(thesis.forces):.0f}'
      f' N, {"stable" if thesis.feasible else "unstable"}')

assert plan.feasible and e.liftoff <= 0 and e.slip <= 0
assert np.all(plan.forces >= lower - 1e-9) and np.all(plan.forces <= upper + 1e-9)
weaker = problem.evaluate(0.97 * plan.forces)
print(f'  3 % less along the same direction: worst lift-off {weaker.liftoff * 1e6:.2f} um, '
      f'slip {weaker.slip:.1f} N -> {"stable" if weaker.feasible else "unstable"}')
assert not weaker.feasible
