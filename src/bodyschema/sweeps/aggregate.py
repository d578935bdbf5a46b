"""The tables of a sweep folder: ``summary.csv`` (one row a cell) and ``aggregate.csv`` (statistics).

Both are rebuilt from what is on disk: every ``DIR/<experiment>/sweep*.json`` manifest, and the
``metrics.json`` of each complete cell.  They never depend on which backend ran the cells or in
which order, and they hold no wall-clock times, so the same sweep gives the same bytes.

``summary.csv`` columns: ``experiment, cell, seed, status, <varied keys...>, sim_time_s,
metrics.<dotted metric key>..., error``; ``status`` is ``ok`` (complete), ``failed`` (with its error
line) or ``missing`` (not run yet, or interrupted).  Numbers are written in Python's shortest
round-trip form; booleans as ``true``/``false``.

``aggregate.csv`` has one row per parameter combination and scalar metric (long format):
``experiment, cell, <varied keys...>, metric, n, mean, sd, sem, ci_low, ci_high, ci_half_width``.
Over the ``n`` complete seeds, ``sd`` is the sample standard deviation (``ddof=1``),
``sem = sd / sqrt(n)``, and the 95% confidence interval of the mean is
``mean +- t_{0.975, n-1} * sem`` (Student's t).  A boolean metric is averaged as 0/1 (a rate).
With ``n = 1`` the spread columns are empty.  Wall-clock timings an experiment reports among its
metrics (keys with a part containing ``wall_time``) are left out of both tables: they are not
results, and they differ from run to run.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bodyschema.errors import InputError
from bodyschema.results import atomic_write_text
from bodyschema.results.naming import value_text
from bodyschema.results.sweep import aggregate, find_sweeps, summary_rows

__all__ = ["write_tables"]

def _num(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    return str(v)


def _csv(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


def write_tables(root: str | Path) -> tuple[Path, Path]:
    """Write ``root/summary.csv`` and ``root/aggregate.csv`` over every sweep recorded in ``root``.

    Raises:
        InputError: If ``root`` holds no sweep manifest.
    """
    root = Path(root)
    records = find_sweeps(root)
    if not records:
        raise InputError(f"{root}: no sweep found (no */sweep*.json); run `bodyschema sweep` first")
    param_keys: list[str] = []
    for rec in records:
        param_keys += [k for k in rec.keys if k not in param_keys]
    all_rows = [(rec, summary_rows(rec)) for rec in records]
    metric_keys = sorted({k for _, rows in all_rows for r in rows for k in r.metrics})
    head = ["experiment", "cell", "seed", "status", *param_keys, "sim_time_s"]
    head += [f"metrics.{k}" for k in metric_keys] + ["error"]
    body = []
    for _rec, rows in all_rows:
        for r in rows:
            params = dict(r.cell.params)
            body.append(
                [r.cell.experiment, r.cell.label, str(r.cell.seed), r.status]
                + [value_text(params[k]) if k in params else "" for k in param_keys]
                + [_num(r.sim_time_s)]
                + [_num(r.metrics.get(k)) for k in metric_keys]
                + [r.error]
            )
    summary = root / "summary.csv"
    atomic_write_text(summary, _csv(head, body))
    ahead = ["experiment", "cell", *param_keys, "metric", "n", "mean", "sd", "sem",
             "ci_low", "ci_high", "ci_half_width"]
    abody = []
    for _rec, rows in all_rows:
        for cell, key, st in aggregate(rows):
            params = dict(cell.params)
            abody.append(
                [cell.experiment, cell.label]
                + [value_text(params[k]) if k in params else "" for k in param_keys]
                + [key, str(st.n), _num(st.mean), _num(st.sd), _num(st.sem), _num(st.low),
                   _num(st.high), _num(st.half_width)]
            )
    agg = root / "aggregate.csv"
    atomic_write_text(agg, _csv(ahead, abody))
    return summary, agg
