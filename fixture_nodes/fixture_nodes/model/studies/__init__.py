"""Parameter effect and sensitivity studies of fixturing dynamic stability (thesis Ch. 6).

A study spec (YAML, schema in docs/studies.md) names the base config(s), the factors and
their levels, and the design: a full factorial (thesis Section 6.1, Table 6.5) or a
one-at-a-time sensitivity sweep around a base case (Section 6.2, Table 6.6). Every case
is a plain dict of factor values, and :func:`evaluate_case` turns one case into its
result: the config is rebuilt with the case's values, the operation's tool path is cut
out of the workpiece (geometry schedule, thesis Section 3.5), and at every evaluated pass
the fixture model at that pass's mass state is driven by the pass's milling force from
rest (eq. 3.8) and checked with the criteria (3.1). The case's degree of (in)stability is
the worst lift-off [m] and the worst macro-slip [N] over the contacts and the operation,
as the tallest bar of thesis Fig. 6.6 / 6.7.

:func:`run_study` maps :func:`evaluate_case` over the cases serially, on local processes
(``concurrent.futures.ProcessPoolExecutor``) or on a Dask cluster
(``dask.distributed.Client.map``); the results do not depend on where they ran.

Factors are looked up in :data:`FACTORS`: a factor either edits the raw config document
(``apply``) or is a keyword of :class:`FixtureModel` (``model_option``); a new model option
(e.g. a material-removal level) is one more entry there. Any other config value is a
factor as ``config:<path>``, e.g. ``config:operation.feed_per_tooth`` or
``config:elements.C1.force`` (list items by index or by their ``name``).

A third design, ``random``, draws its cases from distributions (a seeded generator), and
``evaluate: truth`` compares the criteria with the nonlinear truth model instead of
tabulating them (:mod:`~fixture_nodes.model.studies.truth_check`: confusion matrices,
detection lags, safe margins)."""

from fixture_nodes.model.studies.cases import (
    case_config,
    CaseResult,
    evaluate_case,
)
from fixture_nodes.model.studies.effects import (
    format_level,
    main_effects,
)
from fixture_nodes.model.studies.factors import (
    ALIASES,
    Factor,
    factor,
    TABLE_SCALE,
)
from fixture_nodes.model.studies.loads import (
    pass_loadings,
    PassLoading,
    slot_path,
)
from fixture_nodes.model.studies.parse import (
    fix_factor,
    load_spec,
    parse_spec,
)
from fixture_nodes.model.studies.run import (
    run_study,
    StudyResult,
)
from fixture_nodes.model.studies.spec import (
    DESIGNS,
    EVALUATIONS,
    OperationSpec,
    RPM,
    SCHEMA,
    StudyError,
    StudySettings,
    StudySpec,
    TruthCheckSpec,
)
from fixture_nodes.model.studies.truth_check import (
    Confusion,
    evaluate_truth_case,
    KINDS,
    Prediction,
    read_summary_csv,
    summarize,
    TruthCaseResult,
    VariantCheck,
    VariantSummary,
    write_summary,
)

__all__ = [
    'ALIASES', 'case_config', 'CaseResult', 'Confusion', 'DESIGNS', 'evaluate_case',
    'evaluate_truth_case', 'EVALUATIONS', 'Factor', 'factor', 'fix_factor', 'format_level',
    'KINDS', 'load_spec', 'main_effects', 'OperationSpec', 'parse_spec', 'pass_loadings',
    'PassLoading', 'Prediction', 'read_summary_csv', 'RPM', 'run_study', 'SCHEMA', 'slot_path',
    'StudyError', 'StudyResult', 'StudySettings', 'StudySpec', 'summarize', 'TABLE_SCALE',
    'TruthCaseResult', 'TruthCheckSpec', 'VariantCheck', 'VariantSummary', 'write_summary',
]
