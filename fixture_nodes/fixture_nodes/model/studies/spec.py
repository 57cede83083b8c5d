"""A study spec as typed objects: the design, its cases, the base configs and the
operation (schema in docs/studies.md)."""

from __future__ import annotations

import dataclasses
import math
import pathlib
from typing import Any

SCHEMA = 'fixture-cell/study/1'


DESIGNS = ('factorial', 'sensitivity', 'random')


EVALUATIONS = ('criteria', 'truth')


RPM = 2.0 * math.pi / 60.0           # [rad/s] per rev/min


class StudyError(ValueError):
    """A study spec or case that cannot be run; the message names what is wrong."""


@dataclasses.dataclass(frozen=True)
class OperationSpec:
    """How a case's operation is evaluated (spec ``operation`` section)."""

    path: str = 'slot'                   # 'slot' (thesis Ch. 6) or 'point' (config M only)
    slot_x: float = 0.0                  # [m] slot centre line
    slot_width: float | None = None      # [m] None: the tool's width
    slot_depth: float | None = None      # [m] None: one level of the axial depth
    passes: Any = 'all'                  # 'all', 'first-last', {'every': N} or [1, 5, ...]
    positions: tuple[float, ...] = (0.0, 0.5, 1.0)  # along each pass (0 entry, 1 exit)
    revolutions: float = 4.0             # tool revolutions from rest per evaluation
    samples_per_tooth: int = 32


@dataclasses.dataclass(frozen=True)
class TruthCheckSpec:
    """How ``evaluate: truth`` compares the criteria with the nonlinear truth model (spec
    ``truth`` section): both models get the same milling force, sampled at
    ``sample_rate``, from rest over ``operation.revolutions``; the predictor has the same
    modal damping ratio as the truth."""

    damping_ratio: float = 0.04          # zeta of both models (the thesis measured 3-9 %)
    clamp_model: str = 'hydraulic'       # truth clamps: constant force, or 'spring'
    slip_threshold: float = 20.0e-6      # [m] anchor travel that is a truth macro-slip
    substeps: int = 10                   # truth internal steps per sample
    sample_rate: float = 10000.0         # [Hz] output samples of both models
    static: tuple[str, ...] = ('optimum', 'clamp-loads', 'frictionless')
    criteria: tuple[str, ...] = ('thesis', 'force', 'hertz')


@dataclasses.dataclass(frozen=True)
class StudySpec:
    name: str
    description: str
    design: str                          # 'factorial' or 'sensitivity'
    factors: tuple[str, ...]             # table columns, in order
    cases: tuple[dict, ...]              # factor name -> value, in case-number order
    base: dict                           # sensitivity: the base case (else {})
    layouts: dict                        # layout level -> config document (dict)
    layout_sources: dict                 # layout level -> path
    operation: OperationSpec
    source: pathlib.Path | None = None
    evaluate: str = 'criteria'           # 'criteria' (Tables 6.5, 6.6) or 'truth'
    truth: TruthCheckSpec | None = None  # evaluate: truth
    seed: int | None = None              # design: random

    def settings(self) -> StudySettings:
        return StudySettings(self.layouts, self.layout_sources, self.operation,
                             self.evaluate, self.truth)

    def deviations(self) -> list[dict]:
        """Sensitivity: each case's relative deviation from the base per factor."""
        out = []
        for case in self.cases:
            dev = {}
            for k, v in case.items():
                b = self.base.get(k)
                if isinstance(v, float) and isinstance(b, float) and b != 0 and v != b:
                    dev[k] = v / b - 1.0
            out.append(dev)
        return out


@dataclasses.dataclass(frozen=True)
class StudySettings:
    """Everything :func:`evaluate_case` needs besides the case (picklable, no files)."""

    layouts: dict                        # layout level -> raw config document
    layout_sources: dict                 # layout level -> path (for messages, mesh files)
    operation: OperationSpec
    evaluate: str = 'criteria'
    truth: TruthCheckSpec | None = None
