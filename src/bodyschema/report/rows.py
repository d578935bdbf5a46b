"""The rows of the ours-versus-paper table, from saved runs of one experiment.

A row is ``{key, label, ours, spread, paper, target, status, unit}``: the spec's compared quantities
first, in the spec's order, then every other metric; ``ours`` is the value of one run or the mean over
seeds with its spread; ``status`` is whether every seed met the target (``None`` without a target).
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence
from typing import Any

from bodyschema.experiments import registry
from bodyschema.report.format import fmt
from bodyschema.results import RunResult

__all__ = ["aggregate_value", "comparison_rows"]


def aggregate_value(values: Sequence[Any]) -> tuple[Any, str]:
    """Combine one metric over seeds: mean and spread for numbers, the common value otherwise."""
    vals = [v for v in values if v is not None]
    if not vals:
        return None, ""
    if all(isinstance(v, bool) for v in vals):
        n_true = sum(bool(v) for v in vals)
        value = vals[0] if n_true in (0, len(vals)) else n_true / len(vals)
        return value, (f"{n_true}/{len(vals)} runs" if len(vals) > 1 else "")
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in vals):
        nums = [float(v) for v in vals if math.isfinite(float(v))]
        if not nums:
            return None, ""
        if len(nums) == 1:
            return vals[0], ""
        mean = statistics.fmean(nums)
        sd = statistics.stdev(nums)
        return mean, f"± {fmt(sd)} sd, n={len(nums)}, range {fmt(min(nums))}–{fmt(max(nums))}"
    return vals[0], ("" if len(vals) == 1 else f"seed {0} shown of {len(vals)}")


def comparison_rows(runs: Sequence[RunResult]) -> list[dict[str, Any]]:
    """Rows ``{key, label, ours, spread, paper, target, status, unit}`` for runs of one experiment."""
    if not runs:
        return []
    spec = registry.find(runs[0].experiment)
    comps: list[registry.Comparison] = list(spec.comparisons) if spec else []
    seen = {c.key for c in comps}
    for key in runs[0].metrics:  # metrics the spec does not list, shown after
        if key not in seen:
            comps.append(registry.Comparison(key=key, label=key, paper=runs[0].paper.get(key)))
    rows = []
    for c in comps:
        values = [registry.lookup_metric(r.metrics, c.key) for r in runs]
        ours, spread = aggregate_value(values)
        paper = c.paper if c.paper is not None else registry.lookup_metric(runs[0].paper, c.key)
        per_seed = [c.passes(v) for v in values]
        checks = [p for p in per_seed if p is not None]
        status = None if not checks else all(checks)
        rows.append(
            {
                "key": c.key,
                "label": c.label,
                "ours": ours,
                "spread": spread,
                "paper": paper,
                "target": c.target_text(),
                "status": status,
                "unit": c.unit,
            }
        )
    return rows
