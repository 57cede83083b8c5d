"""``fixture-cell``: the command line of the fixture cell suite.

Every subcommand calls the model library (:mod:`fixture_nodes.model`); none of them
needs a running ROS graph unless it says so.
"""

import argparse
import dataclasses
import json
import math
import sys

import numpy as np

from fixture_nodes import __version__
from fixture_nodes.model.config import ConfigError, FixtureConfig, load_config
from fixture_nodes.model.machining.milling import MillingCondition, PRESETS
from fixture_nodes.model.mechanics.stability import LIFTOFF, SLIP
from fixture_nodes.model.mechanics.statics import StaticModelError
from fixture_nodes.model.mechanics.system import (
    FixtureModel,
    harmonic_sweep,
    MassState,
    simulate_operation,
)
from fixture_nodes.plotting import margins_stem, pyplot, save

ANALYZE_SCHEMA = 'fixture-cell/analyze/1'
HARMONIC_SCHEMA = 'fixture-cell/harmonic/1'
STATUS_NAMES = {0: 'stick', SLIP: 'slip', LIFTOFF: 'liftoff'}
DOF_NAMES = ['dx', 'dy', 'dz', 'rx', 'ry', 'rz']


class UsageError(ValueError):
    """A command-line value that cannot be used; exit 2 with the reason."""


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


