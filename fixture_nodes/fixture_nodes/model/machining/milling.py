"""Mechanistic end-milling force model (linear edge-force model, Altintas, *Manufacturing
Automation*, 2nd ed., Ch. 2), with helix angle and optional radial runout.

Per axial slice dz of each flute j at immersion angle phi (measured from the cross-feed
direction towards the feed direction, clockwise seen from the spindle):

    h   = f_t sin(phi) + (r_j - r_(j-1))        chip thickness [m], >= 0 when engaged
    dFt = (Ktc h + Kte) dz,   dFr = (Krc h + Kre) dz,   dFa = (Kac h + Kae) dz

The force the tool applies to the workpiece is dFt along the flute's velocity, dFr
radially outward from the tool axis into the material and dFa along the tool axis
towards the spindle (a right-hand helix pulls the part up). Units: N, m, s, rad.
"""

from __future__ import annotations

import bisect
import dataclasses
import math

import numpy as np

from fixture_nodes.model.config import Operation, Tool


@dataclasses.dataclass(frozen=True)
class CuttingCoefficients:
    """Cutting (shear) [N/m^2] and edge [N/m] force coefficients."""

    ktc: float
    krc: float
    kac: float
    kte: float
    kre: float
    kae: float
    source: str = ''

    def as_array(self) -> np.ndarray:
        return np.array([self.ktc, self.krc, self.kac, self.kte, self.kre, self.kae])


PRESETS = {
    # Al 7075-T6, carbide end mill, 30 deg helix: Ktc 767 N/mm^2, Krc 169 N/mm^2,
    # Kac 222 N/mm^2, Kte 27.7 N/mm, Kre 26.6 N/mm, Kae 0.7 N/mm. Budak, Altintas &
    # Armarego, "Prediction of milling force coefficients from orthogonal cutting data",
    # ASME J. Manuf. Sci. Eng. 118 (1996) 216-224; also in Altintas, Manufacturing
    # Automation (2000), Ch. 2.
    'al7075_t6_carbide': CuttingCoefficients(
        767e6, 169e6, 222e6, 27.7e3, 26.6e3, 0.7e3,
        source='Budak, Altintas & Armarego 1996 (Al7075-T6, carbide)'),
    # Al 6061-T6, cemented carbide, dry: Ktc 243.77 N/mm^2, Krc 113.5 N/mm^2, Kte 7.53 N/mm,
    # Kre 7.83 N/mm; no axial coefficients reported (set to 0). Tabulated (their ref. 160) in
    # "Milling force model for aviation aluminum alloy: academic insight and perspective
    # analysis", Chinese J. Mech. Eng. 34 (2021), doi:10.1186/s10033-021-00536-9, Table 5.
    'al6061_t6_carbide': CuttingCoefficients(
        243.77e6, 113.5e6, 0.0, 7.53e3, 7.83e3, 0.0,
        source='CJME 2021 review, Table 5 (Al6061-T6, carbide, dry; no axial terms)'),
}


