"""Contact mechanics of a spherical fixture tip on the workpiece (thesis Sections 3.4.1-3.4.5).

Hertz for the normal direction, Mindlin for the tangential one, cantilever formulae for
the fixture element, and the composite series stiffness. SI units: N, m, Pa.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from fixture_nodes.model.config import ElementType, FixtureConfig, Material


def effective_modulus(workpiece: Material, element: Material) -> float:
    """E* [Pa]: 1/E* = (1 - nu_w^2)/E_w + (1 - nu_f^2)/E_f (below eq. 3.10)."""
    return 1.0 / ((1.0 - workpiece.poisson_ratio ** 2) / workpiece.youngs_modulus
                  + (1.0 - element.poisson_ratio ** 2) / element.youngs_modulus)


def relative_radius(surface_radius: float, tip_radius: float) -> float:
    """R [m] = (1/R_w + 1/R_f)^-1; a flat workpiece surface has R_w = inf."""
    return 1.0 / (1.0 / surface_radius + 1.0 / tip_radius)


def tangential_compliance_factor(workpiece: Material, element: Material) -> float:
    """(2 - nu_w)/G_w + (2 - nu_f)/G_f [1/Pa], the Mindlin factor of eq. 3.10."""
    return ((2.0 - workpiece.poisson_ratio) / workpiece.shear_modulus
            + (2.0 - element.poisson_ratio) / element.shear_modulus)


def contact_radius(normal_force, radius: float | np.ndarray, modulus: float | np.ndarray):
    """a [m] = (3 P R / 4 E*)^(1/3), the radius of the contact region (below eq. 3.10)."""
    return np.cbrt(0.75 * np.asarray(normal_force, dtype=float) * radius / modulus)


def hertz_deformation(normal_force, radius: float | np.ndarray,
                      modulus: float | np.ndarray):
    """Normal approach delta_z [m] = [9 P^2 / (16 R E*^2)]^(1/3) (eq. 3.10)."""
    p = np.asarray(normal_force, dtype=float)
    return np.cbrt(9.0 * p * p / (16.0 * radius * modulus ** 2))


def hertz_stiffness(normal_force, radius: float | np.ndarray, modulus: float | np.ndarray):
    """k_zc [N/m] = dP/d(delta_z) = 1.5 (16 R E*^2 / 9)^(1/3) P^(1/3) (eq. 3.28)."""
    p = np.asarray(normal_force, dtype=float)
    return 1.5 * np.cbrt(16.0 * radius * modulus ** 2 / 9.0) * np.cbrt(p)


def mindlin_stiffness(normal_force, radius: float | np.ndarray, modulus: float | np.ndarray,
                      compliance_factor: float | np.ndarray):
    """k_xc = k_yc [N/m] = 8 a / [(2 - nu_w)/G_w + (2 - nu_f)/G_f] (eq. 3.28)."""
    return 8.0 * contact_radius(normal_force, radius, modulus) / compliance_factor


def yield_force(yield_strength: float, radius: float, modulus: float) -> float:
    """Largest normal force [N] with P <= S_y pi a^2 (eq. 3.18).

    With a^2 = (3 P R / 4 E*)^(2/3) the constraint is P^(1/3) <= S_y pi (3R/4E*)^(2/3),
    so it is the simple bound P <= (S_y pi)^3 (3R / 4E*)^2.
    """
    return (yield_strength * math.pi) ** 3 * (0.75 * radius / modulus) ** 2


def element_stiffness(element_type: ElementType) -> np.ndarray:
    """(k_xf, k_yf, k_zf) [N/m] of a cylindrical fixture element as a cantilever (eq. 3.29).

    Bending: 3 E I / l^3 for a long element (l/d >= 3), 3 G A / (4 l) for a short one;
    axial: E A / l. I is the area moment pi d^4 / 64 (the thesis says "polar moment";
    bending of a round bar uses the area moment, half the polar one).
    """
    body, material = element_type.body, element_type.material
    d, length = body.diameter, body.length
    area = math.pi * d * d / 4.0
    if length / d >= 3.0:
        bending = 3.0 * material.youngs_modulus * (math.pi * d ** 4 / 64.0) / length ** 3
    else:
        bending = 3.0 * material.shear_modulus * area / (4.0 * length)
    axial = material.youngs_modulus * area / length
    return np.array([bending, bending, axial])


def composite_stiffness(*stiffnesses) -> np.ndarray:
    """Series combination k = [1/k_f + 1/k_c + 1/k_w]^-1 (eq. 3.27); inf terms drop out."""
    compliance = sum(1.0 / np.asarray(k, dtype=float) for k in stiffnesses)
    return np.asarray(1.0 / compliance)


@dataclasses.dataclass(frozen=True)
class ContactLaw:
    """Per-contact constants of the force-deformation laws, arrays over the L+C contacts."""

    radius: np.ndarray             # R [m], relative curvature radius
    modulus: np.ndarray            # E* [Pa]
    compliance_factor: np.ndarray  # Mindlin factor [1/Pa]
    element: np.ndarray            # (n, 3) k_xf, k_yf, k_zf [N/m]
    yield_force: np.ndarray        # [N] largest normal force before yield (inf: no limit)

    @classmethod
    def from_config(cls, config: FixtureConfig) -> ContactLaw:
        wp = config.workpiece.material
        radius, modulus, factor, element, limit = [], [], [], [], []
        for e in config.elements:
            r = relative_radius(e.surface_radius, e.type.tip_radius)
            m = effective_modulus(wp, e.type.material)
            radius.append(r)
            modulus.append(m)
            factor.append(tangential_compliance_factor(wp, e.type.material))
            element.append(element_stiffness(e.type))
            limit.append(yield_force(wp.yield_strength, r, m) if wp.yield_strength
                         else math.inf)
        return cls(np.array(radius), np.array(modulus), np.array(factor), np.array(element),
                   np.array(limit))

    def normal_deformation(self, normal_force) -> np.ndarray:
        """Hertz approach of every contact [m] (eq. 3.10)."""
        return hertz_deformation(np.maximum(normal_force, 0.0), self.radius, self.modulus)

    def contact_stiffness(self, normal_force) -> np.ndarray:
        """(n, 3) k_xc, k_yc, k_zc [N/m] at the given normal forces (eq. 3.28)."""
        p = np.maximum(np.asarray(normal_force, dtype=float), 0.0)
        kt = mindlin_stiffness(p, self.radius, self.modulus, self.compliance_factor)
        kn = hertz_stiffness(p, self.radius, self.modulus)
        return np.column_stack((kt, kt, kn))

    def stiffness(self, normal_force, workpiece=math.inf) -> np.ndarray:
        """(n, 3) composite local stiffness k_x, k_y, k_z [N/m] (eq. 3.27).

        ``workpiece`` is k_w [N/m] (scalar or (n, 3)); infinite for a rigid workpiece
        until the FE compliance supplies it. For a rigid workpiece the same numbers in a
        third of the numpy calls (the clamp planner derives it per evaluation): the
        force-independent factors kept, both cube roots in one call, 1/inf = 0 left out of
        the series sum.
        """
        if np.ndim(workpiece) or not workpiece == math.inf:
            return composite_stiffness(self.element, self.contact_stiffness(normal_force),
                                       workpiece)
        p = np.maximum(np.asarray(normal_force, dtype=float), 0.0)
        element_compliance, hertz_factor = self._stiffness_factors
        roots = np.empty((2, p.size))
        roots[0] = 0.75 * p * self.radius / self.modulus     # a^3 (contact_radius)
        roots[1] = p
        np.cbrt(roots, out=roots)
        contact = np.empty((p.size, 3))
        contact[:, 0] = 8.0 * roots[0] / self.compliance_factor   # mindlin_stiffness
        contact[:, 1] = contact[:, 0]
        contact[:, 2] = hertz_factor * roots[1]                   # hertz_stiffness
        return 1.0 / (element_compliance + 1.0 / contact)

    @functools.cached_property
    def _stiffness_factors(self) -> tuple[np.ndarray, np.ndarray]:
        """1 / k_f (n, 3) [m/N] and 1.5 (16 R E*^2 / 9)^(1/3) of hertz_stiffness."""
        return (1.0 / np.asarray(self.element, dtype=float),
                1.5 * np.cbrt(16.0 * self.radius * self.modulus ** 2 / 9.0))
