"""Thesis Chapter 3 beside our model: Table 3.3 (natural frequencies, first and last pass),
the argument that no rescaling of the printed model reaches it, Fig. 3.10 (vibration
amplitude against spindle speed) and Fig. 3.14 / Section 3.6.5 (which contacts are
unstable at 1,646 / 6,082 N; 7,861 / 5,527 N and 5,546 / 5,055 N stable), under each
static variant and criterion form. docs/thesis.md has the tables.
Run: ``python docs/examples/thesis_chapter3.py`` (about 10 s).
"""

import math

import numpy as np
from scipy.optimize import least_squares

from fixture_nodes.model import FixtureModel, load_config, MillingCondition, simulate_operation
from fixture_nodes.model.clamping import ClampProblem, pass_load
from fixture_nodes.model.config import CRITERIA, STATIC_VARIANTS
from fixture_nodes.model.machining import build_schedule, step_milling
from fixture_nodes.model.mechanics import (
    ContactLaw,
    harmonic_sweep,
    modal_analysis,
    system_stiffness,
)
from fixture_nodes.model.mechanics.system import MassState
from fixture_nodes.resources import config_dir

config = load_config(config_dir() / 'deng2006_ch3.yaml')
op = config.operation
condition = MillingCondition.from_operation(op)
FIRST, LAST = np.array([7861.0, 5527.0]), np.array([5546.0, 5055.0])
# Table 3.3: (a) the dynamic model (3.8), (b) ANSYS with the workpiece's compliance [Hz].
THESIS = {'first': ([246.7, 260.5, 406.1, 421.1], [240.1, 253.4, 395.4, 410.2]),
          'last': ([342.5, 323.4, 422.5, 551.5], [303.1, 321.4, 423.2, 494.3])}

path = step_milling(config, 0.254, 0.150, stepover=op.radial_depth,
                    depth_per_level=op.axial_depth)
schedule = build_schedule(config, path, increment=1.0)
before_last = MassState.from_schedule(schedule, schedule.pass_rows()[599])
states = {'first': (FIRST, None), 'last': (LAST, before_last)}

removed = schedule.removed_fraction[schedule.pass_rows()[599]] * 100
print('1. Table 3.3: natural frequencies f1..f4 [Hz]')
print(f'   {"":<28} {"first pass":>30}   {f"last pass ({removed:.1f} % removed)":>30}')
for label, column in (('thesis (a) dynamic model', 0), ('thesis (b) FE', 1)):
    print(f'   {label:<28} ' + '   '.join(' '.join(f'{f:7.1f}' for f in THESIS[k][column])
                                       for k in states))
models = {}
for variant in STATIC_VARIANTS:
    row = []
    for key, (forces, mass) in states.items():
        models[variant, key] = FixtureModel(config, clamp_forces=forces, mass_state=mass,
                                            static_variant=variant)
        row.append(' '.join(f'{f:7.1f}' for f in models[variant, key].natural_frequencies[:4]))
    print(f'   {"ours, " + variant:<28} ' + '   '.join(row))
thesis_a, thesis_b = (np.array(x) for x in THESIS['first'])
ours = models['optimum', 'first'].natural_frequencies[:4]
print(f'   thesis FE / model: {" ".join(f"{r:.3f}" for r in thesis_b / thesis_a)} (uniform: '
      "the same mass and springs in both, the FE adds the part's compliance)")
shape = lambda f: np.array([f[1] / f[0], f[2] / f[0], f[3] / f[2]])   # noqa: E731
print(f'   shape f2/f1, f3/f1, f4/f3: thesis {" ".join(f"{r:.3f}" for r in shape(thesis_a))}, '
      f'ours {" ".join(f"{r:.3f}" for r in shape(ours))}')
scale = float(np.mean((thesis_a / ours) ** 2))
print(f'   one stiffness factor for all springs ({scale:.3f}) scales every f by '
      f'{math.sqrt(scale):.3f} and leaves the shape: residual '
      f'{np.abs(math.sqrt(scale) * ours / thesis_a - 1).max() * 100:.1f} %')
