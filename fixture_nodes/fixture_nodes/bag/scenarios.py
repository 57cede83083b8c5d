"""The synthetic scenarios: fixture, operation, clamp forces and what the truth must show
(``fixture-cell synth --list``), and the scenario of a pass of an NC program
(``fixture-cell synth --gcode``)."""

from __future__ import annotations

import dataclasses


@dataclasses.dataclass(frozen=True)
class ClampRamp:
    """One hydraulic clamp's force going linearly to ``force`` [N] between two times [s]."""

    clamp: str
    start: float
    end: float
    force: float


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A synthetic run: fixture, operation, clamp forces and what the truth must show.

    ``expect``: ('stable', None) nothing lifts off or slips; ('liftoff', name) the first
    lift-off is at that contact; ('slip', name) the first macro-slip is at that contact;
    (None, None) no requirement. Times are since the bag start [s].
    """

    name: str
    summary: str
    config: str                           # file in the bundled config directory (or a path)
    # 'step' (Ch. 3/7 step milling), 'slot' (Ch. 6) or 'program' (the NC program below)
    path: str
    pass_index: int                       # the pass that is cut in the window
    duration: float                       # [s] default window
    min_duration: float                   # [s] shortest window that shows the scenario
    clamp_forces: tuple[float, ...] | None = None   # [N]; None: the pass's, else config's
    friction: float | None = None         # mu_s override
    spindle_rpm: float | None = None      # [rev/min] override of the config operation
    feed_per_tooth: float | None = None   # [m] override
    axial_depth: float | None = None      # [m] override
    feed_step: tuple[float, float] | None = None   # (time [s], new feed per tooth [m])
    clamp_ramp: ClampRamp | tuple[ClampRamp, ...] | None = None
    mass_from_schedule: bool = False      # part at the start of the pass (geometry model)
    whole_operation: bool = False         # ToolPath from the operation start, else the pass
    expect: tuple[str | None, str | None] = (None, None)
    # 'hydraulic': the clamp holds its force whatever the part does; 'spring': its contact
    # acts like a locator's, preloaded to the clamp force, as in the predictor's [K] (used
    # by the scenario that compares predicted and measured acceleration).
    clamp_model: str = 'hydraulic'
    # The truth's part is elastic: FE compliance at the contacts (thesis Section 5.4, on a
    # mesh finer than the predictor's default) in series with every contact; the sidecar
    # then asks the predictor for MRE5.
    workpiece_compliance: bool = False
    # The predictor's config beside the bag has only the contract's keys (plus the
    # physical model.damping_ratio): no operation section, no extras.
    contract_only: bool = False
    # The sensor noise comes from this key and the seed (default: the name), so that two
    # scenarios can share the same measured inputs up to the moment they differ.
    noise_key: str | None = None
    clamp_rate: float = 10.0              # [Hz] of /cell/clamps/state
    # path 'program': the NC program file, its tool table, the G54 offset [m] (None: the
    # config's or zero) and the chord tolerance of its arcs [m] (None: the default).
    program: str | None = None
    tools: str | None = None
    work_offset: tuple[float, float, float] | None = None
    chord_tolerance: float | None = None

    @property
    def ramps(self) -> tuple[ClampRamp, ...]:
        ramp = self.clamp_ramp
        return () if ramp is None else (ramp,) if isinstance(ramp, ClampRamp) else ramp


SCENARIOS: dict[str, Scenario] = {s.name: s for s in (
    Scenario(
        'ch3-first-pass', 'Ch. 3 step milling, pass 1, thesis clamp forces 7861/5527 N '
        '(Table 3.4 cut; the truth tips the part about Y)',
        'deng2006_ch3.yaml', 'step', 1, duration=2.0, min_duration=0.2),
    Scenario(
        'ch3-last-pass', 'Ch. 3 step milling, pass 600 on the cut part, thesis clamp forces '
        '5546/5055 N', 'deng2006_ch3.yaml', 'step', 600, duration=1.5, min_duration=0.2,
        mass_from_schedule=True, whole_operation=True),
    Scenario(
        'liftoff', 'Ch. 3 pass 1 at 0.15 mm/tooth, feed override to 0.5 mm/tooth at 0.6 s: '
        'L5 lifts off', 'deng2006_ch3.yaml', 'step', 1, duration=1.5, min_duration=0.7,
        feed_per_tooth=0.15e-3, feed_step=(0.6, 0.5e-3), expect=('liftoff', 'L5')),
    Scenario(
        'clamp-slip', 'Ch. 6 layout 1 slot, mu 0.25, 3000 N; C4 loses pressure to 300 N in '
        '50 ms (0.30-0.35 s; clamp state at 100 Hz) and slips', 'deng2006_ch6_layout1.yaml',
        'slot', 1, duration=1.0, min_duration=0.6,
        clamp_forces=(3000.0, 3000.0, 3000.0, 3000.0), friction=0.25,
        clamp_ramp=ClampRamp('C4', 0.30, 0.35, 300.0), clamp_rate=100.0,
        expect=('slip', 'C4')),
    Scenario(
        'stable', 'Ch. 6 layout 1, side milling of the +X edge (12.7 mm radial depth), mu '
        '0.25, generous 8000 N clamps: nothing lifts off or slips',
        'deng2006_ch6_layout1.yaml', 'step', 1, duration=1.0, min_duration=0.2,
        clamp_forces=(8000.0, 8000.0, 8000.0, 8000.0), friction=0.25,
        expect=('stable', None), clamp_model='spring'),
    Scenario(
        'stable-contract', 'the stable scenario with a contract-only config (no operation '
        'section): the machining point from the tool positions and the removal',
        'deng2006_ch6_layout1.yaml', 'step', 1, duration=1.0, min_duration=0.2,
        clamp_forces=(8000.0, 8000.0, 8000.0, 8000.0), friction=0.25,
        expect=('stable', None), clamp_model='spring', contract_only=True,
        noise_key='stable'),
    Scenario(
        'liftoff-contract', 'the liftoff scenario with a contract-only config',
        'deng2006_ch3.yaml', 'step', 1, duration=1.5, min_duration=0.7,
        feed_per_tooth=0.15e-3, feed_step=(0.6, 0.5e-3), expect=('liftoff', 'L5'),
        contract_only=True, noise_key='liftoff'),
    Scenario(
        'clamp-drop', 'the stable scenario with hydraulic clamps: C4 loses its pressure '
        '(8000 -> 300 N) at 0.5 s, a hose failure; clamp state at 100 Hz: stable before, '
        'unstable after', 'deng2006_ch6_layout1.yaml', 'step', 1, duration=1.0,
        min_duration=0.6, clamp_forces=(8000.0, 8000.0, 8000.0, 8000.0), friction=0.25,
        clamp_ramp=ClampRamp('C4', 0.5 - 1e-6, 0.5, 300.0), clamp_rate=100.0,
        expect=('slip', 'C4')),
    Scenario(
        'stable-fe', 'the stable scenario with an elastic part (FE workpiece compliance in '
        'the truth; replayed with the predictor at MRE5), at 0.06 mm/tooth',
        'deng2006_ch6_layout1.yaml', 'step', 1, duration=1.0, min_duration=0.2,
        clamp_forces=(8000.0, 8000.0, 8000.0, 8000.0), friction=0.25, feed_per_tooth=0.06e-3,
        expect=('stable', None), clamp_model='spring', workpiece_compliance=True),
)}


def program_scenario(program: str, config: str, tools: str | None = None,
                     pass_index: int = 1, name: str | None = None, duration: float = 1.0,
                     work_offset: tuple[float, float, float] | None = None,
                     chord_tolerance: float | None = None) -> Scenario:
    """A window of pass ``pass_index`` of an NC program on the fixture ``config`` (paths):
    its first cutting move as the tool enters the part, the program's tool, spindle speed
    and feed, the config's engagement and clamp forces, on the part as the passes before
    left it; no requirement on the truth (whatever it shows is the ground truth)."""
    import pathlib
    stem = pathlib.Path(program).stem
    later = pass_index > 1
    return Scenario(
        name or f'{stem}-pass{pass_index}', f'pass {pass_index} of the NC program '
        f'{pathlib.Path(program).name} on {pathlib.Path(config).name}',
        str(pathlib.Path(config).resolve()), 'program', pass_index, duration=duration,
        min_duration=0.01, mass_from_schedule=later, whole_operation=later,
        program=str(pathlib.Path(program).resolve()),
        tools=str(pathlib.Path(tools).resolve()) if tools else None,
        work_offset=work_offset, chord_tolerance=chord_tolerance)
