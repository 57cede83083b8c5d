"""Thesis Table 5.5 on a tool path: at the middle of given passes, a truth simulation
(nonlinear contacts, FE compliance on a finer mesh) against the predictor at every material-
removal level MRE0..MRE5."""

from __future__ import annotations

import dataclasses

import numpy as np

from fixture_nodes.model import compliance
from fixture_nodes.model.machining import geometry
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.model.mechanics import dynamics
from fixture_nodes.model.mechanics.system import FixtureModel, MassState
from fixture_nodes.model.truth import sampled_input, TruthModel, TruthSettings


@dataclasses.dataclass(frozen=True)
class LevelComparison:
    """Table 5.5 of one data set: RMS acceleration at the accelerometer, measured (or
    truth) against each MRE level's prediction, at a few points of the operation."""

    rows: np.ndarray                # (P,) schedule rows of the points
    removed_fraction: np.ndarray    # (P,)
    measured_rms: np.ndarray        # (P, 3) [m/s^2] x, y, z
    predicted_rms: np.ndarray       # (P, 6, 3) [m/s^2] per MRE level
    levels: tuple = tuple(range(6))

    @property
    def error(self) -> np.ndarray:
        """(P, 6, 3) relative error of the predicted RMS [-] (Table 5.5 'Diff')."""
        return self.predicted_rms / self.measured_rms[:, None, :] - 1.0

    @property
    def mean_abs_error(self) -> np.ndarray:
        """(P, 6) mean |error| over the three axes per point and level (Fig. 5.7)."""
        return np.abs(self.error).mean(axis=2)


def predicted_acceleration(config, level: int, initial, current, workpiece_stiffness,
                           force: np.ndarray, machining_point: np.ndarray, dt: float,
                           clamp_forces=None, damping_ratio: float | None = None
                           ) -> np.ndarray:
    """(N, 3) [m/s^2] accelerometer acceleration (5.1) of the MRE ``level`` predictor for
    the force samples ``force`` (N, 3) [N] every ``dt`` [s] applied at ``machining_point``."""
    model = FixtureModel(config, clamp_forces=clamp_forces, mass_state=current,
                         mre_level=level, initial_state=initial,
                         workpiece_stiffness=workpiece_stiffness, damping_ratio=damping_ratio)
    load = model.generalized_force(force, None, machining_point)
    _, v, a = model.integrator(dt).step(load)
    sensor = config.sensors['accelerometer']
    return dynamics.accelerometer_acceleration(sensor.position,
                                               model.mass_state.center_of_mass, v, a)



def compare_levels(config, path, points: list[int], duration: float = 0.1,
                   settle: float = 0.05, dt: float = 1.0 / 12000.0, options=None,
                   truth_options=None, damping_ratio: float = 0.04, cache_dir=None,
                   seed: int = 0) -> LevelComparison:
    """MRE0..MRE5 against a truth simulation at the middle of each pass in ``points``
    (thesis Table 5.4/5.5 procedure), for a tool path of ``config``.

    At each point the truth is the nonlinear contact model (:mod:`~fixture_nodes.model.truth`,
    spring clamps, modal damping ``damping_ratio``) of the part as cut so far, with its FE
    compliance from a finer mesh (``truth_options``, default half the element size), driven
    by the mechanistic milling force of the pass (with runout) at the chip's centroid. Each
    MRE level predicts the same force's response with its own view of the part (MRE5 with
    the FE compliance of ``options``). RMS over ``duration`` [s] after ``settle`` [s].
    """
    options = options or compliance.FEOptions()
    truth_options = truth_options or dataclasses.replace(
        options, refine_size=(options.refine_size or options.patch_radius / 4) / 1.5)
    schedule = geometry.build_schedule(config, path)
    rows = []
    for p in points:
        in_pass = np.flatnonzero((schedule.pass_index == p)
                                 & np.isfinite(schedule.machining_point[:, 0]))
        if in_pass.size == 0:
            raise ValueError(f'pass {p} removes no material (or is not in the tool path)')
        rows.append(int(in_pass[in_pass.size // 2]))
    # Cut the path once more for the solids at those rows; both FE levels share them.
    _, solids = geometry.build_schedule(config, path, check_fixture=False,
                                        solids_at=frozenset([0, *rows]))
    predicted_k = compliance.compliance_schedule(config, path, schedule, rows, options,
                                                 cache_dir, solids=solids)
    truth_k = compliance.compliance_schedule(config, path, schedule, rows, truth_options,
                                             cache_dir, solids=solids)
    initial = MassState.initial(config)
    base = MillingCondition.from_operation(config.operation)
    rng = np.random.default_rng(seed)
    n = int(round((settle + duration) / dt))
    t = np.arange(n) * dt
    window = t >= settle
    measured, predicted = [], []
    for row in rows:
        seg = int(schedule.segment[row])
        direction = path.points[seg] - path.points[seg - 1]
        direction = direction / np.linalg.norm(direction)
        cond = dataclasses.replace(base, feed_direction=direction,
                                   runout=5e-6,
                                   runout_angle=float(rng.uniform(0, 2 * np.pi)))
        force, _ = milling_forces(cond, t)
        point = schedule.machining_point[row]
        current = MassState.from_schedule(schedule, row, rates_from=row)
        truth = TruthModel(config, mass_state=current,
                           settings=TruthSettings(damping_ratio=damping_ratio,
                                                  clamp_model='spring'),
                           workpiece_stiffness=truth_k.at(row))
        result = truth.simulate(dt, n, sampled_input(dt, force, None, point))
        acc = dynamics.accelerometer_acceleration(config.sensors['accelerometer'].position,
                                                  current.center_of_mass, result.velocity,
                                                  result.acceleration)
        measured.append(_rms(acc[window]))
        predicted.append([_rms(predicted_acceleration(
            config, level, initial, current, predicted_k.at(row), force, point, dt,
            damping_ratio=damping_ratio)[window]) for level in range(6)])
    return LevelComparison(np.array(rows), schedule.removed_fraction[rows],
                           np.array(measured), np.array(predicted))


def _rms(x: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean(np.square(x - x.mean(axis=0)), axis=0))
