"""Report sections of the sweeps in a folder: means with 95% confidence intervals beside the paper.

:func:`sweep_sections` is called by :func:`bodyschema.report.build_report` for every
``<experiment>/sweep*.json`` in the folder, one section per sweep: an overview row per parameter
value with the main quantities as ``mean [95% CI]`` (the paper's value in the column header), the
figure of each varied parameter, the failed cells with their error lines, then one full table per
parameter combination (a single table for a seeds-only sweep such as ``reproduce --seeds N``) whose
"ours" column is ``mean [95% CI low, high] (n)`` over the complete seeds.  The rows, paper values,
targets and pass marks come from :func:`bodyschema.report.rows.comparison_rows`, so they read like
the single-run report.
"""

from __future__ import annotations

import html
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bodyschema.experiments import registry
from bodyschema.plots.sweep import figure_metrics, figure_path, metric_label, paper_value
from bodyschema.report.format import fmt
from bodyschema.report.rows import comparison_rows
from bodyschema.report.table import Cell, Table, comparison_table, figure_html
from bodyschema.results import RunResult, load_run
from bodyschema.results.naming import value_text
from bodyschema.results.sweep import SweepRecord, aggregate, find_sweeps, mean_ci, summary_rows

__all__ = ["SweepSection", "sweep_sections", "ci_text"]

OVERVIEW_COLUMNS = 4  # main quantities in a sweep's overview table


@dataclass(frozen=True)
class SweepSection:
    """The Markdown and HTML of one sweep's part of the report."""

    experiment: str
    md: str
    html: str


def ci_text(values: list[Any]) -> str:
    """``"[low, high] 95% CI, n=N"`` of numbers / booleans over seeds (``""`` if not numeric)."""
    nums = [float(v) for v in values if isinstance(v, bool | int | float)]
    st = mean_ci(nums)
    if st is None or st.n < 2:
        return f"n={st.n}" if st is not None else ""
    return f"[{fmt(st.low)}, {fmt(st.high)}] 95% CI, n={st.n}"


def _tables(record: SweepRecord) -> list[tuple[str, list[dict[str, Any]], list[RunResult]]]:
    groups: dict[str, list[RunResult]] = {}
    titles: dict[str, str] = {}
    for row in summary_rows(record):
        label = row.cell.label
        titles[label] = ", ".join(f"{k} = {value_text(v)}" for k, v in row.cell.params)
        groups.setdefault(label, [])
        if row.status == "ok":
            groups[label].append(load_run(row.cell.folder(record.root), series=False))
    out = []
    for label, runs in groups.items():
        rows = comparison_rows(runs) if runs else []
        for r in rows:
            values = [registry.lookup_metric(run.metrics, r["key"]) for run in runs]
            r["ci"] = ci_text(values)
        out.append((titles[label], rows, runs))
    return out


def _header(record: SweepRecord) -> list[str]:
    rows = summary_rows(record)
    done = sum(r.status == "ok" for r in rows)
    failed = sum(r.status == "failed" for r in rows)
    missing = len(rows) - done - failed
    seeds = f"{len(record.seeds)} seed(s) ({', '.join(str(s) for s in record.seeds[:10])}"
    seeds += ", …)" if len(record.seeds) > 10 else ")"
    varied = "; ".join(f"{k} in {{{', '.join(value_text(v) for v in vs)}}}" for k, vs in record.vary)
    lines = [
        f"Sweep: {varied or 'seeds only'}; {seeds}"
        + ("; quick preset" if record.quick else "")
        + (f"; fixed: {', '.join(record.sets)}" if record.sets else "")
        + ".",
        f"{len(rows)} cell(s): {done} complete, {failed} failed, {missing} not run. "
        "Ours is the mean over the complete seeds with its 95% confidence interval (Student t).",
    ]
    if record.command:
        lines.append(f"Command: `{record.command}`")
    return lines


