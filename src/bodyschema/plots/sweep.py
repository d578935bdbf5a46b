"""One figure per varied parameter: each compared metric against the parameter, with 95% bands.

Drawn from the saved cells only (through :mod:`bodyschema.results.sweep`), never from a live
run.  A numeric parameter gives lines with a shaded confidence band; a categorical one (``left`` /
``right``) gives points with confidence bars.  With several varied parameters, each combination of
the others is its own line.  The paper's value, where it is a number, is a dashed line.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bodyschema.experiments import registry
from bodyschema.plots import new_figure, save_figure
from bodyschema.results.naming import value_text
from bodyschema.results.sweep import CellRow, Stat, SweepRecord, aggregate, summary_rows

__all__ = ["figure_metrics", "sweep_figures", "figure_path", "metric_label", "paper_value"]

MAX_PANELS = 6


def figure_metrics(experiment: str, rows: Sequence[CellRow]) -> list[str]:
    """Metrics drawn: the spec's compared quantities that are numbers, else every scalar metric.

    A metric is drawn only if some complete cell holds a number (or boolean) for it.
    """
    present: list[str] = []
    for r in rows:
        present += [
            k for k, v in r.metrics.items() if isinstance(v, bool | int | float) and k not in present
        ]
    spec = registry.find(experiment)
    compared = [c.key for c in spec.comparisons if c.key in present] if spec else []
    return (compared or present)[:MAX_PANELS]


def figure_path(root: str | Path, experiment: str, key: str) -> Path:
    """``root/figures/<experiment>-<key>.png``."""
    return Path(root) / "figures" / f"{experiment}-{key}.png"


def metric_label(experiment: str, key: str) -> str:
    """The compared quantity's label and unit, or the key when the spec does not compare it."""
    spec = registry.find(experiment)
    for c in spec.comparisons if spec else ():
        if c.key == key:
            return c.label + (f" [{c.unit}]" if c.unit else "")
    return key


def paper_value(experiment: str, key: str, rows: Sequence[CellRow]) -> float | None:
    """The paper's number for metric ``key`` (from the spec, else the runs' ``paper``), if a number."""
    value: Any = None
    spec = registry.find(experiment)
    for c in spec.comparisons if spec else ():
        if c.key == key and c.paper is not None:
            value = c.paper
    if value is None:
        for r in rows:
            if r.paper:
                value = registry.lookup_metric(r.paper, key)
                break
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def sweep_figures(record: SweepRecord) -> list[Path]:
    """Draw ``root/figures/<experiment>-<key>.png`` for every varied key; returns the paths."""
    rows = summary_rows(record)
    stats = aggregate(rows)
    metrics = figure_metrics(record.experiment, rows)
    if not metrics or not record.vary:
        return []
    table: dict[tuple[str, str], Stat] = {(c.label, k): s for c, k, s in stats}
    combos = {r.cell.label: r.cell for r in rows}
    paths = []
    for key, values in record.vary:
        others = [k for k in record.keys if k != key]
        numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
        xs = [float(v) for v in values] if numeric else list(range(len(values)))
        ncols = min(3, len(metrics))
        nrows = -(-len(metrics) // ncols)
        fig, axes = new_figure(nrows, ncols, size=(4.2 * ncols, 3.2 * nrows))
        for i, metric in enumerate(metrics):
            ax = axes[i // ncols, i % ncols]
            lines: dict[tuple[Any, ...], list[tuple[float, Stat | None]]] = {}
            for cell in combos.values():
                p = dict(cell.params)
                rest = tuple(value_text(p[k]) for k in others)
                x = xs[list(values).index(p[key])]
                lines.setdefault(rest, []).append((x, table.get((cell.label, metric))))
            for rest, raw in lines.items():
                pts = sorted(((x, s) for x, s in raw if s is not None), key=lambda t: t[0])
                if not pts:
                    continue
                px = [x for x, _ in pts]
                mean = [s.mean for _, s in pts]
                lo = [s.low if s.n > 1 else s.mean for _, s in pts]
                hi = [s.high if s.n > 1 else s.mean for _, s in pts]
                name = ", ".join(f"{k}={v}" for k, v in zip(others, rest, strict=True)) or "mean"
                if numeric:
                    (ln,) = ax.plot(px, mean, marker="o", label=name)
                    ax.fill_between(px, lo, hi, alpha=0.25, color=ln.get_color(), linewidth=0)
                else:
                    err = [[m - lo_ for m, lo_ in zip(mean, lo, strict=True)],
                           [hi_ - m for m, hi_ in zip(mean, hi, strict=True)]]
                    ax.errorbar(px, mean, yerr=err, fmt="o", capsize=4, label=name)
            paper = paper_value(record.experiment, metric, rows)
            if paper is not None:
                ax.axhline(paper, color="k", linestyle="--", linewidth=1, label="paper")
            if not numeric:
                ax.set_xticks(xs, [value_text(v) for v in values])
                ax.set_xlim(-0.5, len(values) - 0.5)
            ax.set_xlabel(key)
            ax.set_ylabel(metric_label(record.experiment, metric))
            ax.grid(alpha=0.3)
            if i == 0:
                ax.legend(fontsize=7)
        for j in range(len(metrics), nrows * ncols):
            axes[j // ncols, j % ncols].set_visible(False)
        n = len(record.seeds)
        title = f"{record.experiment}: mean over the complete seeds (of {n}), 95% CI (Student t)"
        fig.suptitle(title, fontsize=10)
        paths.append(save_figure(fig, figure_path(record.root, record.experiment, key)))
    return paths
