"""Reports that set our measured numbers beside the papers', built from saved results only."""

from bodyschema.report.build import build_report, comparison_rows, find_runs

__all__ = ["build_report", "comparison_rows", "find_runs"]
