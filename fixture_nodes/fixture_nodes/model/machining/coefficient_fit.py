"""Cutting coefficients from measured forces: least squares on the mechanistic model, with
the tooth phase estimated when no spindle encoder gives it (thesis Ch. 7 inputs)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from fixture_nodes.model.machining.milling import _chip, CuttingCoefficients, MillingCondition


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
    ktc, krc, kac, kte, kre, kae = solution
    return CuttingCoefficients(ktc, krc, kac, kte, kre, kae,
                               source='least-squares fit to measured forces'), residual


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
    ktc, krc, kac, kte, kre, kae = solution
    coef = CuttingCoefficients(ktc, krc, kac, kte, kre, kae,
                               source=f'least-squares fit to the measured forces '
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
