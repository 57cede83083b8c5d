"""Running every case of a study: serially, on local processes or on a Dask cluster with the
same case function."""

from __future__ import annotations

import concurrent.futures
import dataclasses
import functools
from typing import Any

from fixture_nodes.model.studies.cases import evaluate_case
from fixture_nodes.model.studies.spec import SCHEMA, StudyError, StudySpec
from fixture_nodes.model.studies.truth_check import (
    evaluate_truth_case,
    summarize,
)


@dataclasses.dataclass
class StudyResult:
    spec: StudySpec
    results: list                         # CaseResult, or TruthCaseResult (evaluate: truth)
    executor: str                         # 'serial', 'processes (N)', 'dask tcp://...'

    def to_json(self) -> dict:
        spec = self.spec
        out: dict[str, Any] = {
            'schema': SCHEMA, 'name': spec.name, 'design': spec.design,
            'evaluate': spec.evaluate, 'seed': spec.seed, 'factors': list(spec.factors),
            'base': spec.base or None,
            'layouts': {str(k): str(v) for k, v in spec.layout_sources.items() if k is not None},
            'operation': dataclasses.asdict(spec.operation), 'executor': self.executor}
        if spec.truth is not None:
            out['truth'] = dataclasses.asdict(spec.truth)
            out['summary'] = {'all': [v.to_json() for v in summarize(self.results)],
                              'by_layout': {str(k): [v.to_json() for v in
                                                     summarize(self.results, [k])]
                                            for k in self.layout_levels()}}
        out['cases'] = [{'number': i + 1, **r.to_json()} for i, r in enumerate(self.results)]
        return out

    def layout_levels(self) -> list:
        """The layout levels that occur in the cases, in spec order."""
        used = {r.case.get('layout') for r in self.results}
        return [k for k in self.spec.layouts if k is not None and k in used]


def run_study(spec: StudySpec, workers: int = 1, dask_address: str | None = None,
              client=None) -> StudyResult:
    """Evaluate every case of ``spec``: serially (``workers`` 1), on ``workers`` local
    processes, or on the Dask cluster at ``dask_address`` (or an existing ``client``)
    with the same case function. Results come back in case order."""
    evaluate = evaluate_truth_case if spec.evaluate == 'truth' else evaluate_case
    func = functools.partial(evaluate, settings=spec.settings())
    cases = [dict(c) for c in spec.cases]
    if client is not None or dask_address:
        try:
            from dask.distributed import Client
        except ImportError as exc:
            raise StudyError(f'--dask needs dask.distributed: {exc}') from None
        own = client is None
        if own:
            try:
                client = Client(dask_address, timeout='10s')
            except (OSError, TimeoutError) as exc:
                raise StudyError(f'cannot reach the Dask scheduler {dask_address}: '
                                 f'{exc}') from None
        try:
            futures = client.map(func, cases, pure=False)
            results = client.gather(futures)
            where = f'dask {client.scheduler.address}'
        finally:
            if own:
                client.close()
        return StudyResult(spec, list(results), where)
    if workers < 1:
        raise StudyError(f'workers must be >= 1, got {workers}')
    if workers == 1 or len(cases) == 1:
        return StudyResult(spec, [func(c) for c in cases], 'serial')
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as pool:
        results = list(pool.map(func, cases))
    return StudyResult(spec, results, f'processes ({workers})')
