"""Comparisons that need the truth or a replay's outputs: thesis Table 5.5 (MRE levels),
replay checks against the ground truth, and reports; the live comparison of the measured
and predicted accelerometer signal; and what the 3D view of a cell shows (scene).
Pure Python (no rclpy)."""

from fixture_nodes.analysis.accel_comparison import (
    AccelComparator,
    ComparisonWindow,
)
from fixture_nodes.analysis.mre_table import (
    compare_levels,
    LevelComparison,
)
from fixture_nodes.analysis.replay_check import (
    check,
    Event,
    KIND_NAMES,
    ReplayResult,
)
from fixture_nodes.analysis.report import (
    format_report,
)

__all__ = [
    'AccelComparator', 'check', 'compare_levels', 'ComparisonWindow', 'Event', 'format_report',
    'KIND_NAMES', 'LevelComparison', 'ReplayResult',
]