def _overview(record: SweepRecord) -> tuple[list[str], list[list[str | Cell]]]:
    """Header and rows of the overview: one row per parameter value, the main quantities as
    ``mean [95% CI]`` with the paper's value in the column header."""
    rows = summary_rows(record)
    metrics = figure_metrics(record.experiment, rows)[:OVERVIEW_COLUMNS]
    stats = {(c.label, k): st for c, k, st in aggregate(rows)}
    spec = registry.find(record.experiment)
    papers = {c.key: c.paper for c in spec.comparisons} if spec else {}
    head = list(record.keys) + ["seeds"]
    for m in metrics:
        paper = papers.get(m)
        if paper is None:
            paper = paper_value(record.experiment, m, rows)
        label = metric_label(record.experiment, m)
        head.append(label + (f" (paper: {fmt(paper)})" if paper is not None else ""))
    body: list[list[str | Cell]] = []
    seen: set[str] = set()
    for r in rows:
        if r.cell.label in seen:
            continue
        members = [x for x in rows if x.cell.label == r.cell.label]
        done = sum(x.status == "ok" for x in members)
        line: list[str | Cell] = [value_text(v) for _, v in r.cell.params]
        line.append(f"{done}/{len(members)}")
        for m in metrics:
            st = stats.get((r.cell.label, m))
            if st is None:
                line.append("—")
            elif st.n < 2:
                line.append(fmt(st.mean))
            else:
                line.append(f"{fmt(st.mean)} [{fmt(st.low)}, {fmt(st.high)}]")
        seen.add(r.cell.label)
        body.append(line)
    return head, body


def _title(record: SweepRecord) -> str:
    spec = registry.find(record.experiment)
    what = f"sweep over {', '.join(record.keys)}" if record.keys else f"{len(record.seeds)} seeds"
    return f"{record.experiment}" + (f": {spec.title}" if spec else "") + f" ({what})"


def _md(record: SweepRecord, root: Path) -> str:
    spec = registry.find(record.experiment)
    lines = [f"## {_title(record)}", ""]
    if spec:
        lines += [spec.summary, ""]
    tables = _tables(record)
    for line in _header(record):
        lines += [line, ""]
    if record.keys:
        head, body = _overview(record)
        lines += [Table(head, body).markdown(), ""]
    for key, _ in record.vary:
        fig = figure_path(record.root, record.experiment, key)
        if fig.is_file():
            lines += [f"![{record.experiment} against {key}]({os.path.relpath(fig, root)})", ""]
    if record.failures:
        lines += ["Failed cells:", ""]
        for (label, seed), err in record.failures.items():
            lines.append(f"- `{label or record.experiment}` seed {seed}: {err}")
        lines.append("")
    for title, rows, _runs in tables:
        if title:
            lines += [f"### {title}", ""]
        if not rows:
            lines += ["No complete run.", ""]
            continue
        lines += [comparison_table(rows).markdown(), ""]
    return "\n".join(lines) + "\n"


def _html(record: SweepRecord) -> str:
    e = html.escape
    spec = registry.find(record.experiment)
    out = [f"<h2>{e(_title(record))}</h2>"]
    if spec:
        out.append(f"<p>{e(spec.summary)}</p>")
    tables = _tables(record)
    out += [f"<p>{e(line)}</p>" for line in _header(record)]
    if record.keys:
        head, body = _overview(record)
        out.append(Table(head, body).html())
    for key, _ in record.vary:
        fig = figure_path(record.root, record.experiment, key)
        if fig.is_file():
            out.append(figure_html(fig, f"{record.experiment} against {key}"))
    if record.failures:
        out.append("<p>Failed cells:</p><ul>")
        out += [
            f"<li><code>{e(label or record.experiment)}</code> seed {seed}: {e(err)}</li>"
            for (label, seed), err in record.failures.items()
        ]
        out.append("</ul>")
    for title, rows, _runs in tables:
        if title:
            out.append(f"<h3>{e(title)}</h3>")
        if not rows:
            out.append("<p>No complete run.</p>")
            continue
        out.append(comparison_table(rows).html())
    return "\n".join(out)


def sweep_sections(root: str | os.PathLike[str]) -> list[SweepSection]:
    """One report section per sweep recorded in ``root`` (none when ``root`` holds no sweep)."""
    root = Path(root)
    return [SweepSection(rec.experiment, _md(rec, root), _html(rec)) for rec in find_sweeps(root)]