def cmd_show(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    print(format_fixture(config))
    return 0


def _floats(text: str, count: int | None, what: str) -> np.ndarray:
    try:
        values = np.array([float(v) for v in text.split(',')])
    except ValueError:
        raise UsageError(f'{what}: expected comma-separated numbers, got {text!r}') from None
    if count is not None and values.size != count:
        raise UsageError(f'{what}: expected {count} values, got {values.size}')
    if not np.all(np.isfinite(values)):
        raise UsageError(f'{what}: values must be finite')
    return values


def _model(args: argparse.Namespace, config: FixtureConfig) -> FixtureModel:
    clamps = None
    if args.clamp_forces:
        clamps = _floats(args.clamp_forces, len(config.clamps), '--clamp-forces')
    return FixtureModel(config, clamp_forces=clamps, friction=args.mu,
                        criterion=args.criterion, damping_ratio=args.damping_ratio,
                        yield_limit=False if args.no_yield_limit else None)


def _condition(args: argparse.Namespace, config: FixtureConfig) -> MillingCondition | None:
    op = config.operation
    if op is None and args.rpm is None:
        return None
    if op is None:
        raise UsageError('the config has no operation section; give one in the config')
    overrides = dict(
        spindle_speed=args.rpm * 2 * math.pi / 60 if args.rpm else None,
        feed_per_tooth=args.feed_per_tooth, radial_depth=args.radial_depth,
        axial_depth=args.axial_depth, milling_mode=args.mode,
        feed_direction=_floats(args.feed_direction, 3, '--feed-direction')
        if args.feed_direction else None,
        coefficients=PRESETS[args.preset] if args.preset else None)
    try:
        return MillingCondition.from_operation(op, **overrides)
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def _machining_point(args: argparse.Namespace, config: FixtureConfig) -> np.ndarray:
    if args.machining_point:
        return _floats(args.machining_point, 3, '--machining-point')
    if config.operation is not None and config.operation.machining_point is not None:
        return config.operation.machining_point
    raise UsageError('no machining point: give --machining-point X,Y,Z [m] or '
                     'operation.machining_point in the config')


def _static_json(model: FixtureModel) -> dict:
    st = model.static
    contacts = []
    for e, p, q, d, k, fu, yu in zip(model.config.elements, st.normal_force,
                                     st.tangential_force, st.contact_deformation,
                                     model.local_stiffness, st.friction_utilisation,
                                     st.yield_utilisation, strict=True):
        contacts.append({
            'name': e.name, 'role': e.role, 'normal_force_N': float(p),
            'tangential_force_N': q.tolist(), 'deformation_m': d.tolist(),
            'stiffness_N_per_m': k.tolist(), 'friction_utilisation': float(fu),
            'yield_utilisation': float(yu)})
    return {'residual_N': st.residual, 'relative_residual': st.relative_residual,
            'applied_load_N': st.applied_load, 'iterations': st.iterations,
            'complementary_energy_J': st.complementary_energy, 'contacts': contacts}


def _format_static(model: FixtureModel) -> list[str]:
    st = model.static
    lines = [
        f'static solution (eq. 3.19): residual {st.residual:.2e} N '
        f'({st.relative_residual:.1e} of {st.applied_load:.0f} N applied), '
        f'{st.iterations} iterations, complementary energy '
        f'{st.complementary_energy * 1e3:.3f} mJ',
        '  clamp forces [N]: ' + ', '.join(
            f'{e.name} {f:.1f}' for e, f in zip(model.config.clamps, model.clamp_forces,
                                                strict=True)) + f'; mu_s = {model.friction:g}',
        '  contact frame: z = inward normal; deformations from eq. 3.10, stiffness eq. 3.27',
        f'  {"name":<6} {"P [N]":>9} {"Qx [N]":>9} {"Qy [N]":>9} {"|Q|/muP":>8} '
        f'{"dx [um]":>8} {"dy [um]":>8} {"dz [um]":>8} {"kx":>7} {"ky":>7} {"kz [N/um]":>9}'
        f' {"p/S_y":>6}']
    for e, p, q, d, k, fu, yu in zip(model.config.elements, st.normal_force,
                                     st.tangential_force, st.contact_deformation,
                                     model.local_stiffness, st.friction_utilisation,
                                     st.yield_utilisation, strict=True):
        lines.append(f'  {e.name:<6} {p:9.1f} {q[0]:9.1f} {q[1]:9.1f} {fu:8.3f} '
                     f'{d[0] * 1e6:8.2f} {d[1] * 1e6:8.2f} {d[2] * 1e6:8.2f} '
                     f'{k[0] / 1e6:7.1f} {k[1] / 1e6:7.1f} {k[2] / 1e6:9.1f} {yu:6.2f}')
    if not model.yield_limit:
        worst = int(np.argmax(st.yield_utilisation))
        lines.append(f'  note: yield limit (eq. 3.18) not enforced (model.yield_limit: false); '
                     f'worst mean contact pressure P/(pi a^2) = '
                     f'{st.yield_utilisation[worst]:.2f} S_y at {model.names[worst]}')
    freqs = ', '.join(f'{f:.1f}' for f in model.natural_frequencies)
    lines.append(f'natural frequencies [Hz]: {freqs}')
    return lines


def cmd_analyze(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    model = _model(args, config)
    condition = None if args.static_only else _condition(args, config)
    out: dict = {'schema': ANALYZE_SCHEMA, 'config': config.name,
                 'clamp_forces_N': dict(zip([e.name for e in config.clamps],
                                            model.clamp_forces.tolist(), strict=True)),
                 'friction': model.friction, 'criterion': model.criterion,
                 'damping_ratio': model.damping_ratio, 'yield_limit': model.yield_limit,
                 'static': _static_json(model),
                 'natural_frequencies_Hz': model.natural_frequencies.tolist()}
    lines = [f'fixture: {config.name}', *_format_static(model)]
    if condition is not None:
        point = _machining_point(args, config)
        result = simulate_operation(model, condition, point, revolutions=args.revolutions)
        m = result.margins
        out['operation'] = {
            'spindle_speed_rad_s': condition.spindle_speed,
            'tooth_passing_frequency_Hz': condition.tooth_passing_frequency,
            'feed_per_tooth_m': condition.feed_per_tooth,
            'radial_depth_m': condition.radial_depth, 'axial_depth_m': condition.axial_depth,
            'milling_mode': condition.milling_mode,
            'feed_direction': list(map(float, condition.feed_direction)),
            'machining_point_m': list(map(float, point)),
            'coefficients': condition.coefficients.source,
            'duration_s': float(result.time[-1]), 'samples': int(result.time.size),
            'peak_force_N': np.abs(result.force).max(axis=0).tolist()}
        out['margins'] = {'stable': m.stable, 'contacts': [
            {'name': name, 'liftoff_m': float(lv), 'slip_N': float(sv),
             'status': STATUS_NAMES[int(stt)], 'liftoff_time_s': float(result.time[li]),
             'slip_time_s': float(result.time[si])}
            for name, lv, sv, stt, li, si in zip(model.names, m.liftoff, m.slip, m.status,
                                                 m.liftoff_index, m.slip_index, strict=True)]}
        rpm = condition.spindle_speed * 60 / (2 * math.pi)
        lines += ['', f'operation: {rpm:.0f} rpm ({condition.tooth_passing_frequency:.2f} Hz '
                  f'tooth passing), f_t {condition.feed_per_tooth * 1e3:.4g} mm, a_e '
                  f'{condition.radial_depth * 1e3:g} mm, a_p {condition.axial_depth * 1e3:g} mm, '
                  f'{condition.milling_mode} milling, M = [{_vec(point, 1e3, "{:.1f}")}] mm',
                  f'  {args.revolutions:g} revolutions from rest '
                  f'({result.time[-1] * 1e3:.1f} ms), '
                  f'peak force [N] {_vec(np.abs(result.force).max(axis=0), 1.0, "{:.0f}")}',
                  f'stability (eq. 3.1, {model.criterion} form; > 0 is unstable; Fig. 3.14):',
                  f'  {"#":>2} {"name":<6} {"lift-off [um]":>14} {"slip [N]":>10}  status']
        for i, (name, lv, sv, stt) in enumerate(zip(model.names, m.liftoff, m.slip, m.status,
                                                    strict=True)):
            lines.append(f'  {i + 1:>2} {name:<6} {lv * 1e6:14.2f} {sv:10.1f}  '
                         f'{STATUS_NAMES[int(stt)].upper() if stt else "stick"}')
        lines.append(f'  {"STABLE" if m.stable else "UNSTABLE"}: worst lift-off '
                     f'{m.liftoff.max() * 1e6:.2f} um, worst slip {m.slip.max():.1f} N')
        if args.plot:
            margins_stem(args.plot, model.names, m.liftoff, m.slip,
                         f'{config.name}: fixturing dynamic stability (> 0 unstable)')
            lines.append(f'wrote {args.plot}')
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print('\n'.join(lines))
    return 0


def cmd_harmonic(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    model = _model(args, config)
    condition = _condition(args, config)
    if condition is None:
        raise UsageError('harmonic analysis needs an operation (config operation section)')
    point = _machining_point(args, config)
    lo, hi, step = _floats(args.rpm_range, 3, '--rpm-range')
    if not 0 < lo < hi or step <= 0:
        raise UsageError('--rpm-range: expected 0 < start < stop and step > 0')
    rpm = np.arange(lo, hi + step / 2, step)
    amp = harmonic_sweep(model, condition, point, rpm * 2 * math.pi / 60)
    if args.json:
        print(json.dumps({'schema': HARMONIC_SCHEMA, 'config': config.name,
                          'natural_frequencies_Hz': model.natural_frequencies.tolist(),
                          'flutes': condition.tool.flutes, 'rpm': rpm.tolist(),
                          'amplitude': {n: amp[:, j].tolist() for j, n in enumerate(DOF_NAMES)},
                          'units': {'dx': 'm', 'dy': 'm', 'dz': 'm', 'rx': 'rad', 'ry': 'rad',
                                    'rz': 'rad'}}, indent=2))
    else:
        print(f'fixture: {config.name}; natural frequencies [Hz]: '
              + ', '.join(f'{f:.1f}' for f in model.natural_frequencies))
        print(f'steady-state vibration amplitude (peak, mean force removed) vs spindle speed; '
              f'{condition.tool.flutes} flutes')
        print(f'  {"rpm":>7} {"tooth Hz":>9} ' + ' '.join(f'{n + " [um]":>10}' for n in
                                                          DOF_NAMES[:3])
              + ' ' + ' '.join(f'{n + " [urad]":>11}' for n in DOF_NAMES[3:]))
        every = max(1, len(rpm) // 25)
        for j in range(0, len(rpm), every):
            print(f'  {rpm[j]:7.0f} {rpm[j] / 60 * condition.tool.flutes:9.1f} '
                  + ' '.join(f'{a * 1e6:10.3f}' for a in amp[j, :3]) + ' '
                  + ' '.join(f'{a * 1e6:11.3f}' for a in amp[j, 3:]))
        peak = int(np.argmax(np.linalg.norm(amp[:, :3], axis=1)))
        print(f'largest translation amplitude at {rpm[peak]:.0f} rpm')
    if args.plot:
        plt = pyplot()
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        for j, n in enumerate(DOF_NAMES[:3]):
            ax1.semilogy(rpm, amp[:, j] * 1e6, label=n)
        for j, n in enumerate(DOF_NAMES[3:]):
            ax2.semilogy(rpm, amp[:, j + 3] * 1e6, label=n)
        ax1.set_ylabel('translation [µm]')
        ax2.set_ylabel('rotation [µrad]')
        ax2.set_xlabel('spindle speed [rpm]')
        ax1.legend()
        ax2.legend()
        fig.suptitle(f'{config.name}: vibration amplitude vs spindle speed (Fig. 3.10)')
        save(fig, args.plot)
        if not args.json:
            print(f'wrote {args.plot}')
    return 0


def cmd_toolpath(args: argparse.Namespace) -> int:
    from fixture_nodes.model.machining import toolpath as tp
    config = load_config(args.config)
    try:
        if args.kind == 'step':
            path = tp.step_milling(config, args.width, args.depth, args.stepover,
                                   args.level_depth, args.feed_rate, args.direction)
        elif args.kind == 'slot':
            path = tp.slot_milling(config, args.x, args.depth, args.level_depth,
                                   args.feed_rate)
        else:
            path = tp.pocketing(config, _floats(args.center, 2, '--center'),
                                _floats(args.size, 2, '--size'), args.depth, args.level_depth,
                                args.stepover, args.feed_rate)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    path.save(args.out)
    cut = np.linalg.norm(np.diff(path.points, axis=0), axis=1)[path.cutting[1:]].sum()
    print(f'wrote {args.out}: {path.operation_id}, {len(path.x)} waypoints, '
          f'{int(path.pass_index.max())} passes, {cut:.3f} m cutting at '
          f'{path.feed_rate * 1e3:.1f} mm/s, {path.time_from_start[-1]:.1f} s')
    return 0


def _fe_options(args: argparse.Namespace):
    from fixture_nodes.model.compliance import ComplianceError, FEOptions
    try:
        return FEOptions(mesh_size=args.mesh_size, patch_radius=args.patch_radius,
                         order=args.order)
    except ComplianceError as exc:
        raise UsageError(str(exc)) from None


def _load_path(text: str):
    from fixture_nodes.model.machining.toolpath import ToolPath
    try:
        return ToolPath.load(text)
    except (OSError, ValueError) as exc:
        raise UsageError(f'{text}: {exc}') from None


def cmd_compliance(args: argparse.Namespace) -> int:
    from fixture_nodes.model import compliance as fe
    from fixture_nodes.model.machining import geometry as geo
    from fixture_nodes.model.machining.solids import GeometryError
    config = load_config(args.config)
    options = _fe_options(args)
    try:
        if args.path:
            path = _load_path(args.path)
            schedule, _ = geo.cached_schedule(config, path)
            rows = fe.level_rows(schedule, args.every_passes, args.removed_fraction_step)
            levels = fe.compliance_schedule(config, path, schedule, rows, options)
        else:
            schedule, levels = None, fe.initial_compliance(config, options)
    except (fe.ComplianceError, GeometryError) as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 1
    names = [e.name for e in config.elements]
    out = {'schema': 'fixture-cell/compliance/1', 'config': config.name,
           'options': dataclasses.asdict(options), 'levels': []}
    lines = [f'fixture: {config.name}; workpiece compliance by FE (thesis Section 5.4; '
             f'gmsh + scikit-fem, {"linear" if options.order == 1 else "quadratic"} tets, '
             f'patch radius {options.patch_radius * 1e3:g} mm)']
    for row, frac, k, res in zip(levels.rows, levels.removed_fraction, levels.stiffness,
                                 levels.results, strict=True):
        state = MassState.from_schedule(schedule, row) if schedule is not None else None
        rigid = FixtureModel(config, mass_state=state)
        flexible = FixtureModel(config, mass_state=state, workpiece_stiffness=k)
        out['levels'].append({
            'row': int(row), 'removed_fraction': float(frac), 'nodes': res.nodes,
            'elements': res.elements, 'k_w_N_per_m': dict(zip(names, k.tolist(), strict=True)),
            'natural_frequencies_rigid_Hz': rigid.natural_frequencies.tolist(),
            'natural_frequencies_fe_Hz': flexible.natural_frequencies.tolist()})
        lines += ['', f'level at row {row} ({frac:.1%} removed): {res.nodes} nodes, '
                  f'{res.elements} tetrahedra, residual {res.residual:.1e}',
                  f'  {"contact":<8}{"k_xw":>9}{"k_yw":>9}{"k_zw":>9}  [N/um]  '
                  f'{"k_z contact":>12}']
        contact = rigid.law.contact_stiffness(rigid.static.normal_force)
        for name, kk, kc in zip(names, k, contact, strict=True):
            lines.append(f'  {name:<8}' + ''.join(f'{v / 1e6:9.0f}' for v in kk)
                         + f'  {"":6}  {kc[2] / 1e6:12.0f}')
        lines.append('  natural frequencies [Hz] rigid part: '
                     + ', '.join(f'{f:.1f}' for f in rigid.natural_frequencies))
        lines.append('                       with k_w (MRE5): '
                     + ', '.join(f'{f:.1f}' for f in flexible.natural_frequencies))
    print(json.dumps(out, indent=2) if args.json else '\n'.join(lines))
    return 0


def _mre_on_bag(args: argparse.Namespace) -> int:
    """Table 5.5 on recorded data: the bag replayed through the nodes at every level."""
    from fixture_nodes.cell.replay import replay
    rows = []
    for level in range(6):
        try:
            r = replay(args.bag, args.config, mre_level=level)
        except (OSError, ValueError) as exc:
            print(f'fixture-cell: error: {exc}', file=sys.stderr)
            return 1
        if r.rms_measured is None:
            print(f'fixture-cell: error: {args.bag}: no measured and predicted '
                  f'accelerometer batches to compare', file=sys.stderr)
            return 1
        rows.append(r)
    measured = rows[0].rms_measured
    predicted = np.array([r.rms_predicted for r in rows])
    err = (predicted / measured - 1.0) * 100
    if args.json:
        print(json.dumps({'schema': 'fixture-cell/mre-bag/1', 'bag': str(args.bag),
                          'measured_rms_m_s2': measured.tolist(),
                          'predicted_rms_m_s2': predicted.tolist(),
                          'error_percent': err.tolist()}, indent=2))
        return 0
    print(f'{args.bag}: RMS acceleration at the accelerometer over the bag, measured vs '
          f'the node suite at MRE0..MRE5 (form of thesis Table 5.5) [m/s^2], Diff [%]')
    print(f'  {"axis":>4} {"meas.":>7} ' + ' '.join(f'{"MRE" + str(k):>7} {"Diff":>6}'
                                                  for k in range(6)))
    for j, axis in enumerate('xyz'):
        print(f'  {"a_" + axis:>4} {measured[j]:7.2f} '
              + ' '.join(f'{predicted[k, j]:7.2f} {err[k, j]:6.1f}' for k in range(6)))
    print('  mean |Diff| [%]: ' + ', '.join(f'MRE{k} {v:.2f}' for k, v in
                                           enumerate(np.abs(err).mean(axis=1))))
    return 0


def cmd_mre(args: argparse.Namespace) -> int:
    from fixture_nodes.analysis.mre_table import compare_levels
    from fixture_nodes.model import compliance as fe
    if args.bag:
        return _mre_on_bag(args)
    if not args.config or not args.path or not args.passes:
        raise UsageError('give CONFIG PATH --passes, or --bag BAG')
    config = load_config(args.config)
    if config.operation is None or 'accelerometer' not in config.sensors:
        raise UsageError('the MRE comparison needs an operation and an accelerometer in the '
                         'config')
    path = _load_path(args.path)
    passes = [int(p) for p in _floats(args.passes, None, '--passes')]
    try:
        table = compare_levels(config, path, passes, duration=args.duration,
                                   options=_fe_options(args), damping_ratio=args.damping_ratio)
    except (fe.ComplianceError, ValueError) as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 1
    err = table.error * 100
    if args.json:
        print(json.dumps({'schema': 'fixture-cell/mre/1', 'config': config.name,
                          'passes': passes, 'rows': table.rows.tolist(),
                          'removed_fraction': table.removed_fraction.tolist(),
                          'truth_rms_m_s2': table.measured_rms.tolist(),
                          'predicted_rms_m_s2': table.predicted_rms.tolist(),
                          'mean_abs_error_percent': (table.mean_abs_error * 100).tolist()},
                         indent=2))
    else:
        print(f'fixture: {config.name}; RMS acceleration at the accelerometer, truth '
              f'simulation vs MRE0..MRE5 (form of thesis Table 5.5) [m/s^2], Diff [%]')
        print(f'  {"removed":>8} {"axis":>4} {"truth":>7} '
              + ' '.join(f'{"MRE" + str(k):>7} {"Diff":>6}' for k in range(6)))
        for i, frac in enumerate(table.removed_fraction):
            for j, axis in enumerate('xyz'):
                print(f'  {frac:8.2%} {"a_" + axis:>4} {table.measured_rms[i, j]:7.2f} '
                      + ' '.join(f'{table.predicted_rms[i, k, j]:7.2f} {err[i, k, j]:6.1f}'
                                 for k in range(6)))
        print('  mean |Diff| [%] per level (Fig. 5.7): '
              + ', '.join(f'MRE{k} {v:.2f}' for k, v in
                          enumerate(table.mean_abs_error.mean(axis=0) * 100)))
    if args.plot:
        plt = pyplot()
        fig, ax = plt.subplots(figsize=(7, 4))
        for k in range(6):
            ax.plot(table.removed_fraction * 100, table.mean_abs_error[:, k] * 100, 'o-',
                    label=f'MRE{k}')
        ax.set_xlabel('volume removed [%]')
        ax.set_ylabel('mean |prediction error| [%]')
        ax.legend()
        fig.suptitle(f'{config.name}: prediction errors of MRE0-MRE5 (Fig. 5.7)')
        save(fig, args.plot)
        if not args.json:
            print(f'wrote {args.plot}')
    return 0


def _add_fe_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--mesh-size', type=float, help='largest FE element [m] (default: '
                        'an eighth of the smallest part edge)')
    parser.add_argument('--patch-radius', type=float, default=0.005,
                        help="radius [m] of a contact's FE load/support patch (default 0.005)")
    parser.add_argument('--order', type=int, choices=[1, 2], default=1,
                        help='FE element order: 1 linear (default), 2 quadratic tetrahedra')


def cmd_geometry(args: argparse.Namespace) -> int:
    from fixture_nodes.model.machining import geometry as geo
    from fixture_nodes.model.machining.solids import GeometryError, to_trimesh
    from fixture_nodes.model.machining.toolpath import ToolPath
    config = load_config(args.config)
    try:
        path = ToolPath.load(args.path)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    solid = None
    try:
        if args.stl or args.no_cache:
            schedule, solid = geo.build_schedule(config, path, args.increment, keep_solid=True)
            cached = False
        else:
            schedule, cached = geo.cached_schedule(config, path, args.increment,
                                                   cache_dir=args.cache_dir)
    except GeometryError as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 1
    rows = schedule.pass_rows()
    passes = [p for p in sorted(rows) if p > 0]
    every = args.every or max(1, len(passes) // 30)
    shown = [p for i, p in enumerate(passes) if i % every == 0 or p == passes[-1]]
    if args.json:
        print(json.dumps({'schema': 'fixture-cell/geometry/1', 'config': config.name,
                          'operation_id': path.operation_id, 'rows': len(schedule),
                          'passes': [{'pass_index': p, **_row_json(schedule, rows[p])}
                                     for p in passes],
                          'warnings': list(schedule.warnings)}, indent=2))
    else:
        print(f'{config.name}: {path.operation_id}, {len(schedule)} increments '
              f'({"from cache" if cached else "computed"}); initial mass '
              f'{schedule.mass[0]:.3f} kg')
        print(f'  {"pass":>5} {"t [s]":>9} {"mass [kg]":>10} {"removed":>8} '
              f'{"CG x,y,z [mm]":>26} {"Ixx,Iyy,Izz [kg m^2]":>27}')
        for p in shown:
            i = rows[p]
            cg = schedule.center_of_mass[i] * 1e3
            ii = np.diag(schedule.inertia[i])
            print(f'  {p:>5} {schedule.time[i]:9.2f} {schedule.mass[i]:10.3f} '
                  f'{schedule.removed_fraction[i] * 100:7.2f}% '
                  f'{cg[0]:8.2f} {cg[1]:8.2f} {cg[2]:8.2f} '
                  f'{ii[0]:9.4f} {ii[1]:8.4f} {ii[2]:8.4f}')
        print(f'removed {schedule.removed_fraction[-1] * 100:.2f} % of the volume '
              f'({(schedule.volume[0] - schedule.volume[-1]) * 1e6:.1f} cm^3)')
        for w in schedule.warnings:
            print(f'warning: {w}')
    if args.stl:
        to_trimesh(solid).export(args.stl)
        if not args.json:
            print(f'wrote {args.stl}')
    return 0


def _row_json(schedule, i: int) -> dict:
    return {'time_s': float(schedule.time[i]), 'mass_kg': float(schedule.mass[i]),
            'volume_m3': float(schedule.volume[i]),
            'removed_fraction': float(schedule.removed_fraction[i]),
            'center_of_mass_m': schedule.center_of_mass[i].tolist(),
            'inertia_kg_m2': schedule.inertia[i].ravel().tolist(),
            'principal_axes_xyzw': schedule.principal_axes[i].tolist()}


def _pass_loads(args, config, condition):
    """PassLoad of each requested pass: 'first' is the uncut part at the config's
    machining point; 'last' (or a number) comes from the step path's geometry schedule."""
    import time

    from fixture_nodes.model.clamping import pass_load
    from fixture_nodes.model.machining import geometry as geo
    from fixture_nodes.model.machining.solids import GeometryError
    from fixture_nodes.model.machining.toolpath import step_milling
    wanted = [p.strip() for p in args.passes.split(',') if p.strip()]
    loads, schedule = [], None
    record = None
    if args.recorded_bag:
        from fixture_nodes.bag.io import read_recorded_force
        try:
            record = read_recorded_force(args.recorded_bag, config)
        except (OSError, ValueError) as exc:
            raise UsageError(f'--recorded-bag: {exc}') from None
        if args.recorded_pass not in wanted:
            raise UsageError(f'--recorded-pass {args.recorded_pass} is not in --passes '
                             f'{args.passes}')
    for name in wanted:
        rec = record if name == args.recorded_pass else None
        info = f'recorded forces of {args.recorded_bag}' if rec is not None else ''
        if name in ('first', '1'):
            try:
                load = pass_load(config, condition, 1,
                                 machining_point=_machining_point(args, config), record=rec)
            except ValueError as exc:
                raise UsageError(f'--passes {name}: {exc}') from None
            loads.append(('first', load, info))
            continue
        if schedule is None:
            t0 = time.perf_counter()
            try:
                path = step_milling(config, args.step_width, args.step_depth,
                                    condition.radial_depth, condition.axial_depth)
            except ValueError as exc:
                raise UsageError(f'step path for --passes {name}: {exc}') from None
            try:
                schedule = geo.build_schedule(config, path, increment=1.0)
            except GeometryError as exc:
                raise UsageError(f'step path for --passes {name}: {exc}') from None
            built = time.perf_counter() - t0
        last = int(schedule.pass_index.max())
        try:
            index = last if name == 'last' else int(name)
            load = pass_load(config, condition, index, schedule, record=rec)
        except ValueError as exc:
            raise UsageError(f'--passes {name}: {exc}') from None
        start = max(int(np.flatnonzero(schedule.pass_index == index)[0]) - 1, 0)
        loads.append((f'pass {index}', load,
                      (f'{info}; ' if info else '') + f'part {schedule.mass[start]:.2f} kg, '
                      f'{schedule.removed_fraction[start] * 100:.1f} % removed (step '
                      f'{args.step_width * 1e3:g} x {args.step_depth * 1e3:g} mm, geometry '
                      f'{built:.1f} s)'))
    return loads


THESIS_CH7 = {'first': ([4144.0, 3860.1, 3143.5], 454.90),
              'last': ([1523.7, 1837.5, 1191.4], 502.39)}


def cmd_clamps(args: argparse.Namespace) -> int:
    import time

    from fixture_nodes.model.clamping import ClampProblem, optimize_clamps
    config = load_config(args.config)
    condition = _condition(args, config)
    if condition is None:
        raise UsageError('clamp planning needs an operation (config operation section)')
    n = len(config.clamps)
    lower = (_floats(args.lower, n, '--lower') if args.lower
             else np.array([e.force_range[0] for e in config.clamps]))
    upper = (_floats(args.upper, n, '--upper') if args.upper
             else np.array([e.force_range[1] for e in config.clamps]))
    methods = ['ray', 'pso'] if args.method == 'both' else [args.method]
    out, histories = [], []
    names = [e.name for e in config.clamps]
    for label, load, info in _pass_loads(args, config, condition):
        for method in methods:
            try:
                problem = ClampProblem(config, load, lower, upper, args.liftoff_margin,
                                       args.slip_margin, args.mu_factor,
                                       criterion=args.criterion,
                                       damping_ratio=args.damping_ratio)
            except ValueError as exc:
                raise UsageError(str(exc)) from None
            t0 = time.perf_counter()
            plan = optimize_clamps(problem, method, seed=args.seed)
            elapsed = time.perf_counter() - t0
            e = plan.evaluation
            out.append({'pass': label, 'pass_index': load.pass_index, 'method': plan.method,
                        'forces_N': dict(zip(names, plan.forces.tolist(), strict=True)),
                        'objective_N': plan.objective, 'feasible': plan.feasible,
                        'liftoff_m': e.liftoff, 'slip_N': e.slip, 'limiting': e.limiting,
                        'limiting_kind': e.kind, 'lowest_frequency_Hz': e.lowest_frequency,
                        'evaluations': plan.evaluations, 'seconds': elapsed,
                        'note': plan.note, 'part': info})
            histories.append((f'{label}, {plan.method}', plan.history))
    if args.json:
        print(json.dumps({'schema': 'fixture-cell/clamps/1', 'config': config.name,
                          'plans': out}, indent=2))
    else:
        print(f'{config.name}: minimum clamp forces (eq. 7.1), bounds '
              f'{lower.tolist()} - {upper.tolist()} N, margins {args.liftoff_margin * 1e6:g} um'
              f' / {args.slip_margin:g} N, mu x {args.mu_factor:g}, '
              f'{condition.spindle_speed * 30 / math.pi:.0f} rpm, '
              f'{condition.tooth_passing_frequency:.2f} Hz tooth passing')
        for row in out:
            forces = ', '.join(f'{k} {v:7.1f}' for k, v in row['forces_N'].items())
            status = 'stable' if row['feasible'] else 'INFEASIBLE'
            print(f'  {row["pass"]:<9} {row["method"]:<8} {forces}  |F| {row["objective_N"]:8.1f}'
                  f' N  {status}; worst lift-off {row["liftoff_m"] * 1e6:7.2f} um, slip '
                  f'{row["slip_N"]:8.1f} N ({row["limiting_kind"]} at {row["limiting"]}); f1 '
                  f'{row["lowest_frequency_Hz"]:.1f} Hz; {row["evaluations"]} evaluations, '
                  f'{row["seconds"]:.2f} s')
            if row['part']:
                print(f'            {row["part"]}')
            if row['note']:
                print(f'            {row["note"]}')
            if config.name == 'deng2006-ch7' and row['pass'] in ('first', 'pass 1') \
                    or (config.name == 'deng2006-ch7' and row['pass'].startswith('pass')
                        and 'last' in args.passes):
                key = 'first' if row['pass_index'] == 1 else 'last'
                forces, f1 = THESIS_CH7[key]
                print(f'            thesis Section 7.4.3 ({key} pass): {forces} N, |F| '
                      f'{np.linalg.norm(forces):.1f} N, f1 {f1} Hz')
    if args.plot:
        plt = pyplot()
        fig, ax = plt.subplots(figsize=(7, 4))
        for label, history in histories:
            ax.plot(np.arange(len(history)), history, marker='.', label=label)
        ax.set_xlabel('iteration (PSO) / line search (ray)')
        ax.set_ylabel('best objective |F| [N] (penalised if unstable)')
        ax.set_yscale('log')
        ax.legend()
        ax.set_title(f'{config.name}: clamp force search (thesis Fig. 7.6)')
        save(fig, args.plot)
        if not args.json:
            print(f'wrote {args.plot}')
    return 0


# --- study (thesis Ch. 6 parameter effect and sensitivity analyses) ----------------------


def cmd_study(args: argparse.Namespace) -> int:
    import time

    from fixture_nodes.model import studies as study
    if len(args.paths) == 2:
        config, spec_path = args.paths
    elif len(args.paths) == 1:
        config, spec_path = None, args.paths[0]
    else:
        raise UsageError('expected [CONFIG] SPEC')
    if args.workers < 1:
        raise UsageError('--workers must be >= 1')
    try:
        spec = study.load_spec(spec_path, config)
        t0 = time.perf_counter()
        result = study.run_study(spec, workers=args.workers, dask_address=args.dask)
        elapsed = time.perf_counter() - t0
    except study.StudyError as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 1
    plots = []
    if args.plot_dir:
        plots = study_plots(result, args.plot_dir)
    if args.json:
        out = result.to_json()
        out['seconds'] = elapsed
        out['plots'] = plots
        print(json.dumps(out, indent=2))
    else:
        print('\n'.join(format_study(result)))
        print(f'{len(result.results)} cases in {elapsed:.1f} s ({result.executor})')
        for p in plots:
            print(f'wrote {p}')
    return 0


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


def study_plots(result, directory: str) -> list[str]:
    """PNG files of thesis Fig. 6.6-6.9: lift-off and macro-slip per case and contact
    (3-D bars), plus the main effects (factorial) or the sensitivity curves."""
    import pathlib

    from fixture_nodes.model import studies as study
    plt = pyplot()
    out = pathlib.Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    spec = result.spec
    ok = [r for r in result.results if not r.error]
    if not ok:
        return []
    names = ok[0].names
    written = []
    fig_no = ('6.6', '6.7') if spec.design == 'factorial' else ('6.8', '6.9')
    for key, unit, scale, label, fig_id in (
            ('liftoff', 'µm', 1e6, 'lift-off', fig_no[0]),
            ('slip', 'N', 1.0, 'macro-slip', fig_no[1])):
        values = np.array([getattr(r, key) * scale if not r.error else
                           np.full(len(names), np.nan) for r in result.results])
        fig = plt.figure(figsize=(9, 6))
        ax = fig.add_subplot(projection='3d')
        nc, nk = values.shape
        xs, ys = np.meshgrid(np.arange(nk), np.arange(nc))
        v = np.nan_to_num(values.ravel())
        colors = np.where(v > 0, 'tab:red', 'tab:blue')
        ax.bar3d(xs.ravel(), ys.ravel(), np.minimum(v, 0), 0.6, 0.6, np.abs(v),
                 color=colors, shade=True)
        ax.set_xticks(np.arange(nk) + 0.3, names)
        ax.set_yticks(np.arange(nc) + 0.3, [str(i + 1) for i in range(nc)])
        ax.set_xlabel('contact')
        ax.set_ylabel('case')
        ax.set_zlabel(f'{label} [{unit}]')
        ax.set_title(f'{spec.name}: {label} check (thesis Fig. {fig_id}; red > 0 unstable)')
        path = out / f'{key}.png'
        save(fig, path)
        written.append(str(path))
    if spec.design == 'factorial':
        effects = study.main_effects(result)
        n = len(effects)
        fig, axes = plt.subplots(2, n, figsize=(3 * n, 5.5), squeeze=False)
        for j, (name, rows) in enumerate(effects.items()):
            lv = [study.format_level(name, r[0]) for r in rows]
            axes[0, j].plot(lv, [r[1] * 1e6 for r in rows], 'o-')
            axes[1, j].plot(lv, [r[2] for r in rows], 'o-', color='tab:red')
            axes[1, j].set_xlabel(study.factor(name).label)
            for ax in axes[:, j]:
                ax.axhline(0, color='k', lw=0.8)
        axes[0, 0].set_ylabel('mean worst lift-off [µm]')
        axes[1, 0].set_ylabel('mean worst macro-slip [N]')
        fig.suptitle(f'{spec.name}: main effects (mean over the other factors)')
        path = out / 'main_effects.png'
    else:
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        cases = np.arange(1, len(result.results) + 1)
        lift = [r.worst_liftoff * 1e6 for r in result.results]
        slip = [r.worst_slip for r in result.results]
        ax1.plot(cases, lift, 'o-')
        ax2.plot(cases, slip, 'o-', color='tab:red')
        for ax in (ax1, ax2):
            ax.axhline(0, color='k', lw=0.8)
        ax1.set_ylabel('worst lift-off [µm]')
        ax2.set_ylabel('worst macro-slip [N]')
        dev = spec.deviations()
        ticks = [', '.join(f'{k} {v * 100:+.0f} %' for k, v in d.items()) or 'base'
                 for d in dev]
        ax2.set_xticks(cases, ticks, rotation=20, fontsize=8)
        fig.suptitle(f'{spec.name}: sensitivity (thesis Table 6.6)')
        path = out / 'sensitivity.png'
    save(fig, path)
    written.append(str(path))
    return written


def _add_model_options(p: argparse.ArgumentParser) -> None:
    p.add_argument('config', metavar='CONFIG', help='fixture configuration YAML file')
    p.add_argument('--clamp-forces', metavar='F1,F2,...',
                   help='clamp forces [N] in config order (default: the config values)')
    p.add_argument('--mu', type=float, help='static friction coefficient (default: config)')
    p.add_argument('--criterion', choices=['thesis', 'force'],
                   help='stability criterion form (default: config model.criterion)')
    p.add_argument('--damping-ratio', type=float, help='modal damping ratio (default: config)')
    p.add_argument('--no-yield-limit', action='store_true',
                   help='do not enforce the contact yield limit (eq. 3.18)')
    g = p.add_argument_group('operation (defaults from the config operation section)')
    g.add_argument('--rpm', type=float, help='spindle speed [rev/min]')
    g.add_argument('--feed-per-tooth', type=float, metavar='M', help='[m]')
    g.add_argument('--radial-depth', type=float, metavar='M', help='a_e [m]')
    g.add_argument('--axial-depth', type=float, metavar='M', help='a_p [m]')
    g.add_argument('--mode', choices=['up', 'down'], help='up or down milling')
    g.add_argument('--feed-direction', metavar='X,Y,Z', help='unit vector, fixture frame')
    g.add_argument('--machining-point', metavar='X,Y,Z', help='point M [m], fixture frame')
    g.add_argument('--preset', choices=sorted(PRESETS), help='cutting coefficient preset')
    p.add_argument('--json', action='store_true', help='machine-readable output (see README)')
    p.add_argument('--plot', metavar='FILE.png', help='write the plot')


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='fixture-cell',
        description='Fixture-workpiece dynamic stability (Deng 2006) for instrumented '
                    'machining fixtures: configs, analysis, bags and the ROS 2 node suite.')
    parser.add_argument('--version', action='version', version=f'%(prog)s {__version__}')
    sub = parser.add_subparsers(dest='command', metavar='COMMAND', required=True)

    show = sub.add_parser('show', help='print a fixture configuration and its rank check',
                          description='Load and validate a fixture config (YAML) and print '
                                      'its elements, workpiece mass and the rank of [S].')
    show.add_argument('config', metavar='CONFIG', help='fixture configuration YAML file')
    show.set_defaults(func=cmd_show)

    analyze = sub.add_parser(
        'analyze', help='static solution, natural frequencies and stability of an operation',
        description='Solve the static model (eq. 3.19), print contact forces, deformations, '
                    'stiffnesses and natural frequencies; with an operation, simulate it from '
                    "rest and print each contact's lift-off and slip values (eq. 3.1).")
    _add_model_options(analyze)
    analyze.add_argument('--revolutions', type=float, default=2.0,
                         help='tool revolutions to simulate (default 2, as thesis Fig. 3.14)')
    analyze.add_argument('--static-only', action='store_true', help='skip the operation')
    analyze.set_defaults(func=cmd_analyze)

    harmonic = sub.add_parser(
        'harmonic', help='vibration amplitude versus spindle speed (thesis Fig. 3.10)',
        description='Steady-state amplitude of each DOF for the periodic milling force, '
                    'over a range of spindle speeds.')
    _add_model_options(harmonic)
    harmonic.add_argument('--rpm-range', default='500,15000,50', metavar='START,STOP,STEP',
                          help='spindle speeds [rev/min] (default 500,15000,50)')
    harmonic.set_defaults(func=cmd_harmonic)

    toolpath = sub.add_parser(
        'toolpath', help='write the tool path of a thesis operation (YAML or JSON)',
        description='Generate step milling (Ch. 3, 7), slot milling (Ch. 6) or pocketing '
                    "(Ch. 5) on the config's box workpiece with its operation tool. "
                    'Lengths in m.')
    toolpath.add_argument('kind', choices=['step', 'slot', 'pocket'])
    toolpath.add_argument('--config', required=True, help='fixture configuration YAML')
    toolpath.add_argument('--out', required=True, help='output file (.yaml/.yml or .json)')
    toolpath.add_argument('--feed-rate', type=float, help='[m/s] (default: from the config '
                          'operation feed per tooth and spindle speed)')
    toolpath.add_argument('--depth', type=float, default=0.150, help='total depth [m]')
    toolpath.add_argument('--level-depth', type=float, default=0.005,
                          help='depth per level [m]')
    toolpath.add_argument('--width', type=float, default=0.254, help='step: width [m]')
    toolpath.add_argument('--stepover', type=float, default=0.0127,
                          help='step/pocket: distance between passes [m]')
    toolpath.add_argument('--direction', type=float, choices=[-1.0, 1.0], default=-1.0,
                          help='step: feed along -Y (-1, down milling) or +Y (1)')
    toolpath.add_argument('--x', type=float, default=0.0, help='slot: position [m]')
    toolpath.add_argument('--center', default='0,0', help='pocket: centre X,Y [m]')
    toolpath.add_argument('--size', default='0.1,0.1', help='pocket: size X,Y [m]')
    toolpath.set_defaults(func=cmd_toolpath)

    geometry = sub.add_parser(
        'geometry', help='material removal along a tool path: mass properties per pass',
        description='Cut the tool path out of the workpiece (manifold3d) and print mass, '
                    'removed fraction, CG and inertia per pass; cached by path and config.')
    geometry.add_argument('config', metavar='CONFIG')
    geometry.add_argument('path', metavar='PATH', help='tool path file (fixture-cell toolpath)')
    geometry.add_argument('--increment', type=float,
                          help='longest cut removed at once [m] (default: tool diameter)')
    geometry.add_argument('--every', type=int, help='print every Nth pass (default: ~30 rows)')
    geometry.add_argument('--stl', metavar='FILE.stl', help='export the final part')
    geometry.add_argument('--json', action='store_true', help='every pass, machine-readable')
    geometry.add_argument('--no-cache', action='store_true', help='recompute, do not cache')
    geometry.add_argument('--cache-dir', help='schedule cache directory (default '
                          '$FIXTURE_CELL_CACHE or ~/.cache/fixture-cell)')
    geometry.set_defaults(func=cmd_geometry)

    comp = sub.add_parser(
        'compliance', help='workpiece compliance at the contacts by FE (thesis 5.4, MRE5)',
        description='k_w of every contact and direction by FE unit loads (all contacts '
                    'fixed but one), for the uncut part or at levels along a tool path, and '
                    'the natural frequencies with and without it.')
    comp.add_argument('config', metavar='CONFIG')
    comp.add_argument('path', metavar='PATH', nargs='?',
                      help='tool path file (fixture-cell toolpath); omitted: the uncut part')
    comp.add_argument('--every-passes', type=int, help='a level every N passes')
    comp.add_argument('--removed-fraction-step', type=float, default=0.1,
                      help='a level every this fraction of removed volume (default 0.1)')
    _add_fe_options(comp)
    comp.add_argument('--json', action='store_true', help='machine-readable output')
    comp.set_defaults(func=cmd_compliance)

    mre_p = sub.add_parser(
        'mre', help='MRE0..MRE5 against a truth simulation along a tool path (Table 5.5)',
        description='At the middle of each given pass, simulate the truth (nonlinear contacts, '
                    'FE compliance on a finer mesh) and predict with every material-removal '
                    'level; print the RMS accelerations in the form of thesis Table 5.5. '
                    'With --bag: the same table on recorded data (the bag replayed through '
                    'the node suite at each level).')
    mre_p.add_argument('config', metavar='CONFIG', nargs='?',
                       help='fixture config (with --bag: only if the bag has no sidecar)')
    mre_p.add_argument('path', metavar='PATH', nargs='?',
                       help='tool path file (fixture-cell toolpath)')
    mre_p.add_argument('--passes', help='pass numbers, e.g. 1,74,121,182,241')
    mre_p.add_argument('--bag', help='instead: replay this recorded bag through the nodes at '
                       'every level and compare with its measured accelerations')
    mre_p.add_argument('--duration', type=float, default=0.1, help='RMS window [s]')
    mre_p.add_argument('--damping-ratio', type=float, default=0.04,
                       help='modal damping of truth and predictor (default 0.04)')
    _add_fe_options(mre_p)
    mre_p.add_argument('--plot', metavar='FILE.png', help='write the Fig. 5.7 plot')
    mre_p.add_argument('--json', action='store_true', help='machine-readable output')
    mre_p.set_defaults(func=cmd_mre)

    clamps = sub.add_parser(
        'clamps', help='minimum clamp forces per pass (thesis Ch. 7), PSO or ray search',
        description='Smallest clamp forces (2-norm) that keep every contact from lifting off '
                    'and slipping over a pass (eq. 7.1).')
    _add_model_options(clamps)
    clamps.add_argument('--passes', default='first,last', help='first, last or numbers')
    clamps.add_argument('--method', choices=['ray', 'pso', 'both'], default='both')
    clamps.add_argument('--seed', type=int, default=0, help='PSO seed')
    clamps.add_argument('--lower', metavar='F1,F2,..', help='[N] (default: force_range)')
    clamps.add_argument('--upper', metavar='F1,F2,..', help='[N] (default: rated force)')
    clamps.add_argument('--liftoff-margin', type=float, default=0.0, help='[m] safety margin')
    clamps.add_argument('--slip-margin', type=float, default=0.0, help='[N] safety margin')
    clamps.add_argument('--mu-factor', type=float, default=1.0,
                        help='friction coefficient factor (e.g. 0.9: mu - 10 %%)')
    clamps.add_argument('--step-width', type=float, default=0.254,
                        help='step of the operation for the later passes [m]')
    clamps.add_argument('--step-depth', type=float, default=0.150, help='[m]')
    clamps.add_argument('--recorded-bag', metavar='BAG',
                        help='plan --recorded-pass on the wrench recorded in this bag (e.g. '
                             'the same pass of a part cut before) instead of the force model')
    clamps.add_argument('--recorded-pass', default='first',
                        help='the pass (as in --passes) that --recorded-bag recorded')
    clamps.set_defaults(func=cmd_clamps)

    study_p = sub.add_parser(
        'study', help='parameter effect / sensitivity study over configs and levels '
                      '(thesis Ch. 6, Tables 6.5 and 6.6)',
        description='Run every case of a study spec (full factorial or sensitivity sweep, '
                    'schema in docs/studies.md): worst lift-off and macro-slip over the '
                    'operation per case, in parallel on local processes or a Dask cluster.')
    study_p.add_argument('paths', nargs='+', metavar='[CONFIG] SPEC',
                         help='base fixture config (optional when the spec names its '
                              'configs) and the study spec YAML')
    study_p.add_argument('--workers', type=int, default=1,
                         help='local worker processes (default 1: serial)')
    study_p.add_argument('--dask', metavar='tcp://HOST:8786',
                         help='run the cases on the Dask scheduler at this address')
    study_p.add_argument('--plot-dir', metavar='DIR',
                         help='write liftoff.png, slip.png and main_effects.png or '
                              'sensitivity.png (thesis Fig. 6.6-6.9)')
    study_p.add_argument('--json', action='store_true', help='machine-readable output')
    study_p.set_defaults(func=cmd_study)

    # Listed here for --help; main() hands their arguments to the player and recorder.
    sub.add_parser('play', help='replay a bag (MCAP or sqlite3) as raw CDR, with /clock '
                   '(fixture-cell play --help)', add_help=False)
    sub.add_parser('record', help='record topics to an MCAP bag (fixture-cell record --help)',
                   add_help=False)
    sub.add_parser('run', help='start the node suite (fixture-cell run --help)',
                   add_help=False)
    sub.add_parser('synth', help='write a synthetic scenario bag with its ground truth '
                   '(fixture-cell synth --help)', add_help=False)
    sub.add_parser('demo', help='replay the Chapter 3 bag through the nodes: report and '
                   'plots (fixture-cell demo --help)', add_help=False)
    sub.add_parser('validate', help='replay bags and check them against their ground truth '
                   '(fixture-cell validate --help)', add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] == 'play':
        from fixture_nodes.bag.player import play_main
        return play_main(argv[1:], prog='fixture-cell play')
    if argv and argv[0] in ('demo', 'validate', 'synth'):
        from fixture_nodes.cell import replay
        if argv[0] == 'synth':
            from fixture_nodes.bag.synth import synth_main
            return synth_main(argv[1:])
        main_ = replay.demo_main if argv[0] == 'demo' else replay.validate_main
        return main_(argv[1:], prog=f'fixture-cell {argv[0]}')
    if argv and argv[0] == 'run':
        from fixture_nodes.cell.suite import run_main
        return run_main(argv[1:])
    if argv and argv[0] == 'record':
        from fixture_nodes.bag.recorder import record_main
        return record_main(argv[1:], prog='fixture-cell record')
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ConfigError, StaticModelError) as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 1
    except UsageError as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 2
    except BrokenPipeError:         # output piped into head & co.
        sys.stderr.close()
        return 0


if __name__ == '__main__':
    sys.exit(main())
