"""Random clamp planning cases shared by the optimality test
(tests/model/clamping/test_optimality.py) and bench/bench_clamps.py: the first pass of the
Chapter 3 (two clamps, 1-10 kN) and Chapter 7 (three clamps, 1-6 kN) fixtures, light to
heavy cuts (feed per tooth 0.005-0.15 mm, log-uniform), four spindle speeds, undamped as
the configs (the thesis's model: the stable set is islands between resonance bands) or
with 2 % or 4 % modal damping."""

import dataclasses
import math
import pathlib

import numpy as np

from fixture_nodes.model.clamping import ClampProblem, pass_load, PassLoad
from fixture_nodes.model.config import FixtureConfig, load_config
from fixture_nodes.model.machining.milling import MillingCondition

CONFIG_DIR = pathlib.Path(__file__).resolve().parents[1] / 'fixture_nodes' / 'config'
SPEEDS = (1500.0, 2500.0, 4000.0, 6500.0)      # [rev/min]
DAMPING = (0.0, 0.0, 0.02, 0.04)
FEEDS = (5e-6, 1.5e-4)                          # [m/tooth]
SEED = 2026


@dataclasses.dataclass(frozen=True)
class Case:
    label: str
    config: FixtureConfig
    load: PassLoad
    damping_ratio: float

    def problem(self) -> ClampProblem:
        """A fresh problem (an empty evaluation cache) over the clamps' force ranges."""
        lo = np.array([e.force_range[0] for e in self.config.clamps])
        hi = np.array([e.force_range[1] for e in self.config.clamps])
        return ClampProblem(self.config, self.load, lo, hi, damping_ratio=self.damping_ratio)


def random_cases(count: int = 20, seed: int = SEED) -> list[Case]:
    """``count`` cases, alternately Ch. 3 and Ch. 7, from a seeded generator."""
    rng = np.random.default_rng(seed)
    configs = {name: load_config(CONFIG_DIR / f'deng2006_{name}.yaml') for name in ('ch3', 'ch7')}
    cases = []
    for i in range(count):
        name = ('ch3', 'ch7')[i % 2]
        feed = float(np.exp(rng.uniform(*np.log(FEEDS))))
        rpm = float(rng.choice(SPEEDS))
        zeta = float(rng.choice(DAMPING))
        config = configs[name]
        condition = MillingCondition.from_operation(
            config.operation, feed_per_tooth=feed, spindle_speed=rpm * 2.0 * math.pi / 60.0)
        cases.append(Case(f'{name} {feed * 1e3:.4f} mm/tooth {rpm:.0f} rpm zeta {zeta:g}',
                          config, pass_load(config, condition, 1), zeta))
    return cases


REFERENCES = pathlib.Path(__file__).resolve().parent / 'data' / 'clamp_references.json'


def reference(index: int, grid: dict[int, int]) -> dict:
    """The references of case ``index``: the least-norm stable point of the dense grid
    (``grid[n]`` points per clamp) and the best of PSO with many particles, each with its
    forces [N] and norm [N] (None when it found no stable point)."""
    import itertools

    from fixture_nodes.model.clamping import particle_swarm
    case = random_cases(max(index + 1, 20))[index]
    problem = case.problem()
    n = problem.lower.size
    axes = [np.linspace(lo, hi, grid[n]) for lo, hi in zip(problem.lower, problem.upper,
                                                          strict=True)]
    points = np.array(list(itertools.product(*axes)))
    norms = np.linalg.norm(points, axis=1)
    best_grid = next((points[j] for j in np.argsort(norms)
                      if problem.evaluate(points[j]).feasible), None)
    swarm = particle_swarm(case.problem(), seed=index, particles=50, iterations=40,
                           patience=10)

    def entry(forces):
        return None if forces is None else {'forces': [float(f) for f in forces],
                                             'norm': float(np.linalg.norm(forces))}
    return {'label': case.label, 'grid': entry(best_grid),
            'pso': entry(swarm.forces if swarm.feasible else None)}


if __name__ == '__main__':      # python tests/clampcases.py: writes REFERENCES (minutes)
    import json
    import multiprocessing
    import sys
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
    from functools import partial
    grid = {2: 41, 3: 21}
    with multiprocessing.Pool(2) as pool:
        refs = pool.map(partial(reference, grid=grid), range(20))
    REFERENCES.parent.mkdir(exist_ok=True)
    REFERENCES.write_text(json.dumps({'grid_points_per_clamp': grid, 'cases': refs},
                                     indent=1) + '\n')
    print(f'wrote {REFERENCES}')
