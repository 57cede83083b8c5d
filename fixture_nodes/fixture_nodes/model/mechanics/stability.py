"""Fixturing dynamic stability criteria (thesis Section 3.2, eq. 3.1 and 3.2).

Per contact i over a window of samples, with d(t) = [S]^T q(t) the dynamic displacement
in the contact frame and delta the static deformation (eq. 3.10):

    Delta(t) = d(t) - delta                                             (3.2)
    lift-off value = max_t Delta_z(t)  [m],   > 0 is lift-off
    slip value     = max_t sqrt((k_x Delta_x)^2 + (k_y Delta_y)^2) - mu k_z |Delta_z|  [N]

That is the ``'thesis'`` form, exactly as written. With Hertz contacts k_z delta_z = 1.5 P,
so k_z |Delta_z| is not the normal force even at rest. The ``'force'`` form uses the
actual contact forces, linearised about the static solution: N(t) = P - k_z d_z(t),
T(t) = Q - k_t d_t(t); lift-off value = -N/k_z (the normal approach left [m], > 0 when
the contact force would be tensile) and slip value = |T| - mu N. At rest it gives
|Q| - mu P, the friction reserve the static model computed.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from fixture_nodes.model.mechanics.statics import StaticSolution

STICK, SLIP, LIFTOFF = 0, 1, 2
CRITERIA = ('thesis', 'force')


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
        self.mu = np.broadcast_to(np.asarray(friction, dtype=float), (n,)).copy()
        self.static = static
        k = self.stiffness
        s = configuration
        # Per-component columns of [S], pre-scaled by the stiffness where the criterion
        # multiplies by it, so that evaluating a window is three matrix products.
        self._sz = np.ascontiguousarray(s[:, 2::3])
        self._kx_sx = np.ascontiguousarray(s[:, 0::3] * k[:, 0])
        self._ky_sy = np.ascontiguousarray(s[:, 1::3] * k[:, 1])
        if criterion == 'thesis':
            delta = static.contact_deformation
            self._offset = (k[:, 0] * delta[:, 0], k[:, 1] * delta[:, 1], delta[:, 2])
        else:   # T = Q - k d, so k d - Q = -T (the sign was +Q before: |Q + k d|)
            self._offset = (static.tangential_force[:, 0], static.tangential_force[:, 1],
                            static.normal_force / k[:, 2])

    def contact_displacement(self, motion: np.ndarray) -> np.ndarray:
        """d(t) = [S]^T q(t) (eq. 3.21): (N, n, 3) from motion q (N, 6)."""
        return (np.asarray(motion) @ self.configuration).reshape(len(motion), -1, 3)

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
        tx = q @ self._kx_sx - ox            # thesis: k_x Delta_x; force: -(T_x)
        ty = q @ self._ky_sy - oy
        dz = q @ self._sz - oz               # thesis: Delta_z; force: -N / k_z
        liftoff = dz
        kz_mu = self.mu * self.stiffness[:, 2]
        if self.criterion == 'thesis':
            slip = np.sqrt(tx * tx + ty * ty) - kz_mu * np.abs(dz)
        else:
            slip = np.sqrt(tx * tx + ty * ty) + kz_mu * dz      # |T| - mu N, N = -k_z dz
        return liftoff, slip

    def evaluate(self, motion: np.ndarray) -> Margins:
        """Worst lift-off and slip over the window of samples ``motion`` (N, 6) [m, rad]."""
        motion = np.atleast_2d(motion)
        if motion.shape[0] == 0:
            raise ValueError('empty window')
        liftoff, slip = self.values(motion)
        li, si = np.argmax(liftoff, axis=0), np.argmax(slip, axis=0)
        cols = np.arange(liftoff.shape[1])
        worst_l, worst_s = liftoff[li, cols], slip[si, cols]
        status = np.where(worst_l > 0, LIFTOFF, np.where(worst_s > 0, SLIP, STICK))
        return Margins(worst_l, worst_s, status.astype(np.uint8), li, si)
