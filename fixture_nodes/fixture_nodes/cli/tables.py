"""The text tables that ``fixture-cell`` prints (SI values shown in the units of the
headings: mm, um, N, Hz). Each function returns the lines; the commands print them."""

from __future__ import annotations

import math

import numpy as np

from fixture_nodes.model.config import FixtureConfig
from fixture_nodes.model.mechanics.stability import LIFTOFF, SLIP

STATUS_NAMES = {0: 'stick', SLIP: 'slip', LIFTOFF: 'liftoff'}
DOF_NAMES = ['dx', 'dy', 'dz', 'rx', 'ry', 'rz']
# Thesis Section 7.4.3: minimum clamp forces [N] and f1 [Hz] of the first and last pass.
THESIS_CH7 = {'first': ([4144.0, 3860.1, 3143.5], 454.90),
              'last': ([1523.7, 1837.5, 1191.4], 502.39)}


def _vec(v: np.ndarray, scale: float = 1.0, fmt: str = '{:8.2f}') -> str:
    return ' '.join(fmt.format(x * scale) for x in v)


def format_fixture(config: FixtureConfig) -> str:
    """Human-readable summary of a fixture configuration (positions in mm)."""
    wp = config.workpiece
    lines = [f'fixture: {config.name}']
    if config.description:
        lines.append(f'  {config.description.strip()}')
    if config.source is not None:
        lines.append(f'  file: {config.source}')
    shape = wp.shape
    if hasattr(shape, 'size'):
        geometry = (f'box {_vec(shape.size, 1e3, "{:.1f}").replace(" ", " x ")} mm '
                    f'centred at [{_vec(shape.center, 1e3, "{:.1f}")}] mm')
    else:
        geometry = f'mesh {shape.path.name}'
    lines += [
        f'workpiece: {geometry}, {wp.material.name}',
        f'  volume {wp.volume * 1e6:.1f} cm^3, mass {wp.mass:.3f} kg, '
        f'weight {wp.mass * np.linalg.norm(config.gravity):.1f} N',
        f'friction: mu_s = {config.friction_static:g}',
        f'gravity: [{_vec(config.gravity, 1.0, "{:g}")}] m/s^2',
        '',
        f'elements ({len(config.locators)} locators, {len(config.clamps)} clamps; '
        'positions in mm, fixture frame; normal = inward workpiece normal):',
        f'  {"#":>2} {"name":<6} {"role":<8} {"type":<10} {"x":>8} {"y":>8} {"z":>8}   '
        f'{"normal":<20} {"force [N]":>10} {"range [N]":>18}',
    ]
    for e in config.elements:
        force = f'{e.force:10.1f}' if e.is_clamp else f'{"":>10}'
        rng = (f'{e.force_range[0]:8.0f} - {e.force_range[1]:<7.0f}' if e.is_clamp
               else f'{"":>18}')
        normal = '[' + ', '.join(f'{x:+.3f}' for x in e.normal) + ']'
        lines.append(f'  {e.index + 1:>2} {e.name:<6} {e.role:<8} {e.type.name:<10} '
                     f'{_vec(e.position, 1e3)}   {normal:<20} {force} {rng}')
    lines.append('')
    for name, t in config.element_types.items():
        lines.append(f'element type {name}: {t.material.name}, tip radius '
                     f'{t.tip_radius * 1e3:g} mm, {t.body.shape} body d = '
                     f'{t.body.diameter * 1e3:g} mm, l = {t.body.length * 1e3:g} mm')
    for kind, s in config.sensors.items():
        where = f' at [{_vec(s.position, 1e3, "{:.1f}")}] mm' if s.position is not None else ''
        lines.append(f'sensor {kind}: frame {s.frame_id!r}{where}, rpy '
                     f'[{_vec(s.rotation_rpy, 1.0, "{:g}")}] rad')
    s_matrix = config.configuration_matrix()
    sv = np.linalg.svd(s_matrix, compute_uv=False)
    rank = int(np.linalg.matrix_rank(s_matrix))
    lines += ['', f'configuration matrix [S]: 6 x {s_matrix.shape[1]}, rank {rank} '
              f'({"restrains all 6 DOF" if rank == 6 else "DOES NOT RESTRAIN"}), '
              f'singular values {sv.min():.3g} .. {sv.max():.3g}']
    return '\n'.join(lines)


