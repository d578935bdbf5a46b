"""Build ``report.md`` and a self-contained ``report.html`` from a results folder.

The report reads only saved runs (``*/seed-*/metrics.json`` and their ``figures/``); it never
simulates.  For every experiment it shows each compared quantity: our value (the mean over seeds
when there are several, with the spread), the paper's value, our target and whether it is met, and
the command that reproduces each run.  Experiments swept in the folder (``<experiment>/sweep.json``)
are shown per parameter value as means with 95% confidence intervals, with the sweep's figures.
"""

from __future__ import annotations

import html
import os
from collections import defaultdict
from collections.abc import Mapping, Sequence
from pathlib import Path

from bodyschema.errors import InputError
from bodyschema.experiments import registry
from bodyschema.report.format import fmt
from bodyschema.report.rows import aggregate_value, comparison_rows
from bodyschema.report.sweep import sweep_sections
from bodyschema.report.table import comparison_table, figure_html
from bodyschema.results import RunResult, atomic_write_text, load_run
from bodyschema.results.store import is_run_folder_name

__all__ = [
    "build_report", "comparison_rows", "find_runs", "aggregate_value", "provenance_note", "settings_of",
]


def find_runs(root: str | os.PathLike[str]) -> list[RunResult]:
    """Every complete run below ``root`` (sorted by experiment, then seed, then folder)."""
    root = Path(root)
    if not root.exists():
        raise InputError(f"{root}: no such folder; give the --out folder of a run or reproduce")
    if not root.is_dir():
        raise InputError(f"{root}: not a folder; give the --out folder of a run or reproduce")
    runs: list[tuple[str, int, str, RunResult]] = []
    for mpath in sorted(root.rglob("metrics.json")):
        if any(part.startswith(".") for part in mpath.relative_to(root).parts):
            continue
        if not is_run_folder_name(mpath.parent.name):  # a stale run moved aside
            continue
        run = load_run(mpath.parent, series=False)
        run.__dict__["folder"] = mpath.parent
        runs.append((run.experiment, run.seed, str(mpath.parent), run))
    runs.sort(key=lambda r: (r[0], r[1], r[2]))
    return [r[3] for r in runs]


def settings_of(run: RunResult) -> str:
    """The settings folder of a found run (``""`` for the defaults): ``tool.length=0.2``, ``quick``."""
    parent = Path(run.__dict__.get("folder", ".")).parent
    return "" if parent.name == run.experiment else parent.name


def _by_experiment(runs: Sequence[RunResult]) -> dict[tuple[str, str], list[RunResult]]:
    groups: dict[tuple[str, str], list[RunResult]] = defaultdict(list)
    for r in runs:
        groups[(r.experiment, settings_of(r))].append(r)
    return dict(groups)


def provenance_note(runs: Sequence[RunResult]) -> str:
    """A warning when runs shown together come from different code or settings, else ``""``."""
    by_fp: dict[str, list[int]] = defaultdict(list)
    for r in runs:
        by_fp[r.fingerprint or "none recorded"].append(r.seed)
    if len(by_fp) < 2:
        return ""
    parts = [
        f"{fp} (seed{'s' if len(seeds) > 1 else ''} {', '.join(map(str, seeds))})"
        for fp, seeds in by_fp.items()
    ]
    return (
        f"Note: these {len(runs)} runs come from {len(by_fp)} different fingerprints (code or settings "
        f"differ): {'; '.join(parts)}."
    )


def _title(name: str, settings: str) -> str:
    return name + (f" ({settings})" if settings else "")


def _figures(run: RunResult) -> list[Path]:
    folder = Path(run.__dict__.get("folder", "."))
    return sorted((folder / "figures").glob("*.png"))


def _timing(runs: Sequence[RunResult]) -> str:
    sim = sum(r.sim_time_s for r in runs)
    wall = sum(r.wall_time_s for r in runs)
    ratio = f"{sim / wall:.1f}x faster than robot time" if wall > 0 else ""
    return f"{len(runs)} run(s); {fmt(sim)} s of robot time in {fmt(wall)} s of wall time ({ratio})"