@dataclasses.dataclass(frozen=True)
class MillingCondition:
    """One end-milling operation (tool, kinematics, engagement)."""

    tool: Tool
    spindle_speed: float            # [rad/s]
    feed_per_tooth: float           # [m]
    radial_depth: float             # [m] a_e
    axial_depth: float              # [m] a_p
    milling_mode: str = 'down'      # 'up' or 'down'
    feed_direction: np.ndarray = dataclasses.field(
        default_factory=lambda: np.array([0.0, 1.0, 0.0]))
    tool_axis: np.ndarray = dataclasses.field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    coefficients: CuttingCoefficients = PRESETS['al7075_t6_carbide']
    runout: float = 0.0             # [m] radial offset of the tool axis
    runout_angle: float = 0.0       # [rad] its direction relative to flute 0

    @classmethod
    def from_operation(cls, operation: Operation, **overrides) -> MillingCondition:
        """From the ``operation`` section of a fixture config (missing values refused)."""
        values = dict(tool=operation.tool, spindle_speed=operation.spindle_speed,
                      feed_per_tooth=operation.feed_per_tooth,
                      radial_depth=operation.radial_depth, axial_depth=operation.axial_depth,
                      milling_mode=operation.milling_mode or 'down')
        if operation.feed_direction is not None:
            values['feed_direction'] = operation.feed_direction
        if operation.material_preset is not None:
            if operation.material_preset not in PRESETS:
                raise ValueError(f'operation.material_preset: unknown preset '
                                 f'{operation.material_preset!r} (known: {", ".join(PRESETS)})')
            values['coefficients'] = PRESETS[operation.material_preset]
        values.update({k: v for k, v in overrides.items() if v is not None})
        missing = [k for k, v in values.items() if v is None]
        if missing:
            raise ValueError(f'operation: missing {", ".join(missing)}')
        return cls(**values)

    def __post_init__(self):
        if self.radial_depth > self.tool.diameter + 1e-12:
            raise ValueError(f'radial depth {self.radial_depth * 1e3:g} mm exceeds the tool '
                             f'diameter {self.tool.diameter * 1e3:g} mm')
        if self.milling_mode not in ('up', 'down'):
            raise ValueError(f'milling mode must be up or down, got {self.milling_mode!r}')
        if abs(float(np.dot(self.feed_direction, self.tool_axis))) > 1e-9:
            raise ValueError('the feed direction must be perpendicular to the tool axis')

    @property
    def tooth_period(self) -> float:
        """[s]"""
        return 2.0 * math.pi / (self.spindle_speed * self.tool.flutes)

    @property
    def tooth_passing_frequency(self) -> float:
        """[Hz]"""
        return 1.0 / self.tooth_period

    @property
    def engagement(self) -> tuple[float, float]:
        """Entry and exit immersion angles (phi_st, phi_ex) [rad]."""
        ratio = 1.0 - 2.0 * self.radial_depth / self.tool.diameter
        sweep = math.acos(max(-1.0, min(1.0, ratio)))
        if self.milling_mode == 'up':
            return 0.0, sweep
        return math.pi - sweep, math.pi

    def frame(self) -> np.ndarray:
        """Columns: feed f, cross-feed c = a x f, tool axis a (fixture frame)."""
        a = np.asarray(self.tool_axis, dtype=float)
        f = np.asarray(self.feed_direction, dtype=float)
        return np.column_stack((f, np.cross(a, f), a))

    def machining_point_offset(self) -> np.ndarray:
        """Point M relative to the tool tip [m]: the centre of the engaged arc, at mid axial
        depth (thesis Fig. 3.5)."""
        st, ex = self.engagement
        mid = 0.5 * (st + ex)
        r = self.tool.diameter / 2.0
        local = np.array([r * math.sin(mid), r * math.cos(mid), 0.5 * self.axial_depth])
        return self.frame() @ local


def _chip(condition: MillingCondition, times: np.ndarray, slices: int):
    """Immersion phi (N, F, S) [rad], chip thickness h [m] (0 where not cutting), the
    cutting mask, slice height dz [m] and slice heights z (S,) [m]."""
    tool = condition.tool
    radius = tool.diameter / 2.0
    n_flutes = tool.flutes
    dz = condition.axial_depth / slices
    z = (np.arange(slices) + 0.5) * dz                                  # (S,)
    lag = z * math.tan(tool.helix_angle) / radius                       # helix lag [rad]
    pitch = 2.0 * math.pi / n_flutes
    flute = np.arange(n_flutes)
    offsets = condition.runout * np.cos(condition.runout_angle - flute * pitch)
    extra = offsets - np.roll(offsets, 1)                               # r_j - r_(j-1)
    phi = (condition.spindle_speed * times[:, None, None] + flute[None, :, None] * pitch
           - lag[None, None, :])                                        # (N, F, S)
    phi = np.mod(phi, 2.0 * math.pi)
    st, ex = condition.engagement
    engaged = (phi >= st) & (phi <= ex)
    h = condition.feed_per_tooth * np.sin(phi) + extra[None, :, None]
    h = np.where(engaged, np.maximum(h, 0.0), 0.0)
    cut = engaged & (h > 0.0)
    return phi, h, cut, dz, z