assert np.ptp(thesis_b / thesis_a) < 0.002
assert np.all(ours > thesis_a * 1.1)

# Where the strain energy of each mode sits (optimum, first pass).
model = models['optimum', 'first']
d = model.configuration.T @ model.modes.shapes          # (3n, 6) contact displacements
energy = model.local_stiffness.reshape(-1, 1) * d ** 2
energy /= energy.sum(axis=0)
side = np.array([abs(e.normal[2]) < 0.5 for e in config.elements])   # not on the bottom
tangential = np.tile([True, True, False], len(config.elements))
side_t = np.repeat(side, 3) & tangential
print('   strain energy in the tangential (Mindlin) springs of the side contacts, modes 1-4: '
      + ', '.join(f'{x * 100:.0f} %' for x in energy[side_t, :4].sum(axis=0)))
assert np.all(energy[side_t, :4].sum(axis=0) > 0.6)


def frequencies(m, factors):
    """Natural frequencies [Hz] with the composite springs scaled per group: (side
    tangential, side normal, bottom tangential, bottom normal)."""
    side_m = np.array([abs(e.normal[2]) < 0.5 for e in m.config.elements])
    scale = np.ones((side_m.size, 3))
    scale[side_m, :2], scale[side_m, 2] = factors[0], factors[1]
    scale[~side_m, :2], scale[~side_m, 2] = factors[2], factors[3]
    return modal_analysis(system_stiffness(m.configuration, m.local_stiffness * scale),
                          m.mass_matrix).frequencies


ch7_model = FixtureModel(load_config(config_dir() / 'deng2006_ch7.yaml'))
ch7_f1 = ch7_model.natural_frequencies[0]
fits = {'tangential / normal': lambda x: [x[0], x[1], x[0], x[1]],
        'per group (side t, side n, bottom t, bottom n)': lambda x: x}
for label, expand in fits.items():
    size = 2 if label.startswith('tangential') else 4
    fit = least_squares(lambda x, e=expand: frequencies(model, e(x))[:4] / thesis_a - 1,
                        np.full(size, 0.7), bounds=(np.full(size, 0.02), np.full(size, 10.0)))
    ch7_fit = frequencies(ch7_model, expand(fit.x))[0]
    print(f'   spring factors {label}: {" / ".join(f"{x:.2f}" for x in fit.x)}, residual '
          f'{np.abs(fit.fun).max() * 100:.1f} %; the same factors on Ch. 7 (first pass, thesis '
          f'forces): f1 {ch7_f1:.1f} -> {ch7_fit:.1f} Hz (thesis 454.90 Hz)')
    assert abs(ch7_fit - 454.9) > abs(ch7_f1 - 454.9)       # every fit makes Ch. 7 worse
assert np.abs(fit.fun).max() < 0.01                         # four factors fit four values

print('\n2. Fig. 3.10: steady-state amplitude against spindle speed (first pass, undamped)')
rpm = np.arange(500.0, 15001.0, 25.0)
amp = harmonic_sweep(model, condition, op.machining_point, rpm * 2 * math.pi / 60)
translation = np.linalg.norm(amp[:, :3], axis=1)
peaks = [i for i in range(1, len(rpm) - 1)
         if translation[i] > translation[i - 1] and translation[i] >= translation[i + 1]
         and translation[i] > 3 * np.median(translation)]
at = {r: translation[np.searchsorted(rpm, r)] for r in (2000.0, 2450.0, 2500.0, 3000.0)}
flutes = condition.tool.flutes
print(f'   natural frequencies {", ".join(f"{f:.1f}" for f in model.natural_frequencies)} Hz; '
      f'{flutes} flutes: resonance where k x tooth passing = f_n, rpm = 60 f_n / ({flutes} k)')
print('   resonance peaks [rpm]: ' + ', '.join(f'{rpm[i]:.0f}' for i in peaks))
print('   first-harmonic resonances at ' + ', '.join(
    f'{60 * f / flutes:.0f}' for f in model.natural_frequencies) + ' rpm; second at '
    + ', '.join(f'{30 * f / flutes:.0f}' for f in model.natural_frequencies[:2]) + ' rpm')
