"""How good is the criterion? One study case against the nonlinear truth model, and the
summary over many: confusion matrices, detection time lags and the margins at which a
criterion is never wrong on the unsafe side.

A case (``evaluate: truth``) is a fixture config with the case's factor levels and its
operation at the config machining point on the uncut part. For every static variant of
the spec both models start from the same static state at rest, and the same milling
force, sampled at ``truth.sample_rate``, is applied from t = 0 for
``operation.revolutions`` tool revolutions:

- the truth (:class:`~fixture_nodes.model.truth.TruthModel`): unilateral Hertz contacts
  in series with the element springs, stick-slip friction, hydraulic clamps; its events
  are the first lift-off (a locator's normal force reaches 0) and the first macro-slip
  (anchor travel above ``truth.slip_threshold``);
- the predictor (:class:`~fixture_nodes.model.mechanics.system.FixtureModel`, the linear
  model of eq. 3.8 with the same modal damping ratio), checked with each criterion form
  of the spec: its worst lift-off [m] and slip [N] values over contacts and samples
  (eq. 3.1, > 0 unstable) and the first sample at which each exceeds 0.

The truth model needs the static solution as its preload, so a static variant changes
both models: each variant is a hypothesis about how the part was seated, and the study
measures the criterion under that hypothesis.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
import dataclasses
import math
import pathlib
from typing import Any

import numpy as np

from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.model.mechanics.statics import StaticModelError
from fixture_nodes.model.mechanics.system import FixtureModel
from fixture_nodes.model.studies.cases import case_config
from fixture_nodes.model.studies.spec import StudyError, StudySettings, TruthCheckSpec

KINDS = ('liftoff', 'slip', 'any')


@dataclasses.dataclass(frozen=True)
class Prediction:
    """One criterion form's verdict on one case: worst values and first crossings."""

    liftoff: float              # [m] worst lift-off value over contacts and samples
    slip: float                 # [N] worst slip value
    liftoff_contact: str
    slip_contact: str
    liftoff_time: float         # [s] first sample with a lift-off value > 0 (NaN: none)
    slip_time: float            # [s] first sample with a slip value > 0 (NaN: none)
    liftoff_first_contact: str  # contact of that first crossing ('' if none)
    slip_first_contact: str

    def to_json(self) -> dict:
        return _json(dataclasses.asdict(self))


@dataclasses.dataclass(frozen=True)
class VariantCheck:
    """Truth and predictions of one case under one static variant."""

    static: str
    error: str                  # the static model's failure ('' if none)
    truth_liftoff_time: float   # [s] first truth lift-off (NaN: none)
    truth_liftoff_contact: str
    truth_slip_time: float      # [s] first truth macro-slip (NaN: none)
    truth_slip_contact: str
    truth_min_normal: float     # [N] smallest locator normal force over the run
    predictions: dict           # criterion -> Prediction

    def truth(self, kind: str) -> bool:
        """Did the truth lift off / slip / either?"""
        if kind == 'any':
            return self.truth('liftoff') or self.truth('slip')
        return not math.isnan(getattr(self, f'truth_{kind}_time'))

    def truth_time(self, kind: str) -> float:
        """[s] time of the truth's first event of ``kind`` (NaN: none)."""
        if kind == 'any':
            return float(np.nanmin([self.truth_liftoff_time, self.truth_slip_time])
                         if self.truth('any') else math.nan)
        return getattr(self, f'truth_{kind}_time')

    def to_json(self) -> dict:
        out = {k: v for k, v in dataclasses.asdict(self).items() if k != 'predictions'}
        out = _json(out)
        out['predictions'] = {c: p.to_json() for c, p in self.predictions.items()}
        return out


@dataclasses.dataclass
class TruthCaseResult:
    """One case of a truth study: its levels, the window and one check per variant."""

    case: dict
    names: list[str]
    duration: float             # [s] simulated window
    samples: int
    checks: dict                # static variant -> VariantCheck
    error: str = ''             # a failure of the case as a whole ('' if none)

    @property
    def stable(self) -> bool:
        """No truth event under any variant (for the study table's marks)."""
        return not self.error and not any(c.truth('any') for c in self.checks.values()
                                          if not c.error)

    def to_json(self) -> dict:
        return {'case': _json(self.case), 'error': self.error or None,
                'duration_s': self.duration, 'samples': self.samples,
                'contacts': self.names,
                'variants': {s: c.to_json() for s, c in self.checks.items()}}


def _json(d: Mapping[str, Any]) -> dict:
    """NaN -> None, tuples -> lists (JSON has neither)."""
    out = {}
    for k, v in d.items():
        if isinstance(v, float) and math.isnan(v):
            v = None
        elif isinstance(v, tuple):
            v = list(v)
        out[k] = v
    return out


