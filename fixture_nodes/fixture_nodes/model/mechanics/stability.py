"""Fixturing dynamic stability criteria (thesis Section 3.2, eq. 3.1 and 3.2).

Per contact i over a window of samples, with d(t) = [S]^T q(t) the dynamic displacement
in the contact frame and delta the static deformation (eq. 3.10):

    Delta(t) = d(t) - delta                                             (3.2)
    lift-off value = max_t Delta_z(t)  [m],   > 0 is lift-off
    slip value     = max_t sqrt((k_x Delta_x)^2 + (k_y Delta_y)^2) - mu k_z |Delta_z|  [N]

Three forms (:data:`CRITERIA`, ``model.criterion`` in the config):

- ``'thesis'``: eq. 3.1 exactly as written. With Hertz contacts k_z delta_z = 1.5 P, so
  k_z |Delta_z| is not the normal force even at rest: a contact on the friction cone
  (|Q| = mu P) keeps a reserve of about 0.5 mu P, and the slip term grows again once
  Delta_z > 0 (|Delta_z|).
- ``'force'``: the actual contact forces, linearised about the static solution:
  N(t) = P - k_z d_z(t), T(t) = Q - k_t d_t(t); lift-off value = -N/k_z (the normal
  approach left [m], > 0 when the contact force would be tensile), slip value
  |T| - mu N. At rest it gives |Q| - mu P, the friction reserve the static model computed.
  With Hertz contacts it opens at d_z = P / k_z = 2/3 delta_z (element spring aside).
- ``'hertz'``: the normal force of the nonlinear Hertz contact (eq. 3.10) in series with
  the element (and workpiece) springs, exact for any d_z while in contact: the approach
  left u = u_0 - d_z with u_0 = delta_z + P e (e the linear series compliance) gives
  N from delta_z (N/P)^(2/3) + N e = u, i.e. N = P (1 - d_z / delta_z)^(3/2) for a rigid
  element; N = 0 once u <= 0. Lift-off value = d_z - u_0 [m] (lift-off exactly where the
  nonlinear contact opens), slip value |T| - mu N with the tangential force linear as in
  the force form (T = Q - k_t d_t, the Mindlin stiffness at the static load).

The series compliance e is what the composite stiffness k_z (3.27) has besides the Hertz
tangent 1.5 P / delta_z (3.28), so every form needs only the static solution and the
composite stiffness.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any

import numpy as np

from fixture_nodes.model.config import CRITERIA as _CRITERIA
from fixture_nodes.model.mechanics.statics import StaticSolution

STICK, SLIP, LIFTOFF = 0, 1, 2
CRITERIA = _CRITERIA      # the forms, the config's model.criterion
NEWTON_STEPS = 4           # exact normal force: relative error < 1e-12 with e P <~ 0.2 u


@dataclasses.dataclass(frozen=True)
class Margins:
    """Worst values over one window, per contact (config order)."""

    liftoff: np.ndarray     # (n,) [m] > 0: lift-off
    slip: np.ndarray        # (n,) [N] > 0: macro-slip
    status: np.ndarray      # (n,) worst state: STICK, SLIP or LIFTOFF
    liftoff_index: np.ndarray  # (n,) sample index of the worst lift-off value
    slip_index: np.ndarray     # (n,) sample index of the worst slip value

    @property
    def stable(self) -> bool:
        return bool(np.all(self.status == STICK))


class StabilityCriteria:
    """Evaluates eq. 3.1 for windows of workpiece motion, for one static solution."""

    def __init__(self, configuration: np.ndarray, static: StaticSolution,
                 stiffness: np.ndarray, friction, criterion: str = 'thesis'):
        if criterion not in CRITERIA:
            raise ValueError(f'criterion must be one of {", ".join(CRITERIA)}, got {criterion!r}')
        n = configuration.shape[1] // 3
        self.criterion = criterion
        self.configuration = configuration          # [S] 6 x 3n, about the current CG
        self.stiffness = np.asarray(stiffness, dtype=float)   # (n, 3) composite
        mu = np.asarray(friction, dtype=float)
        self.mu = np.full(n, float(mu)) if mu.ndim == 0 else np.broadcast_to(mu, (n,)).copy()
        self.static = static
        k = self.stiffness
        s = configuration
        # The columns of [S] per component, pre-scaled by the stiffness where the criterion
        # multiplies by it (k_x S_x, k_y S_y, S_z), side by side: the compiled kernels'
        # projection (6, 3n); :meth:`values` takes each as a contiguous matrix.
        self._projection = np.empty((6, 3 * n))
        np.multiply(s[:, 0::3], k[:, 0], out=self._projection[:, :n])
        np.multiply(s[:, 1::3], k[:, 1], out=self._projection[:, n:2 * n])
        self._projection[:, 2 * n:] = s[:, 2::3]
        self._worst: Any = None   # the compiled evaluation (numba), loaded on first use
        self._windows: Any = None
        self._code = 0
        # The kernels' params rows (o_x, o_y, o_z, mu k_z, mu, P, delta_z, P e), filled in
        # place; the offsets and the Hertz terms are views of them for the thesis's form.
        self._params = params = np.empty((8, n))
        np.multiply(self.mu, k[:, 2], out=params[3])
        params[4] = self.mu
        if criterion == 'thesis':
            delta = static.contact_deformation
            np.multiply(k[:, 0], delta[:, 0], out=params[0])
            np.multiply(k[:, 1], delta[:, 1], out=params[1])
            params[2] = delta[:, 2]
            params[5:] = ((0.0,), (1.0,), (0.0,))
            self._offset = (params[0], params[1], params[2])
            self._hertz = (params[5], params[6], params[7])
            return
        self._hertz = (np.zeros(n), np.ones(n), np.zeros(n))
        if criterion == 'force':     # T = Q - k d, so k d - Q = -T; d_z - P/k_z = -N/k_z
            self._offset = (static.tangential_force[:, 0], static.tangential_force[:, 1],
                            static.normal_force / k[:, 2])
        else:
            p = static.normal_force
            delta_z = static.contact_deformation[:, 2]
            with np.errstate(divide='ignore', invalid='ignore'):
                hertz_tangent = np.where(p > 0, 1.5 * p / delta_z, np.inf)
                series = np.maximum(1.0 / k[:, 2] - 1.0 / hertz_tangent, 0.0)   # e [m/N]
            series = np.where(np.isfinite(series), series, 0.0)
            self._hertz = (p, delta_z, p * series)      # P, delta_z, P e [m]
            self.approach = delta_z + p * series        # u_0 [m]
            self._offset = (static.tangential_force[:, 0], static.tangential_force[:, 1],
                            self.approach)
        for row, value in zip((0, 1, 2, 5, 6, 7), (*self._offset, *self._hertz), strict=True):
            params[row] = value

    @functools.cached_property
    def _kx_sx(self) -> np.ndarray:
        return np.ascontiguousarray(self._projection[:, :self.mu.size])

    @functools.cached_property
    def _ky_sy(self) -> np.ndarray:
        return np.ascontiguousarray(self._projection[:, self.mu.size:2 * self.mu.size])

    @functools.cached_property
    def _sz(self) -> np.ndarray:
        return np.ascontiguousarray(self._projection[:, 2 * self.mu.size:])

    def compiled_form(self) -> tuple[np.ndarray, np.ndarray, int]:
        """(projection (6, 3n), params (8, n), criterion code): the criteria as the
        compiled kernels take them (:func:`kernels.worst_margins`, :func:`kernels.predict`).
        """
        if self._worst is None:
            from fixture_nodes.model.mechanics import kernels
            self._worst = kernels.worst_margins
            self._windows = kernels.window_margins
            self._code = {'thesis': kernels.THESIS, 'force': kernels.FORCE,
                          'hertz': kernels.HERTZ}[self.criterion]
        return self._projection, self._params, self._code

    def window_margins(self, motion: np.ndarray, stamps: np.ndarray, window: int,
                       half: int = 0) -> tuple[np.ndarray, ...]:
        """The worst values of each run of consecutive samples in one window of data time
        (sample k in window (stamps[k] + half) // window, stamps and window [ns]), in one
        compiled pass (:func:`kernels.window_margins`): (window (S,), first row (S,),
        last row (S,), worst (S, 2, n) lift-off [m] and slip [N], their rows (S, 2, n)),
        the maxima and first rows of :meth:`values` (a NaN is the worst value)."""
        projection, params, code = self.compiled_form()
        stamps = np.asarray(stamps, dtype=np.int64)
        runs = int((stamps[-1] + half) // window - (stamps[0] + half) // window) + 1
        n = params.shape[1]
        segment, first, last = (np.empty(runs, dtype=np.int64) for _ in range(3))
        worst, index = np.empty((runs, 2, n)), np.empty((runs, 2, n), dtype=np.int64)
        count = self._windows(np.asarray(motion, dtype=float), stamps, half, window,
                              projection, params, code, NEWTON_STEPS, segment, first, last,
                              worst, index)
        return segment[:count], first[:count], last[:count], worst[:count], index[:count]

    def contact_displacement(self, motion: np.ndarray) -> np.ndarray:
        """d(t) = [S]^T q(t) (eq. 3.21): (N, n, 3) from motion q (N, 6)."""
        return (np.asarray(motion) @ self.configuration).reshape(len(motion), -1, 3)

    def normal_force(self, motion: np.ndarray) -> np.ndarray:
        """(N, n) contact normal force [N] the form assumes: P - k_z d_z (thesis, force
        forms: the linearised force; 'thesis' itself uses k_z |Delta_z| instead) or the
        exact Hertz force ('hertz')."""
        d_z = np.asarray(motion, dtype=float) @ self._sz
        if self.criterion == 'hertz':
            return self._hertz_force(d_z)
        return self.static.normal_force - self.stiffness[:, 2] * d_z

    def _hertz_force(self, d_z: np.ndarray) -> np.ndarray:
        """N [N] with delta_z s^2 + P e s^3 = u_0 - d_z, s = (N / P)^(1/3) (Newton from the
        Hertz-only root, above the root of this convex cubic: monotone)."""
        p, delta_z, pe = self._hertz
        u = self.approach - d_z
        with np.errstate(divide='ignore', invalid='ignore'):
            s = np.sqrt(np.maximum(u, 0.0) / delta_z)
            for _ in range(NEWTON_STEPS):
                s = s - (s * s * (delta_z + pe * s) - u) / (s * (2.0 * delta_z + 3.0 * pe * s))
        return np.where((u > 0) & (p > 0), p * np.nan_to_num(s) ** 3, 0.0)

    def contact_forces(self, motion: np.ndarray) -> np.ndarray:
        """The contact forces linearised about the static solution (the force form):
        (Q_x - k_x d_x, Q_y - k_y d_y, P - k_z d_z) per contact, (N, n, 3) [N] in the
        contact frames, for motion q (N, 6). A negative normal force is lift-off."""
        d = self.contact_displacement(np.atleast_2d(motion))
        static = np.column_stack((self.static.tangential_force, self.static.normal_force))
        return static - self.stiffness * d

    def values(self, motion: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Lift-off [m] and slip [N] expressions at every sample: two (N, n) arrays."""
        q = np.asarray(motion, dtype=float)
        ox, oy, oz = self._offset
        tx = q @ self._kx_sx - ox            # thesis: k_x Delta_x; force, hertz: -T_x
        ty = q @ self._ky_sy - oy
        dz = q @ self._sz - oz               # thesis: Delta_z; force: -N / k_z; hertz: -u
        liftoff = dz
        if self.criterion == 'thesis':
            slip = np.sqrt(tx * tx + ty * ty) - self.mu * self.stiffness[:, 2] * np.abs(dz)
        elif self.criterion == 'force':
            slip = np.sqrt(tx * tx + ty * ty) + self.mu * self.stiffness[:, 2] * dz
        else:
            slip = np.sqrt(tx * tx + ty * ty) - self.mu * self._hertz_force(dz + oz)
        return liftoff, slip

    def evaluate(self, motion: np.ndarray, compiled: bool = True) -> Margins:
        """Worst lift-off and slip over the window of samples ``motion`` (N, 6) [m, rad].

        ``compiled`` runs the maxima in one compiled pass (:mod:`kernels`); False takes
        them from :meth:`values` (numpy), the same numbers to rounding.
        """
        motion = np.atleast_2d(motion)
        if motion.shape[0] == 0:
            raise ValueError('empty window')
        if motion.shape[1] != 6:
            raise ValueError(f'motion is (N, 6) q, got {motion.shape}')
        if compiled:
            self.compiled_form()
            n = self.mu.size
            worst, index = np.empty((2, n)), np.empty((2, n), dtype=np.int64)
            status = np.empty(n, dtype=np.uint8)
            self._worst(np.asarray(motion, dtype=float) @ self._projection, self._params,
                        self._code, NEWTON_STEPS, worst, index, status)
            return Margins(worst[0], worst[1], status, index[0], index[1])
        liftoff, slip = self.values(motion)
        li, si = np.argmax(liftoff, axis=0), np.argmax(slip, axis=0)
        cols = np.arange(liftoff.shape[1])
        worst_l, worst_s = liftoff[li, cols], slip[si, cols]
        # A NaN value (a diverged prediction) is never a stick: not (value <= 0).
        status = np.where(~(worst_l <= 0), LIFTOFF, np.where(~(worst_s <= 0), SLIP, STICK))
        return Margins(worst_l, worst_s, status.astype(np.uint8), li, si)
