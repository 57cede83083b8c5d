"""Running every case of a study: serially, on local processes or on a Dask cluster with the
same case function."""

from __future__ import annotations

import concurrent.futures
import dataclasses
import functools

from fixture_nodes.model.studies.cases import CaseResult, evaluate_case
from fixture_nodes.model.studies.spec import SCHEMA, StudyError, StudySpec


@dataclasses.dataclass
class StudyResult:
    spec: StudySpec
    results: list[CaseResult]
    executor: str                         # 'serial', 'processes (N)', 'dask tcp://...'

    def to_json(self) -> dict:
        spec = self.spec
        return {'schema': SCHEMA, 'name': spec.name, 'design': spec.design,
                'factors': list(spec.factors), 'base': spec.base or None,
                'layouts': {str(k): str(v) for k, v in spec.layout_sources.items()
                            if k is not None},
                'operation': dataclasses.asdict(spec.operation), 'executor': self.executor,
                'cases': [{'number': i + 1, **r.to_json()}
                          for i, r in enumerate(self.results)]}


def run_study(spec: StudySpec, workers: int = 1, dask_address: str | None = None,
              client=None) -> StudyResult:
    """Evaluate every case of ``spec``: serially (``workers`` 1), on ``workers`` local
    processes, or on the Dask cluster at ``dask_address`` (or an existing ``client``)
    with the same case function. Results come back in case order."""
    func = functools.partial(evaluate_case, settings=spec.settings())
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
