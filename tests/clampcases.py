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