def evaluate_truth_case(case: Mapping[str, Any], settings: StudySettings) -> TruthCaseResult:
    """The truth and the predictor on one case, for every static variant and criterion
    form of ``settings.truth``. A static model that fails (clamps that cannot hold the
    part) is recorded in that variant's ``error``.

    BLAS runs single-threaded (as :func:`~fixture_nodes.model.studies.evaluate_case`)."""
    from threadpoolctl import threadpool_limits
    with threadpool_limits(limits=1):
        return _evaluate(dict(case), settings)


def _evaluate(case: dict, settings: StudySettings) -> TruthCaseResult:
    from fixture_nodes.model.truth import sampled_input, TruthModel, TruthSettings
    spec = settings.truth or TruthCheckSpec()
    config, options = case_config(case, settings)
    names = [e.name for e in config.elements]
    op = config.operation
    if op is None or op.machining_point is None:
        raise StudyError('evaluate: truth needs operation.machining_point in the config')
    condition = MillingCondition.from_operation(op)
    point = np.asarray(op.machining_point, dtype=float)
    dt = 1.0 / spec.sample_rate
    duration = settings.operation.revolutions * 2.0 * math.pi / condition.spindle_speed
    n = int(round(duration / dt)) + 1
    t = np.arange(n) * dt
    force, torque = milling_forces(condition, t)
    wrench = sampled_input(dt, force, torque, point)
    zeta = options.pop('damping_ratio', spec.damping_ratio)
    options.pop('criterion', None)
    options.pop('static_variant', None)
    truth_settings = TruthSettings(damping_ratio=zeta, substeps=spec.substeps,
                                   clamp_model=spec.clamp_model,
                                   slip_threshold=spec.slip_threshold)
    checks = {}
    for variant in spec.static:
        cfg = config.with_model(static=variant)
        try:
            model = FixtureModel(cfg, damping_ratio=zeta, **options)
            truth = TruthModel(cfg, settings=truth_settings)
        except StaticModelError as exc:
            checks[variant] = VariantCheck(variant, str(exc), math.nan, '', math.nan, '',
                                           math.nan, {})
            continue
        run = truth.simulate(dt, n, wrench)
        lift, slip = run.first('liftoff'), run.first('slip')
        q, _, _ = model.integrator(dt).step(model.generalized_force(force, torque, point))
        predictions = {c: _predict(model.criteria(c), q, t, names) for c in spec.criteria}
        locators = ~model.clamp_mask
        checks[variant] = VariantCheck(
            variant, '', lift.time if lift else math.nan, lift.contact if lift else '',
            slip.time if slip else math.nan, slip.contact if slip else '',
            float(run.normal_force[:, locators].min()), predictions)
    return TruthCaseResult(case, names, float(t[-1]), n, checks)


def _predict(criteria, q: np.ndarray, t: np.ndarray, names: list[str]) -> Prediction:
    liftoff, slip = criteria.values(q)
    out: dict[str, Any] = {}
    for kind, values in (('liftoff', liftoff), ('slip', slip)):
        flat = int(np.argmax(values))
        row, col = divmod(flat, values.shape[1])
        out[kind] = float(values[row, col])
        out[f'{kind}_contact'] = names[col]
        over = np.flatnonzero((values > 0).any(axis=1))
        if over.size:
            out[f'{kind}_time'] = float(t[over[0]])
            out[f'{kind}_first_contact'] = names[int(np.argmax(values[over[0]]))]
        else:
            out[f'{kind}_time'] = math.nan
            out[f'{kind}_first_contact'] = ''
    return Prediction(**out)


# The summary over cases.

@dataclasses.dataclass(frozen=True)
class Confusion:
    """Truth event (positive) against predicted instability, one kind."""

    tp: int
    fn: int
    fp: int
    tn: int

    @property
    def total(self) -> int:
        return self.tp + self.fn + self.fp + self.tn

    @property
    def accuracy(self) -> float:
        return (self.tp + self.tn) / self.total if self.total else math.nan

    def to_json(self) -> dict:
        return {'tp': self.tp, 'fn': self.fn, 'fp': self.fp, 'tn': self.tn,
                'accuracy': self.accuracy}