def static_solution(model) -> list[str]:
    """Contact forces, deformations and stiffnesses of the static solution (eq. 3.19) and
    the natural frequencies of a :class:`FixtureModel`."""
    st = model.static
    lines = [
        f'static solution (eq. 3.19): residual {st.residual:.2e} N '
        f'({st.relative_residual:.1e} of {st.applied_load:.0f} N applied), '
        f'{st.iterations} iterations, complementary energy '
        f'{st.complementary_energy * 1e3:.3f} mJ; variant {st.variant}',
        '  clamp forces [N]: ' + ', '.join(
            f'{e.name} {f:.1f}' for e, f in zip(model.config.clamps, model.clamp_forces,
                                                strict=True)) + f'; mu_s = {model.friction:g}',
        '  contact frame: z = inward normal; deformations from eq. 3.10, stiffness eq. 3.27',
        f'  {"name":<6} {"P [N]":>9} {"Qx [N]":>9} {"Qy [N]":>9} {"|Q|/muP":>8} '
        f'{"dx [um]":>8} {"dy [um]":>8} {"dz [um]":>8} {"kx":>7} {"ky":>7} {"kz [N/um]":>9}'
        f' {"pm/Sy":>6} {"p0/Sy":>6}']
    mean, peak = model.mean_pressure_ratio, model.peak_pressure_ratio
    for e, p, q, d, k, fu, pm, p0 in zip(model.config.elements, st.normal_force,
                                         st.tangential_force, st.contact_deformation,
                                         model.local_stiffness, st.friction_utilisation,
                                         mean, peak, strict=True):
        lines.append(f'  {e.name:<6} {p:9.1f} {q[0]:9.1f} {q[1]:9.1f} {fu:8.3f} '
                     f'{d[0] * 1e6:8.2f} {d[1] * 1e6:8.2f} {d[2] * 1e6:8.2f} '
                     f'{k[0] / 1e6:7.1f} {k[1] / 1e6:7.1f} {k[2] / 1e6:9.1f} {pm:6.2f} '
                     f'{p0:6.2f}')
    lines.append('  pm, p0: mean P/(pi a^2) and peak 1.5 P/(pi a^2) Hertz pressure over S_y; '
                 'eq. 3.18 ' + ('enforced (pm <= 1)' if model.yield_limit else
                                'not enforced (model.yield_limit: false, the default)'))
    if np.any(np.isfinite(mean)):
        worst = int(np.nanargmax(mean))
        if mean[worst] > 3.0:
            lines.append(f'  WARNING: {model.names[worst]}: pm = {mean[worst]:.2f} S_y > 3: '
                         f'fully plastic indentation, outside the Hertz contact model')
        elif mean[worst] > 1.1:
            lines.append(f'  warning: {model.names[worst]}: pm = {mean[worst]:.2f} S_y > 1.1: '
                         f'above first yield (Hertz is approximate there)')
    freqs = ', '.join(f'{f:.1f}' for f in model.natural_frequencies)
    lines.append(f'natural frequencies [Hz]: {freqs}')
    return lines


def operation_margins(model, condition, point: np.ndarray, result,
                      revolutions: float, steady_state: bool = False) -> list[str]:
    """The simulated operation and each contact's lift-off and slip values (eq. 3.1,
    thesis Fig. 3.14) with the verdict."""
    m = result.margins
    rpm = condition.spindle_speed * 60 / (2 * math.pi)
    lines = ['', f'operation: {rpm:.0f} rpm ({condition.tooth_passing_frequency:.2f} Hz '
             f'tooth passing), f_t {condition.feed_per_tooth * 1e3:.4g} mm, a_e '
             f'{condition.radial_depth * 1e3:g} mm, a_p {condition.axial_depth * 1e3:g} mm, '
             f'{condition.milling_mode} milling, M = [{_vec(point, 1e3, "{:.1f}")}] mm',
             f'  {revolutions:g} revolutions '
             f'{"in the periodic steady state" if steady_state else "from rest"} '
             f'({result.time[-1] * 1e3:.1f} ms), '
             f'peak force [N] {_vec(np.abs(result.force).max(axis=0), 1.0, "{:.0f}")}',
             f'stability (eq. 3.1, {model.criterion} form, {model.static_variant} static '
             f'model; > 0 is unstable; Fig. 3.14):',
             f'  {"#":>2} {"name":<6} {"lift-off [um]":>14} {"slip [N]":>10}  status']
    for i, (name, lv, sv, stt) in enumerate(zip(model.names, m.liftoff, m.slip, m.status,
                                                strict=True)):
        lines.append(f'  {i + 1:>2} {name:<6} {lv * 1e6:14.2f} {sv:10.1f}  '
                     f'{STATUS_NAMES[int(stt)].upper() if stt else "stick"}')
    lines.append(f'  {"STABLE" if m.stable else "UNSTABLE"}: worst lift-off '
                 f'{m.liftoff.max() * 1e6:.2f} um, worst slip {m.slip.max():.1f} N')
    return lines


