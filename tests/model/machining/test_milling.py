"""Milling forces: the mean force against the closed-form integral of the edge-force
model, helix invariance, runout."""

import dataclasses
import math

import numpy as np
from numpy.testing import assert_allclose

from fixture_nodes.model.machining.milling import (
    CuttingCoefficients,
    milling_forces,
    MillingCondition,
)


def _tool(helix=0.0, flutes=4):
    from fixture_nodes.model.config import Tool
    return Tool('t', 0.0254, 0.05, 0.0, flutes, helix)


def test_mean_milling_force_closed_form():
    """Mean force over a tooth period against the integrals of the linear edge-force model
    (Altintas 2000, eq. 2.33): zero helix, down milling, half immersion."""
    coef = CuttingCoefficients(700e6, 200e6, 150e6, 20e3, 15e3, 1e3)
    cond = MillingCondition(_tool(), 300.0, 1e-4, 0.0127, 0.004, 'down',
                            np.array([1.0, 0, 0]), coefficients=coef)
    t = np.arange(20000) * cond.tooth_period * 4 / 20000
    force, _ = milling_forces(cond, t, slices=1)
    st, ex = cond.engagement
    n, ap, ft = 4, 0.004, 1e-4

    def integral(fn):
        return fn(ex) - fn(st)
    s_sc = integral(lambda p: np.sin(p) ** 2 / 2)                   # int sin cos
    s_ss = integral(lambda p: p / 2 - np.sin(2 * p) / 4)            # int sin^2
    s_c, s_s = integral(np.sin), integral(lambda p: -np.cos(p))     # int cos, int sin
    k = n * ap / (2 * np.pi)
    feed = k * (coef.ktc * ft * s_sc + coef.kte * s_c + coef.krc * ft * s_ss + coef.kre * s_s)
    cross = k * (-coef.ktc * ft * s_ss - coef.kte * s_s + coef.krc * ft * s_sc + coef.kre * s_c)
    axial = k * (coef.kac * ft * (-integral(np.cos)) + coef.kae * (ex - st))
    mean = force.mean(axis=0)
    frame = cond.frame()
    assert_allclose(frame.T @ mean, [feed, cross, axial], rtol=2e-3)


def test_helix_does_not_change_the_mean_force():
    base = MillingCondition(_tool(0.0), 300.0, 1e-4, 0.0127, 0.005)
    helix = dataclasses.replace(base, tool=_tool(math.radians(30)))
    t = np.arange(8000) * base.tooth_period * 4 / 8000
    assert_allclose(milling_forces(helix, t, 32)[0].mean(axis=0),
                    milling_forces(base, t, 32)[0].mean(axis=0), rtol=1e-3, atol=1e-3)


def test_runout_makes_flutes_unequal():
    base = MillingCondition(_tool(), 300.0, 1e-4, 0.0254, 0.005, 'up')
    run = dataclasses.replace(base, runout=20e-6)
    t = np.arange(4000) * base.tooth_period * 4 / 4000
    f0 = np.linalg.norm(milling_forces(base, t)[0], axis=1).reshape(4, -1).max(axis=1)
    f1 = np.linalg.norm(milling_forces(run, t)[0], axis=1).reshape(4, -1).max(axis=1)
    assert np.ptp(f0) < 1e-6 * f0.max() < np.ptp(f1)