print('   translation amplitude [um] at ' + ', '.join(f'{r:.0f} rpm {a * 1e6:.1f}'
                                                     for r, a in at.items())
      + f'; 2,500 rpm is {2500 - 30 * model.natural_frequencies[1] / flutes:.0f} rpm above '
      f'the second-harmonic resonance of mode 2 (thesis: away from the peaks)')
assert min(abs(rpm[i] - 2500.0) for i in peaks) <= 100.0      # ours sits next to a peak
assert at[2500.0] > 3 * max(at[2000.0], at[3000.0])

print('\n3. Fig. 3.14 and Section 3.6.5: unstable contacts, 2 revolutions from rest')
cases = {'1,646 / 6,082 N first pass (thesis: lift-off L6; slip L1, L2, C1)':
         (np.array([1646.0, 6082.0]), 1),
         '7,861 / 5,527 N first pass (thesis: stable)': (FIRST, 1),
         '5,546 / 5,055 N last pass (thesis: stable)': (LAST, 600)}
loads = {1: pass_load(config, condition, 1), 600: pass_load(config, condition, 600, schedule)}
for title, (forces, pass_index) in cases.items():
    print(f'   {title}')
    for zeta in (0.0, 0.05):
        for variant in STATIC_VARIANTS:
            cells = []
            for form in CRITERIA:
                problem = ClampProblem(config.with_model(static=variant), loads[pass_index],
                                       forces, forces, criterion=form, damping_ratio=zeta)
                model_v = FixtureModel(config.with_model(static=variant), clamp_forces=forces,
                                       mass_state=loads[pass_index].mass_state,
                                       criterion=form, damping_ratio=zeta)
                e = problem.evaluate(forces)
                q, _, _ = model_v.integrator(loads[pass_index].dt).step(
                    model_v.generalized_force(loads[pass_index].force, None,
                                              loads[pass_index].machining_point))
                m = model_v.criteria().evaluate(q)
                lift = [n for n, v in zip(model_v.names, m.liftoff, strict=True) if v > 0]
                slip = [n for n, v in zip(model_v.names, m.slip, strict=True) if v > 0]
                assert e.feasible == m.stable
                cells.append('stable' if m.stable else
                             f'L-off {",".join(lift) or "-"}; slip {",".join(slip) or "-"}')
            print(f'     zeta {zeta:<4g} {variant:<12} ' + ' | '.join(
                f'{form}: {c}' for form, c in zip(CRITERIA, cells, strict=True)))

print('\n4. Eq. 3.18 (P <= S_y pi a^2) at the thesis clamp forces: mean / peak Hertz '
      'pressure over S_y (1: the printed limit; ~1.1 first yield; ~3 fully plastic)')
for file, forces in (('deng2006_ch3.yaml', [[7861.0, 5527.0], [5546.0, 5055.0],
                                            [1646.0, 6082.0]]),
                     ('deng2006_ch6_layout1.yaml', [[3000.0] * 4, [5000.0] * 4]),
                     ('deng2006_ch7.yaml', [[4144.0, 3860.1, 3143.5],
                                            [1523.7, 1837.5, 1191.4]])):
    cfg = load_config(config_dir() / file)
    for f in forces:
        m = FixtureModel(cfg, clamp_forces=f)
        ratio = m.mean_pressure_ratio[m.clamp_mask]
        print(f'   {cfg.name:<22} clamps {"/".join(f"{x:.0f}" for x in f):<22} p_mean/S_y '
              + ', '.join(f'{x:.2f}' for x in ratio) + f'; peak up to {1.5 * ratio.max():.2f}')
        assert np.all(ratio > 1.5)                      # (3.18) cannot have been enforced
    yield_force = float(ContactLaw.from_config(cfg).yield_force[0])
    print(f'   {"":<22} (3.18) allows P <= {yield_force:.0f} N per contact')

# simulate_operation (analyze) and the planner's pass load give the same verdict.
check = simulate_operation(models['optimum', 'first'], condition, op.machining_point)
assert not check.margins.stable