def _md(groups: Mapping[tuple[str, str], list[RunResult]], root: Path) -> str:
    lines = ["# bodyschema results", ""]
    lines.append(f"Built by `bodyschema report {root}` from the runs saved under this folder.")
    lines.append("")
    for (name, settings), runs in groups.items():
        spec = registry.find(name)
        lines += [f"## {_title(name, settings)}" + (f": {spec.title}" if spec else ""), ""]
        if spec:
            lines += [spec.summary, ""]
        lines += [_timing(runs), ""]
        note = provenance_note(runs)
        if note:
            lines += [note, ""]
        lines += [comparison_table(comparison_rows(runs)).markdown()]
        lines += ["", "Commands:", ""]
        lines += [f"- `{r.command}`" for r in runs if r.command]
        lines.append("")
        figs = _figures(runs[0])
        if figs:
            lines += [f"Figures (seed {runs[0].seed}):", ""]
            for fig in figs:
                rel = os.path.relpath(fig, root)
                lines += [f"![{fig.stem}]({rel})", ""]
    return "\n".join(lines) + "\n"


_CSS = """
body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px 8px;text-align:left}
th{background:#f3f3f3}.pass{color:#070}.FAIL{color:#b00;font-weight:bold}
figure{display:inline-block;margin:.5em}img{max-width:520px;border:1px solid #ddd}
code{background:#f6f6f6;padding:1px 3px}
"""


def _html(groups: Mapping[tuple[str, str], list[RunResult]], root: Path) -> str:
    e = html.escape
    out = [
        "<!doctype html><html><head><meta charset='utf-8'><title>bodyschema results</title>",
        f"<style>{_CSS}</style></head><body><h1>bodyschema results</h1>",
        f"<p>Built by <code>bodyschema report {e(str(root))}</code> from the saved runs.</p>",
    ]
    for (name, settings), runs in groups.items():
        spec = registry.find(name)
        out.append(f"<h2>{e(_title(name, settings))}{': ' + e(spec.title) if spec else ''}</h2>")
        if spec:
            out.append(f"<p>{e(spec.summary)}</p>")
        out.append(f"<p>{e(_timing(runs))}</p>")
        note = provenance_note(runs)
        if note:
            out.append(f"<p class='FAIL'>{e(note)}</p>")
        out.append(comparison_table(comparison_rows(runs)).html())
        out.append("<p>Commands:</p><ul>")
        out += [f"<li><code>{e(r.command)}</code></li>" for r in runs if r.command]
        out.append("</ul>")
        out += [figure_html(fig, f"{fig.stem} (seed {runs[0].seed})") for fig in _figures(runs[0])]
    out.append("</body></html>")
    return "\n".join(out)


def build_report(root: str | os.PathLike[str]) -> tuple[Path, Path]:
    """Write ``root/report.md`` and ``root/report.html`` (figures embedded) atomically.

    Raises:
        InputError: If ``root`` is missing or holds no finished run.
    """
    root = Path(root)
    runs = find_runs(root)
    if not runs:
        raise InputError(f"{root}: no finished runs found (no */seed-*/metrics.json below it)")
    groups = _by_experiment(runs)
    # A sweep folder (`bodyschema sweep`, `reproduce --seeds N`): its experiments are shown per
    # parameter value, as means with 95% confidence intervals (bodyschema.report.sweep).
    sweeps = sweep_sections(root)
    swept = {s.experiment for s in sweeps}
    groups = {key: group for key, group in groups.items() if key[0] not in swept}
    md_text = _md(groups, root) + "".join("\n" + s.md for s in sweeps)
    html_text = _html(groups, root)
    if sweeps:
        tail = "</body></html>"
        html_text = html_text[: -len(tail)] + "\n".join(s.html for s in sweeps) + "\n" + tail
    md_path, html_path = root / "report.md", root / "report.html"
    atomic_write_text(md_path, md_text)
    atomic_write_text(html_path, html_text)
    return md_path, html_path
