"""Main effects of a full-factorial study (thesis Figs. 6.8, 6.9)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from fixture_nodes.model.studies.factors import factor, TABLE_SCALE
from fixture_nodes.model.studies.run import StudyResult


def format_level(name: str, value: Any) -> str:
    f = factor(name)
    if value is None:
        return '-'
    if isinstance(value, (tuple, list)) and f.per_clamp:
        return '/'.join(f'{x:.0f}' for x in value)
    v = value * TABLE_SCALE.get(f.name, 1.0) if isinstance(value, float) else value
    try:
        return f.fmt.format(v)
    except (ValueError, TypeError):
        return str(v)


def main_effects(result: StudyResult) -> dict[str, list[tuple[Any, float, float]]]:
    """Per factor: (level, mean worst lift-off [m], mean worst slip [N]) over the cases at
    that level (the main effect of a full factorial)."""
    out = {}
    for name in result.spec.factors:
        levels: list = []
        for r in result.results:
            if r.case[name] not in levels:
                levels.append(r.case[name])
        rows = []
        for level in levels:
            sel = [r for r in result.results if r.case[name] == level and not r.error]
            rows.append((level, float(np.mean([r.worst_liftoff for r in sel])) if sel
                         else math.nan,
                         float(np.mean([r.worst_slip for r in sel])) if sel else math.nan))
        out[name] = rows
    return out
