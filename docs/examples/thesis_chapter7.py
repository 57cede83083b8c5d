"""Thesis Chapter 7 beside our model: the lowest natural frequency at the PSO-optimal clamp
forces (Section 7.4.3: 454.90 Hz first pass, 502.39 Hz last pass), the stability at those
forces under each static variant and criterion form (Fig. 7.8: just stable, slip the
limit), and the PSO search of Table 7.4 / Fig. 7.6 (21 and 16 iterations) on the last
pass. Assumptions as docs/clamping.md: the 300 mm cube, a 215.9 x 125 mm step (17 x 25
passes, 29.9 % removed), the Al 7075 / carbide preset coefficients.
Run: ``python docs/examples/thesis_chapter7.py`` (about 30 s; ``--no-pso`` skips the
swarm).
"""

import sys

import numpy as np

from fixture_nodes.model import FixtureModel, load_config, MillingCondition
from fixture_nodes.model.clamping import ClampProblem, optimize_clamps, pass_load
from fixture_nodes.model.config import CRITERIA, STATIC_VARIANTS
from fixture_nodes.model.machining import build_schedule, step_milling
from fixture_nodes.model.mechanics import StaticModelError
from fixture_nodes.resources import config_dir

config = load_config(config_dir() / 'deng2006_ch7.yaml')
condition = MillingCondition.from_operation(config.operation)
THESIS = {'first': ([4144.0, 3860.1, 3143.5], 454.90, 21),
          'last': ([1523.7, 1837.5, 1191.4], 502.39, 16)}
path = step_milling(config, 0.2159, 0.125, condition.radial_depth, condition.axial_depth)
schedule = build_schedule(config, path, increment=1.0)
last = int(schedule.pass_index.max())
loads = {'first': pass_load(config, condition, 1),
         'last': pass_load(config, condition, last, schedule)}
start = max(int(np.flatnonzero(schedule.pass_index == last)[0]) - 1, 0)
print(f'{config.name}: step of {last} passes, {schedule.removed_fraction[start] * 100:.1f} % '
      f'removed before the last; tooth passing {condition.tooth_passing_frequency:.2f} Hz')

print('\n1. Lowest natural frequency [Hz] at the thesis forces')
print(f'   {"":<14} {"first pass":>10} {"last pass":>10}')
print(f'   {"thesis":<14} {THESIS["first"][1]:10.2f} {THESIS["last"][1]:10.2f}')
f1 = {}
for variant in STATIC_VARIANTS:
    row = []
    for key, load in loads.items():
        try:
            model = FixtureModel(config, clamp_forces=THESIS[key][0],
                                 mass_state=load.mass_state, static_variant=variant)
            f1[variant, key] = model.natural_frequencies[0]
            row.append(f'{f1[variant, key]:10.2f}')
        except StaticModelError:
            row.append(f'{"no static":>10}')
    print(f'   {variant:<14} ' + ' '.join(row))
# Ours is 4-7 % below the thesis at both passes; removal raises it in both.
for key in loads:
    assert 0.92 < f1['optimum', key] / THESIS[key][1] < 0.97
assert f1['optimum', 'last'] > f1['optimum', 'first']

print('\n2. Stability at the thesis forces (worst lift-off [um] / slip [N], > 0 unstable)')
for zeta in (0.0, 0.04):
    for key, load in loads.items():
        for variant in STATIC_VARIANTS:
            cells = []
            for form in CRITERIA:
                problem = ClampProblem(config.with_model(static=variant), load,
                                       np.full(3, 1000.0), np.full(3, 6000.0),
                                       criterion=form, damping_ratio=zeta)
                e = problem.evaluate(THESIS[key][0])
                if not e.limiting:
                    cells.append(f'{form}: no static solution')
                    continue
                cells.append(f'{form} {e.liftoff * 1e6:7.2f} / {e.slip:7.1f} '
                             + ('stable' if e.feasible else f'({e.kind} {e.limiting})'))
            print(f'   zeta {zeta:<4g} {key:<5} {variant:<12} ' + ' | '.join(cells))

if '--no-pso' not in sys.argv:
    print('\n3. Fig. 7.6: the PSO of Table 7.4 (30 particles, w 0.9 -> 0.4, c1 = c2 = 1, at '
          'most 50 iterations, stop after 8 without improvement), last pass, zeta 0.04')
    problem = ClampProblem(config, loads['last'], np.full(3, 1000.0), np.full(3, 6000.0),
                           damping_ratio=0.04)
    plan = optimize_clamps(problem, 'pso', seed=0)
    ray = optimize_clamps(ClampProblem(config, loads['last'], np.full(3, 1000.0),
                                       np.full(3, 6000.0), damping_ratio=0.04), 'ray')
    forces, _, iterations = THESIS['last']
    print(f'   thesis: {forces} N, |F| {np.linalg.norm(forces):.1f} N, {iterations} iterations')
    print(f'   ours:   {np.round(plan.forces, 1).tolist()} N, |F| {plan.objective:.1f} N, '
          f'{len(plan.history) - 1} iterations, {plan.evaluations} evaluations, '
          f'{"stable" if plan.feasible else "INFEASIBLE"} (limit: {plan.evaluation.kind} at '
          f'{plan.evaluation.limiting}); ray search {ray.objective:.1f} N in '
          f'{ray.evaluations} evaluations')
    assert plan.feasible and ray.feasible
    assert ray.objective <= plan.objective * 1.01
    assert np.all(np.diff(plan.history) <= 0)               # the best never gets worse