def harmonic_amplitudes(config: FixtureConfig, model, flutes: int, rpm: np.ndarray,
                        amp: np.ndarray) -> list[str]:
    """Steady-state amplitude per DOF [um, urad] versus spindle speed (thesis Fig. 3.10),
    about 25 rows, and the speed of the largest translation."""
    lines = [f'fixture: {config.name}; natural frequencies [Hz]: '
             + ', '.join(f'{f:.1f}' for f in model.natural_frequencies),
             f'steady-state vibration amplitude (peak, mean force removed) vs spindle speed; '
             f'{flutes} flutes',
             f'  {"rpm":>7} {"tooth Hz":>9} ' + ' '.join(f'{n + " [um]":>10}' for n in
                                                       DOF_NAMES[:3])
             + ' ' + ' '.join(f'{n + " [urad]":>11}' for n in DOF_NAMES[3:])]
    every = max(1, len(rpm) // 25)
    for j in range(0, len(rpm), every):
        lines.append(f'  {rpm[j]:7.0f} {rpm[j] / 60 * flutes:9.1f} '
                     + ' '.join(f'{a * 1e6:10.3f}' for a in amp[j, :3]) + ' '
                     + ' '.join(f'{a * 1e6:11.3f}' for a in amp[j, 3:]))
    peak = int(np.argmax(np.linalg.norm(amp[:, :3], axis=1)))
    lines.append(f'largest translation amplitude at {rpm[peak]:.0f} rpm')
    return lines


def mass_schedule(config: FixtureConfig, path, schedule, shown: list[int],
                  cached: bool) -> list[str]:
    """Mass, removed fraction, CG and principal inertia of the passes ``shown``."""
    rows = schedule.pass_rows()
    lines = [f'{config.name}: {path.operation_id}, {len(schedule)} increments '
             f'({"from cache" if cached else "computed"}); initial mass '
             f'{schedule.mass[0]:.3f} kg',
             f'  {"pass":>5} {"t [s]":>9} {"mass [kg]":>10} {"removed":>8} '
             f'{"CG x,y,z [mm]":>26} {"Ixx,Iyy,Izz [kg m^2]":>27}']
    for p in shown:
        i = rows[p]
        cg = schedule.center_of_mass[i] * 1e3
        ii = np.diag(schedule.inertia[i])
        lines.append(f'  {p:>5} {schedule.time[i]:9.2f} {schedule.mass[i]:10.3f} '
                     f'{schedule.removed_fraction[i] * 100:7.2f}% '
                     f'{cg[0]:8.2f} {cg[1]:8.2f} {cg[2]:8.2f} '
                     f'{ii[0]:9.4f} {ii[1]:8.4f} {ii[2]:8.4f}')
    lines.append(f'removed {schedule.removed_fraction[-1] * 100:.2f} % of the volume '
                 f'({(schedule.volume[0] - schedule.volume[-1]) * 1e6:.1f} cm^3)')
    lines += [f'warning: {w}' for w in schedule.warnings]
    return lines


def compliance_head(config: FixtureConfig, options) -> list[str]:
    """The first line of the compliance table (thesis Section 5.4)."""
    return [f'fixture: {config.name}; workpiece compliance by FE (thesis Section 5.4; '
            f'gmsh + scikit-fem, {"linear" if options.order == 1 else "quadratic"} tets, '
            f'patch radius {options.patch_radius * 1e3:g} mm)']


def compliance_level(row: int, frac: float, res, names: list[str], k: np.ndarray,
                     contact: np.ndarray, rigid: np.ndarray, flexible: np.ndarray) -> list[str]:
    """One level: k_w per contact and direction [N/um] next to the contact stiffness k_z,
    and the natural frequencies [Hz] of the rigid part and with k_w (MRE5)."""
    lines = ['', f'level at row {row} ({frac:.1%} removed): {res.nodes} nodes, '
             f'{res.elements} tetrahedra, residual {res.residual:.1e}',
             f'  {"contact":<8}{"k_xw":>9}{"k_yw":>9}{"k_zw":>9}  [N/um]  '
             f'{"k_z contact":>12}']
    for name, kk, kc in zip(names, k, contact, strict=True):
        lines.append(f'  {name:<8}' + ''.join(f'{v / 1e6:9.0f}' for v in kk)
                     + f'  {"":6}  {kc[2] / 1e6:12.0f}')
    lines.append('  natural frequencies [Hz] rigid part: '
                 + ', '.join(f'{f:.1f}' for f in rigid))
    lines.append('                       with k_w (MRE5): '
                 + ', '.join(f'{f:.1f}' for f in flexible))
    return lines


def mre_levels(config: FixtureConfig, table) -> list[str]:
    """RMS acceleration of the truth and of MRE0..MRE5 per level and axis, with the
    differences [%] (form of thesis Table 5.5) and their means (Fig. 5.7)."""
    err = table.error * 100
    lines = [f'fixture: {config.name}; RMS acceleration at the accelerometer, truth '
             f'simulation vs MRE0..MRE5 (form of thesis Table 5.5) [m/s^2], Diff [%]',
             f'  {"removed":>8} {"axis":>4} {"truth":>7} '
             + ' '.join(f'{"MRE" + str(k):>7} {"Diff":>6}' for k in range(6))]
    for i, frac in enumerate(table.removed_fraction):
        for j, axis in enumerate('xyz'):
            lines.append(f'  {frac:8.2%} {"a_" + axis:>4} {table.measured_rms[i, j]:7.2f} '
                         + ' '.join(f'{table.predicted_rms[i, k, j]:7.2f} {err[i, k, j]:6.1f}'
                                    for k in range(6)))
    lines.append('  mean |Diff| [%] per level (Fig. 5.7): '
                 + ', '.join(f'MRE{k} {v:.2f}' for k, v in
                             enumerate(table.mean_abs_error.mean(axis=0) * 100)))
    return lines


def mre_bag(bag, measured: np.ndarray, predicted: np.ndarray, err: np.ndarray) -> list[str]:
    """Table 5.5 on a recorded bag: measured RMS acceleration against the node suite at
    MRE0..MRE5 [m/s^2] and the differences [%]."""
    lines = [f'{bag}: RMS acceleration at the accelerometer over the bag, measured vs '
             f'the node suite at MRE0..MRE5 (form of thesis Table 5.5) [m/s^2], Diff [%]',
             f'  {"axis":>4} {"meas.":>7} ' + ' '.join(f'{"MRE" + str(k):>7} {"Diff":>6}'
                                                     for k in range(6))]
    for j, axis in enumerate('xyz'):
        lines.append(f'  {"a_" + axis:>4} {measured[j]:7.2f} '
                     + ' '.join(f'{predicted[k, j]:7.2f} {err[k, j]:6.1f}' for k in range(6)))
    lines.append('  mean |Diff| [%]: ' + ', '.join(f'MRE{k} {v:.2f}' for k, v in
                                                  enumerate(np.abs(err).mean(axis=1))))
    return lines


def clamp_plans(config: FixtureConfig, condition, lower: np.ndarray, upper: np.ndarray,
                liftoff_margin: float, slip_margin: float, mu_factor: float,
                passes: str, plans: list[dict]) -> list[str]:
    """One line per pass and method: clamp forces, |F|, verdict, limiting contact, f1 and
    cost; for the thesis Ch. 7 fixture also the thesis' forces (Section 7.4.3)."""
    lines = [f'{config.name}: minimum clamp forces (eq. 7.1), bounds '
             f'{lower.tolist()} - {upper.tolist()} N, margins {liftoff_margin * 1e6:g} um'
             f' / {slip_margin:g} N, mu x {mu_factor:g}, '
             f'{condition.spindle_speed * 30 / math.pi:.0f} rpm, '
             f'{condition.tooth_passing_frequency:.2f} Hz tooth passing']
    for row in plans:
        forces = ', '.join(f'{k} {v:7.1f}' for k, v in row['forces_N'].items())
        status = 'stable' if row['feasible'] else 'INFEASIBLE'
        lines.append(f'  {row["pass"]:<9} {row["method"]:<8} {forces}  |F| '
                     f'{row["objective_N"]:8.1f} N  {status}; worst lift-off '
                     f'{row["liftoff_m"] * 1e6:7.2f} um, slip {row["slip_N"]:8.1f} N '
                     f'({row["limiting_kind"]} at {row["limiting"]}); f1 '
                     f'{row["lowest_frequency_Hz"]:.1f} Hz; {row["evaluations"]} evaluations, '
                     f'{row["seconds"]:.2f} s')
        if row['part']:
            lines.append(f'            {row["part"]}')
        if row['note']:
            lines.append(f'            {row["note"]}')
        if config.name == 'deng2006-ch7' and row['pass'] in ('first', 'pass 1') \
                or (config.name == 'deng2006-ch7' and row['pass'].startswith('pass')
                    and 'last' in passes):
            key = 'first' if row['pass_index'] == 1 else 'last'
            forces, f1 = THESIS_CH7[key]
            lines.append(f'            thesis Section 7.4.3 ({key} pass): {forces} N, |F| '
                         f'{np.linalg.norm(forces):.1f} N, f1 {f1} Hz')
    return lines


def format_truth_study(result, per_case: bool | None = None) -> list[str]:
    """A truth study (evaluate: truth): per (static variant, criterion) the confusion
    matrix of lift-off, macro-slip and either (truth event vs predicted > 0), the
    detection lag (predicted first crossing - truth first event [ms], percentiles) and the
    margins that miss no truth instability; per case rows when there are at most 40
    cases (``per_case`` forces either)."""
    from fixture_nodes.model import studies as study
    spec = result.spec
    tr = spec.truth
    lines = [f'study: {spec.name} ({spec.design}, {len(spec.cases)} cases'
             + (f', seed {spec.seed}' if spec.seed is not None else '') + ')',
             '  the criteria (3.1) against the nonlinear truth model: '
             f'{spec.operation.revolutions:g} revolutions from rest at '
             f'{tr.sample_rate / 1e3:g} kHz, zeta {tr.damping_ratio:g} '
             f'(both), {tr.clamp_model} clamps, truth slip = {tr.slip_threshold * 1e6:g} um of '
             'anchor travel']
    if per_case if per_case is not None else len(result.results) <= 40:
        labels = [study.factor(f).label for f in spec.factors]
        lines.append('  ' + '  '.join(f'{lb:>12}' for lb in labels)
                     + '  static        truth (first, ms)           ' + '  '.join(
                         f'{c:>13}' for c in tr.criteria) + '   [lift-off um / slip N]')
        for r in result.results:
            levels = '  '.join(f'{study.format_level(f, r.case.get(f)):>12}'
                               for f in spec.factors)
            for s, ch in r.checks.items():
                if ch.error:
                    lines.append(f'  {levels}  {s:<12}  static model failed: {ch.error}')
                    continue
                events = ', '.join(
                    f'{k} {ch.truth_time(k) * 1e3:.2f} {getattr(ch, f"truth_{k}_contact")}'
                    for k in ('liftoff', 'slip') if ch.truth(k)) or 'stable'
                preds = '  '.join(f'{p.liftoff * 1e6:6.1f}/{p.slip:6.0f}'
                                  for p in ch.predictions.values())
                lines.append(f'  {levels}  {s:<12}  {events:<26}  {preds}')
                levels = ' ' * len(levels)
    failed = {s: sum(1 for r in result.results if s in r.checks and r.checks[s].error)
              for s in tr.static}
    lines += ['', '  confusion (truth event vs predicted > 0): TP FN FP TN; lag = predicted - '
              'truth first event [ms] (p10/p50/p90 of the true positives); margin: the '
              'smallest that misses no truth event of its kind; verdict: the pair that misses '
              'no unstable case with the fewest false alarms']
    for layouts, title in [(None, 'all layouts')] + [([k], f'layout {k}')
                                                     for k in result.layout_levels()]:
        summaries = study.summarize(result.results, layouts)
        if not summaries:
            continue
        lines.append(f'  {title}:')
        lines.append(f'    {"static":<12} {"criterion":<9} {"cases":>5}  '
                     + '  '.join(f'{k:<24}' for k in study.KINDS)
                     + f'  {"margin lift-off / slip":>24}  false alarms at margin')
        for v in summaries:
            cells = []
            for k in study.KINDS:
                c = v.confusion[k]
                lag = v.lag[k]
                lag_text = ('/'.join(f'{lag[str(q)] * 1e3:.1f}' for q in (10, 50, 90))
                            if lag else '-')
                cells.append(f'{c.tp:3d} {c.fn:3d} {c.fp:3d} {c.tn:3d} {lag_text:<8}')
            fa = v.false_alarms_at_margin
            lines.append(f'    {v.static:<12} {v.criterion:<9} {v.cases:>5}  '
                         + '  '.join(f'{c:<24}' for c in cells)
                         + f'  {v.margin["liftoff"] * 1e6:9.2f} um {v.margin["slip"]:8.1f} N'
                         + (f'  {fa["any"]} of {fa["stable_cases"]}' if fa else '')
                         + (f'; verdict {v.verdict_margin["liftoff"] * 1e6:.2f} um / '
                            f'{v.verdict_margin["slip"]:.1f} N: '
                            f'{v.verdict_margin["false_alarms"]}' if v.verdict_margin else ''))
    bad = ', '.join(f'{s} {n}' for s, n in failed.items() if n)
    if bad:
        lines.append(f'  static model failed (clamps cannot hold the part), cases left out: '
                     f'{bad}')
    return lines


def format_study(result) -> list[str]:
    """The table of thesis Table 6.5 / 6.6: case, factor levels, degree of (in)stability
    (worst lift-off [um] and macro-slip [N] over contacts and operation), limiting
    contacts; unstable cases marked with *."""
    from fixture_nodes.model import studies as study
    spec = result.spec
    op = spec.operation
    where = ('config machining point, uncut part' if op.path == 'point' else
             f'slot x {op.slot_x * 1e3:g} mm, width '
             f'{(op.slot_width or 0) * 1e3:g} mm, depth {(op.slot_depth or 0) * 1e3:g} mm, '
             f'passes {op.passes}, {len(op.positions)} points per pass')
    lines = [f'study: {spec.name} ({spec.design}, {len(spec.cases)} cases)',
             f'  operation: {where}; {op.revolutions:g} revolutions from rest per point',
             '  degree of (in)stability = worst value over contacts and operation (eq. 3.1; '
             '> 0 unstable)']
    labels = [study.factor(f).label for f in spec.factors]
    widths = [max(len(lb), 7) for lb in labels]
    head = '  '.join(f'{lb:>{w}}' for lb, w in zip(labels, widths, strict=True))
    lines.append(f'   {"case":>4}  {head}  {"lift-off [um]":>13} {"at":<4} '
                 f'{"macro-slip [N]":>14} {"at":<4} {"pass":>4}  unstable contacts')
    for i, r in enumerate(result.results):
        levels = '  '.join(f'{study.format_level(f, r.case.get(f)):>{w}}'
                           for f, w in zip(spec.factors, widths, strict=True))
        mark = ' ' if r.stable else '*'
        if r.error:
            lines.append(f' {mark} {i + 1:>4}  {levels}  static model failed: {r.error}')
            continue
        worst_pass = int(r.slip_pass[int(np.argmax(r.slip))])
        lines.append(f' {mark} {i + 1:>4}  {levels}  {r.worst_liftoff * 1e6:13.2f} '
                     f'{r.liftoff_contact:<4} {r.worst_slip:14.2f} {r.slip_contact:<4} '
                     f'{worst_pass:>4}  {", ".join(r.unstable_contacts) or "-"}')
    n_bad = sum(not r.stable for r in result.results)
    lines.append(f'  * unstable: {n_bad} of {len(result.results)} cases')
    return lines
