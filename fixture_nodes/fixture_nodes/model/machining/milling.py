"""Mechanistic end-milling force model (linear edge-force model, Altintas, *Manufacturing
Automation*, 2nd ed., Ch. 2), with helix angle and optional radial runout.

Per axial slice dz of each flute j at immersion angle phi (measured from the cross-feed
direction towards the feed direction, clockwise seen from the spindle):

    h   = f_t sin(phi) + (r_j - r_(j-1))        chip thickness [m], >= 0 when engaged
    dFt = (Ktc h + Kte) dz,   dFr = (Krc h + Kre) dz,   dFa = (Kac h + Kae) dz

The force the tool applies to the workpiece is dFt along the flute's velocity, dFr
radially outward from the tool axis into the material and dFa along the tool axis
towards the spindle (a right-hand helix pulls the part up). Units: N, m, s, rad."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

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
        values: dict[str, Any] = dict(
            tool=operation.tool, spindle_speed=operation.spindle_speed,
            feed_per_tooth=operation.feed_per_tooth, radial_depth=operation.radial_depth,
            axial_depth=operation.axial_depth, milling_mode=operation.milling_mode or 'down')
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
        return self.frame() @ local     # the same as machining_point.arc_centre_offset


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
