"""Options shared by several commands and the checks of command-line values.

A value that cannot be used raises :class:`UsageError` (``fixture-cell`` exits 2 with the
reason on one line); a bound on a number is checked while parsing (:class:`Positive`,
:class:`NonNegative`: argparse's usage and ``OPTION must be > 0``, exit 2). Options that
override a config value take the config loader's range of it (:func:`in_range`, from
``RANGES`` of model/config/schema.py: one table for both)."""

from __future__ import annotations

import argparse
import math

import numpy as np

from fixture_nodes.model.config import CRITERIA, FixtureConfig, Range, RANGES, STATIC_VARIANTS
from fixture_nodes.model.machining.milling import MillingCondition, PRESETS
from fixture_nodes.model.mechanics.system import FixtureModel


class UsageError(ValueError):
    """A command-line value that cannot be used; exit 2 with the reason."""


class ResultError(RuntimeError):
    """A computed result that cannot be reported (a NaN or inf margin); exit 1 with the
    reason: a NaN is never a verdict."""


class _Bound(argparse.Action):
    """Store a number that satisfies :meth:`ok`, else stop as ``parser.error`` does."""

    requirement = ''

    def ok(self, value: float) -> bool:
        raise NotImplementedError

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values, option_string: str | None = None) -> None:
        if not (math.isfinite(values) and self.ok(values)):
            parser.error(f'{option_string or self.dest} must be finite and {self.requirement}, '
                         f'got {values}')
        setattr(namespace, self.dest, values)


class Positive(_Bound):
    """An option whose value must be finite and > 0 (NaN and inf are refused)."""

    requirement = '> 0'

    def ok(self, value: float) -> bool:
        return value > 0


class NonNegative(_Bound):
    """An option whose value must be finite and >= 0 (NaN and inf are refused)."""

    requirement = '>= 0'

    def ok(self, value: float) -> bool:
        return value >= 0


RPM = 2.0 * math.pi / 60.0      # [rad/s] per rev/min


def in_range(quantity: str, scale: float = 1.0, unit: str | None = None) -> type:
    """An argparse action that stores a number within the config loader's range of
    ``quantity`` (``RANGES``), the option's value times ``scale`` being in SI units (e.g.
    rev/min: ``scale=RPM``, ``unit='rev/min'``); else ``OPTION: reason``, exit 2."""
    r = RANGES[quantity]
    shown = r if scale == 1.0 else Range(r.low / scale, r.high / scale,
                                         unit if unit is not None else '', r.low_open)

    class InRange(argparse.Action):
        def __call__(self, parser, namespace, values, option_string=None) -> None:
            problem = shown.problem(values)
            if problem is not None:
                parser.error(f'{option_string or self.dest}: {problem}')
            setattr(namespace, self.dest, values)
    return InRange


def floats(text: str, count: int | None, what: str) -> np.ndarray:
    """Comma-separated finite numbers (``count`` of them unless None) of option ``what``."""
    try:
        values = np.array([float(v) for v in text.split(',')])
    except ValueError:
        raise UsageError(f'{what}: expected comma-separated numbers, got {text!r}') from None
    if count is not None and values.size != count:
        raise UsageError(f'{what}: expected {count} values, got {values.size}')
    if not np.all(np.isfinite(values)):
        raise UsageError(f'{what}: values must be finite')
    return values


