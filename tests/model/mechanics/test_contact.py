"""Contact mechanics against textbook relations: Hertz and Mindlin contacts, the yield
force, and the element springs (thesis Ch. 3)."""

import dataclasses
import math

from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.config import Material
from fixture_nodes.model.mechanics.contact import (
    contact_radius,
    effective_modulus,
    element_stiffness,
    hertz_deformation,
    hertz_stiffness,
    mindlin_stiffness,
    tangential_compliance_factor,
    yield_force,
)

STEEL = Material('steel', 201e9, 0.296)
ALU = Material('al', 70.3e9, 0.354, 2700.0, 500e6)


def test_hertz_against_textbook_relations():
    # Sphere (R = 19.8 mm steel) on flat aluminium: delta = a^2 / R, k = 2 E* a,
    # mean pressure P / (pi a^2) = (2/3) p0 with p0 = (6 P E*^2 / pi^3 R^2)^(1/3).
    e_star = effective_modulus(ALU, STEEL)
    assert e_star == pytest.approx(1.0 / ((1 - 0.354 ** 2) / 70.3e9 + (1 - 0.296 ** 2) / 201e9))
    r, p = 0.0198, 5000.0
    a = contact_radius(p, r, e_star)
    assert hertz_deformation(p, r, e_star) == pytest.approx(a * a / r, rel=1e-12)
    assert hertz_stiffness(p, r, e_star) == pytest.approx(2.0 * e_star * a, rel=1e-12)
    p0 = (6 * p * e_star ** 2 / (math.pi ** 3 * r ** 2)) ** (1 / 3)
    assert p / (math.pi * a * a) == pytest.approx(2 / 3 * p0, rel=1e-12)
    # Stiffness is the derivative of the load-deflection curve.
    dp = 1e-3
    slope = 2 * dp / (hertz_deformation(p + dp, r, e_star) - hertz_deformation(p - dp, r, e_star))
    assert hertz_stiffness(p, r, e_star) == pytest.approx(slope, rel=1e-6)


def test_mindlin_identical_materials():
    # For identical bodies k_t = 8 a G / (2 (2 - nu)) = 4 G a / (2 - nu) (Johnson 1985, 7.2).
    g = tangential_compliance_factor(STEEL, STEEL)
    e_star = effective_modulus(STEEL, STEEL)
    a = contact_radius(1000.0, 0.01, e_star)
    kt = mindlin_stiffness(1000.0, 0.01, e_star, g)
    assert kt == pytest.approx(4 * STEEL.shear_modulus * a / (2 - STEEL.poisson_ratio))


def test_yield_force_is_where_mean_pressure_reaches_yield():
    e_star = effective_modulus(ALU, STEEL)
    p = yield_force(ALU.yield_strength, 0.0198, e_star)
    a = contact_radius(p, 0.0198, e_star)
    assert p / (math.pi * a * a) == pytest.approx(ALU.yield_strength, rel=1e-12)


def test_element_stiffness_short_and_long(ch3):
    t = ch3.element_types['standard']
    d, length = t.body.diameter, t.body.length
    g, e = t.material.shear_modulus, t.material.youngs_modulus
    area = math.pi * d * d / 4
    k = element_stiffness(t)                          # l/d = 0.75: short (shear)
    assert_allclose(k, [3 * g * area / (4 * length)] * 2 + [e * area / length])
    long = dataclasses.replace(t, body=dataclasses.replace(t.body, length=4 * d))
    kl = element_stiffness(long)
    assert kl[0] == pytest.approx(3 * e * math.pi * d ** 4 / 64 / (4 * d) ** 3)
