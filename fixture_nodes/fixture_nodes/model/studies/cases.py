"""One study case: its config rebuilt with the factor levels, the slot cut pass by pass, and
the worst lift-off and macro-slip over the operation (thesis Ch. 6)."""

from __future__ import annotations

from collections.abc import Mapping
import copy
import dataclasses
import math
from typing import Any

import numpy as np

from fixture_nodes.model.config import FixtureConfig, parse_config
from fixture_nodes.model.machining.milling import milling_forces
from fixture_nodes.model.mechanics.statics import StaticModelError
from fixture_nodes.model.mechanics.system import FixtureModel
from fixture_nodes.model.studies.factors import factor
from fixture_nodes.model.studies.loads import pass_loadings
from fixture_nodes.model.studies.spec import StudyError, StudySettings


def _describe(case: Mapping[str, Any]) -> str:
    return ', '.join(f'{k} {v}' for k, v in case.items())


def case_config(case: Mapping[str, Any], settings: StudySettings
                ) -> tuple[FixtureConfig, dict]:
    """The config of ``case`` and its FixtureModel options. StudyError / ConfigError name
    the factor or config key that is wrong."""
    level = case.get('layout')
    if level is not None and level not in settings.layouts:
        raise StudyError(f"layout {level!r} is not in the spec's layouts")
    doc = copy.deepcopy(settings.layouts[level])
    options = {}
    for name, value in case.items():
        f = factor(name)
        if f.name == 'layout':
            continue
        try:
            value = f.check(value)
        except ValueError as exc:
            raise StudyError(f'{f.name}: {exc}') from None
        if f.model_option:
            options[f.model_option] = value
        elif f.apply is not None:
            f.apply(doc, value)
    config = parse_config(doc, source=settings.layout_sources[level])
    return config, options


@dataclasses.dataclass
class CaseResult:
    """Worst values of one case over the operation, per contact (config order)."""

    case: dict
    names: list[str]
    liftoff: np.ndarray         # (n,) [m] worst lift-off value (> 0: lift-off)
    slip: np.ndarray            # (n,) [N] worst macro-slip value (> 0: slip)
    liftoff_pass: np.ndarray    # (n,) pass where the worst lift-off value occurs
    slip_pass: np.ndarray       # (n,) pass where the worst slip value occurs
    passes: np.ndarray          # (m,) evaluated passes
    pass_liftoff: np.ndarray    # (m,) worst lift-off over the contacts per pass [m]
    pass_slip: np.ndarray       # (m,) worst slip over the contacts per pass [N]
    lowest_frequency: float     # [Hz] first natural frequency at the first evaluated pass
    error: str = ''             # the static model's failure, if any

    @property
    def worst_liftoff(self) -> float:
        return float(self.liftoff.max()) if self.liftoff.size else math.inf

    @property
    def worst_slip(self) -> float:
        return float(self.slip.max()) if self.slip.size else math.inf

    @property
    def liftoff_contact(self) -> str:
        return self.names[int(np.argmax(self.liftoff))] if self.liftoff.size else ''

    @property
    def slip_contact(self) -> str:
        return self.names[int(np.argmax(self.slip))] if self.slip.size else ''

    @property
    def stable(self) -> bool:
        return not self.error and self.worst_liftoff <= 0 and self.worst_slip <= 0

    @property
    def unstable_contacts(self) -> list[str]:
        return [n for n, lv, sv in zip(self.names, self.liftoff, self.slip, strict=True)
                if lv > 0 or sv > 0]

    def to_json(self) -> dict:
        return {
            'case': self.case, 'stable': self.stable, 'error': self.error or None,
            'worst_liftoff_m': self.worst_liftoff, 'worst_slip_N': self.worst_slip,
            'liftoff_contact': self.liftoff_contact, 'slip_contact': self.slip_contact,
            'unstable_contacts': self.unstable_contacts,
            'lowest_frequency_Hz': self.lowest_frequency,
            'contacts': [{'name': n, 'liftoff_m': float(lv), 'slip_N': float(sv),
                          'liftoff_pass': int(lp), 'slip_pass': int(sp)}
                         for n, lv, sv, lp, sp in zip(self.names, self.liftoff, self.slip,
                                                      self.liftoff_pass, self.slip_pass,
                                                      strict=True)],
            'passes': self.passes.tolist(), 'pass_liftoff_m': self.pass_liftoff.tolist(),
            'pass_slip_N': self.pass_slip.tolist()}


def evaluate_case(case: Mapping[str, Any], settings: StudySettings) -> CaseResult:
    """Fixturing dynamic stability of one case over the operation (thesis Section 6.1
    step 3): at every evaluated pass, the model at the pass's mass state (3.19, 3.27,
    3.3) is driven from rest by the pass's milling force at each machining point
    (3.8) and checked with (3.1). A static model that fails makes the case unstable
    with the reason in ``error``.

    BLAS runs single-threaded here: the matrices are 6 x 6 and 6 x 3n, and a threaded
    BLAS in several worker processes on few cores is about 10 times slower."""
    from threadpoolctl import threadpool_limits
    with threadpool_limits(limits=1):
        return _evaluate_case(dict(case), settings)


def _evaluate_case(case: dict, settings: StudySettings) -> CaseResult:
    config, options = case_config(case, settings)
    names = [e.name for e in config.elements]
    n = len(names)
    liftoff, slip = np.full(n, -np.inf), np.full(n, -np.inf)
    lpass, spass = np.zeros(n, dtype=int), np.zeros(n, dtype=int)
    passes: list[int] = []
    p_lift: list[float] = []
    p_slip: list[float] = []
    first_freq = math.nan
    warm = None
    op = settings.operation
    for loading in pass_loadings(config, op):
        try:
            model = FixtureModel(config, mass_state=loading.mass_state, warm_start=warm,
                                 **options)
        except StaticModelError as exc:
            return CaseResult(case, names, np.full(n, math.inf), np.full(n, math.inf), lpass,
                              spass, np.array(passes), np.array(p_lift), np.array(p_slip),
                              first_freq, f'pass {loading.pass_index}: {exc}')
        warm = model.static
        if math.isnan(first_freq):
            first_freq = float(model.natural_frequencies[0])
        cond = loading.condition
        dt = cond.tooth_period / op.samples_per_tooth
        steps = int(round(op.revolutions * cond.tool.flutes * op.samples_per_tooth)) + 1
        force, torque = milling_forces(cond, np.arange(steps) * dt, slices=8)
        criteria = model.criteria()
        worst_l, worst_s = np.full(n, -np.inf), np.full(n, -np.inf)
        for point in loading.machining_points:
            q, _, _ = model.integrator(dt).step(model.generalized_force(force, torque, point))
            m = criteria.evaluate(q)
            worst_l, worst_s = np.maximum(worst_l, m.liftoff), np.maximum(worst_s, m.slip)
        k = loading.pass_index
        lpass = np.where(worst_l > liftoff, k, lpass)
        spass = np.where(worst_s > slip, k, spass)
        liftoff, slip = np.maximum(liftoff, worst_l), np.maximum(slip, worst_s)
        passes.append(k)
        p_lift.append(float(worst_l.max()))
        p_slip.append(float(worst_s.max()))
    return CaseResult(case, names, liftoff, slip, lpass, spass, np.array(passes),
                      np.array(p_lift), np.array(p_slip), first_freq)