def add_model_options(p: argparse.ArgumentParser) -> None:
    """CONFIG and the options of the fixture model and of the operation (analyze,
    harmonic, clamps)."""
    p.add_argument('config', metavar='CONFIG', help='fixture configuration YAML file')
    p.add_argument('--clamp-forces', metavar='F1,F2,...',
                   help='clamp forces [N] in config order (default: the config values)')
    p.add_argument('--mu', type=float, action=in_range('friction'),
                   help='static friction coefficient (default: config)')
    p.add_argument('--criterion', choices=CRITERIA,
                   help='stability criterion form (default: config model.criterion): thesis '
                   '(eq. 3.1 as written), force (linearised contact forces), hertz (exact '
                   'Hertz normal force)')
    p.add_argument('--static', choices=STATIC_VARIANTS, dest='static_variant',
                   help='reading of the static model (eq. 3.19; default: config '
                   'model.static): optimum (exact minimum), clamp-loads (clamps as known '
                   'normal loads, no tangential force at the clamps), frictionless')
    p.add_argument('--damping-ratio', type=float, action=in_range('damping_ratio'),
                   help='modal damping ratio (default: config)')
    limit = p.add_mutually_exclusive_group()
    limit.add_argument('--yield-limit', action='store_true',
                       help='enforce the contact yield limit P <= S_y pi a^2 (eq. 3.18; off '
                       'by default: the thesis cannot have enforced it, docs/mechanics.md)')
    limit.add_argument('--no-yield-limit', action='store_true',
                       help='do not enforce it (the default unless the config says so)')
    g = p.add_argument_group('operation (defaults from the config operation section)')
    g.add_argument('--rpm', type=float, action=in_range('spindle_speed', RPM, 'rev/min'),
                   help='spindle speed [rev/min]')
    g.add_argument('--feed-per-tooth', type=float, metavar='M',
                   action=in_range('feed_per_tooth'), help='[m]')
    g.add_argument('--radial-depth', type=float, metavar='M', action=in_range('length'),
                   help='a_e [m]')
    g.add_argument('--axial-depth', type=float, metavar='M', action=in_range('length'),
                   help='a_p [m]')
    g.add_argument('--mode', choices=['up', 'down'], help='up or down milling')
    g.add_argument('--feed-direction', metavar='X,Y,Z', help='unit vector, fixture frame')
    g.add_argument('--machining-point', metavar='X,Y,Z', help='point M [m], fixture frame')
    g.add_argument('--preset', choices=sorted(PRESETS), help='cutting coefficient preset')
    p.add_argument('--json', action='store_true', help='machine-readable output (see README)')
    p.add_argument('--plot', metavar='FILE.png', help='write the plot')


def model(args: argparse.Namespace, config: FixtureConfig) -> FixtureModel:
    """The fixture model of ``config`` with the model options applied."""
    clamps = None
    if args.clamp_forces:
        clamps = floats(args.clamp_forces, len(config.clamps), '--clamp-forces')
        for e, f in zip(config.clamps, clamps, strict=True):
            lo, hi = e.force_range  # type: ignore[misc]    # every clamp has one
            if not lo <= f <= hi:   # as the loader refuses a clamp's force
                raise UsageError(f'--clamp-forces: {e.name} {f:g} N is outside its '
                                 f'force_range [{lo:g}, {hi:g}] N')
    return FixtureModel(config, clamp_forces=clamps, friction=args.mu,
                        criterion=args.criterion, damping_ratio=args.damping_ratio,
                        yield_limit=(True if getattr(args, 'yield_limit', False) else
                                     False if args.no_yield_limit else None),
                        static_variant=getattr(args, 'static_variant', None))


def condition(args: argparse.Namespace, config: FixtureConfig) -> MillingCondition | None:
    """The milling condition of the config's operation with the operation options applied;
    None when the config has no operation and no option asks for one."""
    op = config.operation
    if op is None and args.rpm is None:
        return None
    if op is None:
        raise UsageError('the config has no operation section; give one in the config')
    overrides = dict(
        spindle_speed=args.rpm * RPM if args.rpm is not None else None,
        feed_per_tooth=args.feed_per_tooth, radial_depth=args.radial_depth,
        axial_depth=args.axial_depth, milling_mode=args.mode,
        feed_direction=floats(args.feed_direction, 3, '--feed-direction')
        if args.feed_direction else None,
        coefficients=PRESETS[args.preset] if args.preset else None)
    try:
        return MillingCondition.from_operation(op, **overrides)
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def machining_point(args: argparse.Namespace, config: FixtureConfig) -> np.ndarray:
    """Point M [m]: ``--machining-point``, else the config's operation.machining_point."""
    if args.machining_point:
        return floats(args.machining_point, 3, '--machining-point')
    if config.operation is not None and config.operation.machining_point is not None:
        return config.operation.machining_point
    raise UsageError('no machining point: give --machining-point X,Y,Z [m] or '
                     'operation.machining_point in the config')