@dataclasses.dataclass(frozen=True)
class VariantSummary:
    """One (static variant, criterion form) over the cases of a truth study."""

    static: str
    criterion: str
    cases: int                  # cases with a static solution
    confusion: dict             # kind -> Confusion ('liftoff', 'slip', 'any')
    lag: dict                   # kind -> percentiles of predicted - truth time [s]
    margin: dict                # 'liftoff' [m], 'slip' [N]: never wrong on the unsafe side
    false_alarms_at_margin: dict  # truth-stable cases flagged with both margins
    verdict_margin: dict        # the pair that misses no unstable case, fewest false alarms

    def to_json(self) -> dict:
        return {'static': self.static, 'criterion': self.criterion, 'cases': self.cases,
                'confusion': {k: c.to_json() for k, c in self.confusion.items()},
                'lag_s': self.lag, 'margin': self.margin,
                'false_alarms_at_margin': self.false_alarms_at_margin,
                'verdict_margin': self.verdict_margin}


LAG_PERCENTILES = (0, 10, 50, 90, 100)


def summarize(results: Sequence[TruthCaseResult], layouts: Sequence | None = None
              ) -> list[VariantSummary]:
    """Confusion matrix, detection lag and the safe margins per (static, criterion), over
    the cases whose layout is in ``layouts`` (None: all).

    Per kind (lift-off, macro-slip, either): a truth event is a positive, a worst
    predicted value > 0 a predicted positive. The lag of a true positive is the first
    predicted crossing minus the truth's first event [s] (negative: the criterion warns
    early); percentiles 0, 10, 50, 90, 100. The margin of a kind is the smallest m >= 0
    for which value + m >= 0 in every case where the truth had that event: planning with
    worst values < -m (the clamp planner's ``liftoff_margin``, ``slip_margin``, any value
    above these) would have missed none of them; with both margins no unstable case is
    missed, and ``false_alarms_at_margin`` counts the truth-stable cases they flag.

    ``verdict_margin`` is weaker and cheaper: the pair (lift-off [m], slip [N]) with the
    fewest false alarms for which every truth-unstable case (either kind) has lift-off or
    slip value + margin >= 0, i.e. the stable/unstable verdict is never wrong on the unsafe
    side although the kind may be (a lift-off the truth reaches after slipping, flagged as
    slip)."""
    rows = [r for r in results if not r.error
            and (layouts is None or r.case.get('layout') in layouts)]
    pairs: list[tuple[str, str]] = []
    for r in rows:
        for s, check in r.checks.items():
            for c in check.predictions:
                if (s, c) not in pairs:
                    pairs.append((s, c))
    out = []
    for static, criterion in pairs:
        checks = [r.checks[static] for r in rows if static in r.checks
                  and not r.checks[static].error and criterion in r.checks[static].predictions]
        preds = [ch.predictions[criterion] for ch in checks]
        confusion, lag, margin, alarms = {}, {}, {}, {}
        for kind in KINDS:
            truth = np.array([ch.truth(kind) for ch in checks], dtype=bool)
            if kind == 'any':
                pred = np.array([p.liftoff > 0 or p.slip > 0 for p in preds], dtype=bool)
                t_pred = np.array([np.nanmin([p.liftoff_time, p.slip_time])
                                   if (p.liftoff > 0 or p.slip > 0) else math.nan
                                   for p in preds])
            else:
                pred = np.array([getattr(p, kind) > 0 for p in preds], dtype=bool)
                t_pred = np.array([getattr(p, f'{kind}_time') for p in preds])
            confusion[kind] = Confusion(int(np.sum(truth & pred)), int(np.sum(truth & ~pred)),
                                        int(np.sum(~truth & pred)),
                                        int(np.sum(~truth & ~pred)))
            both = truth & pred
            lags = t_pred[both] - np.array([ch.truth_time(kind) for ch in checks])[both]
            lag[kind] = ({str(q): float(np.percentile(lags, q)) for q in LAG_PERCENTILES}
                         if lags.size else {})
        for kind in ('liftoff', 'slip'):
            truth = np.array([ch.truth(kind) for ch in checks], dtype=bool)
            values = np.array([getattr(p, kind) for p in preds])
            margin[kind] = float(max(0.0, -values[truth].min())) if truth.any() else 0.0
        if checks:
            lv = np.array([p.liftoff for p in preds])
            sv = np.array([p.slip for p in preds])
            flagged = (lv + margin['liftoff'] >= 0) | (sv + margin['slip'] >= 0)
            stable = ~np.array([ch.truth('any') for ch in checks], dtype=bool)
            alarms = {'any': int(np.sum(flagged & stable)), 'stable_cases': int(stable.sum())}
            verdict = _verdict_margin(lv, sv, ~stable)
        else:
            verdict = {}
        out.append(VariantSummary(static, criterion, len(checks), confusion, lag, margin,
                                  alarms, verdict))
    return out