def milling_forces(condition: MillingCondition, times: np.ndarray, slices: int = 16,
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Force [N] and torque about the machining point [N m] that the tool applies to the
    workpiece at ``times`` [s] (t = 0: flute 0 at phi = 0 at the tool tip). (N, 3) each,
    fixture frame. ``slices`` axial slices resolve the helix."""
    times = np.asarray(times, dtype=float)
    coef = condition.coefficients
    radius = condition.tool.diameter / 2.0
    phi, h, cut, dz, z = _chip(condition, times, slices)
    ft = np.where(cut, coef.ktc * h + coef.kte, 0.0) * dz
    fr = np.where(cut, coef.krc * h + coef.kre, 0.0) * dz
    fa = np.where(cut, coef.kac * h + coef.kae, 0.0) * dz
    sin, cos = np.sin(phi), np.cos(phi)
    # Radial unit vector r = (sin phi, cos phi) and flute velocity t = (cos phi, -sin phi)
    # in (feed, cross-feed) coordinates.
    f_feed = ft * cos + fr * sin
    f_cross = -ft * sin + fr * cos
    local = np.stack((f_feed.sum(axis=(1, 2)), f_cross.sum(axis=(1, 2)),
                      fa.sum(axis=(1, 2))), axis=1)
    # Torque about M: sum of (position of slice force - M) x force.
    pos = np.stack((radius * sin, radius * cos, np.broadcast_to(z, phi.shape)), axis=-1)
    m_local = np.linalg.solve(condition.frame(), condition.machining_point_offset())
    arm = pos - m_local
    dforce = np.stack((f_feed, f_cross, fa), axis=-1)
    torque_local = np.cross(arm, dforce).sum(axis=(1, 2))
    frame = condition.frame()
    return local @ frame.T, torque_local @ frame.T


def fit_coefficients(condition: MillingCondition, times: np.ndarray, force: np.ndarray,
                     slices: int = 16) -> tuple[CuttingCoefficients, float]:
    """Cutting and edge coefficients fitted by linear least squares to a measured force.

    The force (N, 3) [N] at ``times`` [s] is linear in (Ktc, Krc, Kac, Kte, Kre, Kae) for a
    given engagement, so the model evaluated with each unit coefficient gives the columns
    of the regression (scipy.linalg.lstsq). Returns the coefficients and the relative RMS
    residual. The times must follow the same phase convention as :func:`milling_forces`
    (t = 0: flute 0 at the entry reference), e.g. from a synchronised spindle encoder.
    """
    from scipy import linalg
    force = np.asarray(force, dtype=float)
    basis = _unit_basis(condition, np.asarray(times, dtype=float), slices)
    solution, *_ = linalg.lstsq(basis, force.ravel())
    residual = float(np.linalg.norm(basis @ solution - force.ravel())
                     / max(np.linalg.norm(force.ravel()), 1e-300))
    return CuttingCoefficients(*solution, source='least-squares fit to measured forces'), \
        residual


@dataclasses.dataclass(frozen=True)
class ForceSegment:
    """A contiguous record of the measured cutting force of steady cutting.

    ``times`` [s] may have any origin (e.g. the dynamometer's stamps): the tooth phase is
    estimated by :func:`fit_measured_forces`. ``condition`` is the engagement it was cut
    with (feed direction of the pass, radial and axial depth, spindle speed); its
    coefficients are ignored. ``force`` (N, 3) [N] is the force of the tool on the
    workpiece in the fixture frame."""

    condition: MillingCondition
    times: np.ndarray
    force: np.ndarray
    pass_index: int = 0


@dataclasses.dataclass(frozen=True)
class CoefficientFit:
    """Result of :func:`fit_measured_forces`."""

    coefficients: CuttingCoefficients
    relative_residual: float       # RMS residual / RMS measured force
    shifts: np.ndarray             # [s] estimated time shift of each segment (tooth phase)
    samples: int
    condition_number: float        # of the regression matrix (scaled columns)
    passes: tuple[int, ...]


def _unit_basis(condition: MillingCondition, times: np.ndarray, slices: int) -> np.ndarray:
    """(N*3, 6): the force at ``times`` for each unit coefficient (Ktc, Krc, Kac, Kte, Kre,
    Kae); the force is linear in the six coefficients for a given engagement."""
    phi, h, cut, dz, _ = _chip(condition, np.asarray(times, dtype=float), slices)
    sin, cos = np.where(cut, np.sin(phi), 0.0), np.where(cut, np.cos(phi), 0.0)
    hc, hs = (h * cos).sum(axis=(1, 2)) * dz, (h * sin).sum(axis=(1, 2)) * dz
    c, s_ = cos.sum(axis=(1, 2)) * dz, sin.sum(axis=(1, 2)) * dz
    hh, n_cut = h.sum(axis=(1, 2)) * dz, cut.sum(axis=(1, 2)) * dz
    zero = np.zeros_like(hc)
    # Local (feed, cross-feed, axial) force of each unit coefficient, as in milling_forces.
    local = np.stack([
        np.stack((hc, -hs, zero), axis=1), np.stack((hs, hc, zero), axis=1),
        np.stack((zero, zero, hh), axis=1), np.stack((c, -s_, zero), axis=1),
        np.stack((s_, c, zero), axis=1), np.stack((zero, zero, n_cut), axis=1)])
    return (local @ condition.frame().T).reshape(6, -1).T


def estimate_tooth_shift(condition: MillingCondition, times: np.ndarray, force: np.ndarray,
                         grid: int = 24, slices: int = 16) -> tuple[float, float]:
    """Time shift tau [s] in [0, tooth period) such that the model force at times + tau
    fits the measured force best (variable projection: for each tau the six coefficients
    are the linear least-squares solution, so only the residual's dependence on tau is
    searched). A scan of ``grid`` shifts over one tooth period, then a bounded Brent
    refinement around the best. Without runout the model is periodic in the tooth period,
    so this is the whole search space. Returns (tau, relative residual)."""
    from scipy import optimize as sopt
    period = condition.tooth_period
    force = np.asarray(force, dtype=float).ravel()
    times = np.asarray(times, dtype=float) - float(times[0])
    norm = max(float(np.linalg.norm(force)), 1e-300)
    taus = np.arange(grid) * period / grid
    stacked = _unit_basis(condition, (times[None, :] + taus[:, None]).ravel(), slices)
    stacked = stacked.reshape(grid, times.size * 3, 6)

    def residual_of(basis: np.ndarray) -> float:
        sol, *_ = np.linalg.lstsq(basis, force, rcond=None)
        return float(np.linalg.norm(basis @ sol - force)) / norm

    scores = np.array([residual_of(b) for b in stacked])
    best = int(np.argmin(scores))
    step = period / grid
    res = sopt.minimize_scalar(
        lambda tau: residual_of(_unit_basis(condition, times + tau, slices)),
        bounds=(taus[best] - step, taus[best] + step), method='bounded',
        options={'xatol': period * 1e-4})
    tau, score = (float(res.x), float(res.fun)) if res.fun < scores[best] else (
        float(taus[best]), float(scores[best]))
    return tau % period, score


def fit_measured_forces(segments: list[ForceSegment], grid: int = 24,
                        slices: int = 16) -> CoefficientFit:
    """Cutting and edge coefficients by least squares from forces measured on passes
    already cut, without a spindle encoder.

    The tooth phase of every segment is estimated first (:func:`estimate_tooth_shift`,
    each segment with its own free coefficients, so a small spindle-speed error or a gap
    between segments cannot bias the others); then one linear least-squares fit of the
    six coefficients to all segments at their estimated shifts (the columns scaled to unit
    norm for the condition number). ValueError if there are no samples or the regression
    is rank deficient (e.g. an engagement that cannot separate cutting and edge terms)."""
    from scipy import linalg
    if not segments:
        raise ValueError('no measured force segments to fit')
    shifts, blocks, forces = [], [], []
    for seg in segments:
        times = np.asarray(seg.times, dtype=float)
        force = np.asarray(seg.force, dtype=float)
        if times.ndim != 1 or force.shape != (times.size, 3) or times.size < 8:
            raise ValueError(f'force segment of pass {seg.pass_index}: need (N, 3) forces '
                             f'at N >= 8 times, got {force.shape} at {times.shape}')
        if not np.all(np.isfinite(force)):
            raise ValueError(f'force segment of pass {seg.pass_index} has NaN/inf samples')
        tau, _ = estimate_tooth_shift(seg.condition, times, force, grid=grid, slices=slices)
        shifts.append(tau)
        blocks.append(_unit_basis(seg.condition, times - times[0] + tau, slices))
        forces.append(force.ravel())
    basis, target = np.vstack(blocks), np.concatenate(forces)
    scale = np.linalg.norm(basis, axis=0)
    if np.any(scale <= 0):
        raise ValueError('the measured engagement does not excite every coefficient')
    scaled = basis / scale
    sv = np.linalg.svd(scaled, compute_uv=False)
    cond_number = float(sv[0] / sv[-1]) if sv[-1] > 0 else math.inf
    if not math.isfinite(cond_number) or cond_number > 1e8:
        raise ValueError(f'coefficient regression is rank deficient (condition number '
                         f'{cond_number:.3g})')
    solution, *_ = linalg.lstsq(scaled, target)
    solution = solution / scale
    residual = float(np.linalg.norm(basis @ solution - target)
                     / max(np.linalg.norm(target), 1e-300))
    passes = tuple(sorted({int(s.pass_index) for s in segments}))
    label = ', '.join(str(p) for p in passes)
    coef = CuttingCoefficients(*solution, source=f'least-squares fit to the measured forces '
                               f'of pass{"es" if len(passes) > 1 else ""} {label}')
    return CoefficientFit(coef, residual, np.array(shifts), int(target.size // 3),
                          cond_number, passes)


def steady_cut(forces: list[np.ndarray], count: int, fraction: float = 0.8) -> list[int]:
    """Indices of the records (each (n, 3) [N]) of steady cutting, at most ``count`` of them
    spread evenly: those whose RMS force is at least ``fraction`` of the 90th percentile of
    all records' RMS. The full-engagement cut dominates a pass, so this leaves out the
    entry, the exit and air cutting without any geometry."""
    if not forces:
        return []
    rms = np.array([math.sqrt(float(np.mean(np.sum(np.asarray(f) ** 2, axis=1))))
                    for f in forces])
    keep = np.flatnonzero((rms >= fraction * np.percentile(rms, 90)) & (rms > 0))
    if keep.size == 0:
        return []
    pick = np.unique(np.linspace(0, keep.size - 1, min(keep.size, count)).round().astype(int))
    return [int(i) for i in keep[pick]]


class MachiningPointTrack:
    """The machining point M(t) of a running operation from the reported tool tip.

    M is the centre of the tool's instantaneous contact area with the workpiece (thesis
    Fig. 3.5, r_m(t) of eq. 3.9): M(t) = p(t) + ``condition.machining_point_offset()``,
    with the tool tip p(t) [m] interpolated linearly between the reported positions and
    the offset turned with the feed direction, which is taken from the tool's motion
    (its component across the tool axis; the condition's direction while the tool has not
    moved). Before the first report p is held; beyond the last one it is extrapolated with
    the last velocity for at most ``max_extrapolation`` [s], then held. Reports may run
    ahead of the queries (a replay); those older than ``keep`` [s] before the latest query
    are forgotten.
    """

    def __init__(self, condition: MillingCondition, keep: float = 1.0,
                 max_extrapolation: float = 0.05, min_travel: float = 1e-6):
        self.condition = condition
        self.keep = float(keep)
        self.max_extrapolation = float(max_extrapolation)
        self.min_travel = float(min_travel)           # [m] shorter moves keep the direction
        self.times: list[float] = []                  # [s] ascending
        self.tips: list[np.ndarray] = []              # [m]
        self.offsets: list[np.ndarray] = []           # [m] M - p after each report
        self._axis = np.asarray(condition.tool_axis, dtype=float)
        self._direction = np.asarray(condition.feed_direction, dtype=float)
        self._offset = condition.machining_point_offset()

    def __len__(self) -> int:
        return len(self.times)

    def add(self, time: float, tip: np.ndarray) -> bool:
        """Report the tool tip at ``time`` [s]; False (ignored) when it is not after the
        previous report."""
        tip = np.asarray(tip, dtype=float)
        if self.times and not time > self.times[-1]:
            return False
        if self.times:
            move = tip - self.tips[-1]
            move = move - np.dot(move, self._axis) * self._axis
            length = float(np.linalg.norm(move))
            if length > self.min_travel:
                direction = move / length
                if not np.allclose(direction, self._direction, atol=1e-9):
                    self._direction = direction
                    self._offset = dataclasses.replace(
                        self.condition, feed_direction=direction).machining_point_offset()
                    self.offsets[-1] = self._offset    # the move starts there
        self.times.append(float(time))
        self.tips.append(tip)
        self.offsets.append(self._offset)
        return True

    def at(self, times: np.ndarray) -> np.ndarray:
        """M [m] at ``times`` [s] (ascending), (N, 3); needs at least one report."""
        if not self.times:
            raise ValueError('no tool position reported yet')
        times = np.atleast_1d(np.asarray(times, dtype=float))
        first = bisect.bisect_right(self.times, times[0] - self.keep) - 1
        if first > 64:                                # forget what no query needs again
            del self.times[:first], self.tips[:first], self.offsets[:first]
        lo = max(bisect.bisect_right(self.times, times[0]) - 1, 0)
        hi = bisect.bisect_left(self.times, times[-1]) + 1
        t = np.asarray(self.times[lo:hi])
        p = np.asarray(self.tips[lo:hi]) + np.asarray(self.offsets[lo:hi])
        if len(t) == 1:
            point = np.broadcast_to(p[0], (times.size, 3)).copy()
        else:
            point = np.column_stack([np.interp(times, t, p[:, j]) for j in range(3)])
        if hi >= len(self.times) and len(self.times) > 1 and times[-1] > self.times[-1]:
            late = times > self.times[-1]
            velocity = (self.tips[-1] - self.tips[-2]) / (self.times[-1] - self.times[-2])
            ahead = np.minimum(times[late] - self.times[-1], self.max_extrapolation)
            point[late] = self.tips[-1] + self.offsets[-1] + ahead[:, None] * velocity
        return point