def add_fe_options(parser: argparse.ArgumentParser) -> None:
    """The FE options of the workpiece compliance (thesis Section 5.4)."""
    parser.add_argument('--mesh-size', type=float, help='largest FE element [m] (default: '
                        'an eighth of the smallest part edge)')
    parser.add_argument('--patch-radius', type=float, default=0.005,
                        help="radius [m] of a contact's FE load/support patch (default 0.005)")
    parser.add_argument('--order', type=int, choices=[1, 2], default=1,
                        help='FE element order: 1 linear (default), 2 quadratic tetrahedra')


def fe_options(args: argparse.Namespace):
    """:class:`FEOptions` of the FE options; unusable values are a :class:`UsageError`."""
    from fixture_nodes.model.compliance import ComplianceError, FEOptions
    try:
        return FEOptions(mesh_size=args.mesh_size, patch_radius=args.patch_radius,
                         order=args.order)
    except ComplianceError as exc:
        raise UsageError(str(exc)) from None


def load_path(text: str):
    """The tool path in file ``text`` (``fixture-cell toolpath``); unreadable: UsageError."""
    from fixture_nodes.model.machining.toolpath import ToolPath
    try:
        return ToolPath.load(text)
    except (OSError, ValueError) as exc:
        raise UsageError(f'{text}: {exc}') from None


def add_program_options(parser: argparse.ArgumentParser) -> None:
    """The options of an NC program (docs/gcode.md): tool table, G54 offset, chord
    tolerance."""
    from fixture_nodes.model.machining.gcode import CHORD_TOLERANCE
    g = parser.add_argument_group('NC program (G-code, docs/gcode.md)')
    g.add_argument('--tools', metavar='TOOLS.yaml', help="tool table of the program's T words")
    g.add_argument('--work-offset', metavar='X,Y,Z', help='G54 program zero in the fixture '
                   'frame [m] (default: the config operation.work_offset, else 0)')
    g.add_argument('--chord-tolerance', type=float, default=CHORD_TOLERANCE, metavar='M',
                   action=Positive, help=f'largest sagitta of the chords of an arc [m] '
                   f'(default {CHORD_TOLERANCE:g})')


def is_program(text: str) -> bool:
    """Whether the file ``text`` is read as an NC program (by its suffix)."""
    import pathlib

    from fixture_nodes.model.machining.gcode import PROGRAM_SUFFIXES
    return pathlib.Path(text).suffix.lower() in PROGRAM_SUFFIXES


def read_program(text: str, args: argparse.Namespace, config: FixtureConfig):
    """The NC program in file ``text`` with the program options (``add_program_options``);
    a refused program or tool table is a UsageError naming the line and the reason."""
    from fixture_nodes.model.machining.gcode import GCodeError
    from fixture_nodes.model.machining.gcode import read_program as read
    from fixture_nodes.model.machining.tooltable import load_tool_table, ToolTableError
    try:
        tools = load_tool_table(args.tools) if args.tools else None
    except ToolTableError as exc:
        raise UsageError(f'--tools: {exc}') from None
    offset = floats(args.work_offset, 3, '--work-offset') if args.work_offset else None
    try:
        return read(text, tools, config, offset, args.chord_tolerance)
    except GCodeError as exc:
        raise UsageError(str(exc)) from None


def program_summary(program) -> list[str]:
    """Where the program's zero is and what the interpreter warned about."""
    o = program.work_offset
    lines = [f'{program.source}: G54 offset [{o[0]:g}, {o[1]:g}, {o[2]:g}] m '
             f'({program.work_offset_source}), chord tolerance '
             f'{program.chord_tolerance * 1e3:g} mm']
    return lines + [f'warning: {w}' for w in program.warnings]


def path_or_program(text: str, args: argparse.Namespace, config: FixtureConfig):
    """(ToolPath, Program or None) of the file ``text``: an NC program by its suffix
    (:func:`is_program`), else a tool path file (``fixture-cell toolpath``)."""
    if is_program(text):
        program = read_program(text, args, config)
        return program.toolpath, program
    return load_path(text), None