def _verdict_margin(liftoff: np.ndarray, slip: np.ndarray, unstable: np.ndarray) -> dict:
    """The margin pair that flags every unstable case with the fewest stable ones: for
    each candidate lift-off margin (0 and the deficits of the unstable cases) the slip
    margin that covers the rest."""
    best: dict = {}
    for m_l in np.unique(np.concatenate(([0.0], np.maximum(0.0, -liftoff[unstable])))):
        rest = unstable & (liftoff + m_l < 0)
        m_s = float(max(0.0, -slip[rest].min())) if rest.any() else 0.0
        alarms = int(np.sum(~unstable & ((liftoff + m_l >= 0) | (slip + m_s >= 0))))
        if not best or alarms < best['false_alarms']:
            best = {'liftoff': float(m_l), 'slip': m_s, 'false_alarms': alarms}
    return best


CSV_COLUMNS = ('case', 'static', 'error', 'truth_liftoff_s', 'truth_liftoff_contact',
               'truth_slip_s', 'truth_slip_contact')


def write_summary(result, prefix: str | pathlib.Path) -> list[pathlib.Path]:
    """The small record of a truth study worth committing: ``<prefix>.json`` (spec, the
    summary over all cases and per layout) and ``<prefix>.csv`` (one row per case and
    static variant: factor levels, truth events, each criterion's worst values and first
    crossings), from which :func:`summarize` can be recomputed. Returns the paths."""
    import csv
    import json
    prefix = pathlib.Path(prefix)
    spec = result.spec
    data = {k: v for k, v in result.to_json().items() if k != 'cases'}
    data['samples'] = len(result.results)
    json_path = prefix.with_name(prefix.name + '.json')
    json_path.write_text(json.dumps(data, indent=1) + '\n')
    criteria = spec.truth.criteria if spec.truth else ()
    header = ['case', *spec.factors, *CSV_COLUMNS[1:]]
    for c in criteria:
        header += [f'{c}_{k}' for k in ('liftoff_m', 'slip_N', 'liftoff_s', 'slip_s',
                                        'liftoff_contact', 'slip_contact')]
    csv_path = prefix.with_name(prefix.name + '.csv')
    with csv_path.open('w', newline='') as f:
        writer = csv.writer(f)
        writer.writerow(header)
        for i, r in enumerate(result.results):
            levels = ['/'.join(f'{x:g}' for x in v) if isinstance(v, (tuple, list)) else v
                      for v in (r.case[k] for k in spec.factors)]
            for static, ch in r.checks.items():
                row = [i + 1, *levels, static, ch.error, _g(ch.truth_liftoff_time),
                       ch.truth_liftoff_contact, _g(ch.truth_slip_time), ch.truth_slip_contact]
                for c in criteria:
                    pr = ch.predictions.get(c)
                    row += (['', '', '', '', '', ''] if pr is None else
                            [_g(pr.liftoff), _g(pr.slip), _g(pr.liftoff_time),
                             _g(pr.slip_time), pr.liftoff_contact, pr.slip_contact])
                writer.writerow(row)
    return [json_path, csv_path]


def _g(x: float) -> str:
    return '' if math.isnan(x) else f'{x:.6g}'


def read_summary_csv(path: str | pathlib.Path) -> list[TruthCaseResult]:
    """The cases of a ``write_summary`` CSV back as results (for :func:`summarize`)."""
    import csv
    with pathlib.Path(path).open(newline='') as f:
        rows = list(csv.DictReader(f))
    known = {'case', *CSV_COLUMNS}
    criteria = [k[:-len('_liftoff_m')] for k in (rows[0] if rows else {})
                if k.endswith('_liftoff_m')]
    cases: dict[str, TruthCaseResult] = {}

    def num(text: str) -> float:
        return float(text) if text else math.nan

    for row in rows:
        levels = {k: v for k, v in row.items() if k not in known and not any(
            k.startswith(f'{c}_') for c in criteria)}
        result = cases.setdefault(row['case'], TruthCaseResult(levels, [], math.nan, 0, {}))
        predictions = {c: Prediction(num(row[f'{c}_liftoff_m']), num(row[f'{c}_slip_N']),
                                     row[f'{c}_liftoff_contact'], row[f'{c}_slip_contact'],
                                     num(row[f'{c}_liftoff_s']), num(row[f'{c}_slip_s']),
                                     '', '')
                       for c in criteria if row[f'{c}_liftoff_m']}
        result.checks[row['static']] = VariantCheck(
            row['static'], row['error'], num(row['truth_liftoff_s']),
            row['truth_liftoff_contact'], num(row['truth_slip_s']), row['truth_slip_contact'],
            math.nan, predictions)
    return list(cases.values())
