"""The ``bodyschema`` command line.

::

    bodyschema list                                   experiments and their parameters
    bodyschema run EXPERIMENT [--seed N] [--set key=value ...] [--out DIR] [--quick] [--video]
    bodyschema reproduce [--out DIR] [--quick]        every experiment at paper settings + the report
    bodyschema reproduce --seeds N [--workers N]      ... over seeds 0..N-1, means with 95% CIs
    bodyschema sweep EXPERIMENT --vary key=v1,v2 [--seeds 0:10] [--backend local|ray] [--out DIR]
    bodyschema report DIR                             report.md and report.html from saved runs
    bodyschema runs DIR                               the runs under DIR and their state

A :class:`~bodyschema.errors.BodySchemaError` (bad config value, unknown name, unreadable file) is
printed as one line on stderr with exit code 2; anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
)

from bodyschema._version import __version__
from bodyschema.cli.sweep import add_sweep_parser, cmd_sweep, reproduce_over_seeds
from bodyschema.config import describe
from bodyschema.errors import BodySchemaError
from bodyschema.experiments import registry
from bodyschema.report import build_report
from bodyschema.report.format import fmt
from bodyschema.report.rows import comparison_rows
from bodyschema.report.runs import list_runs, runs_table
from bodyschema.report.table import Table, comparison_table
from bodyschema.results import load_run
from bodyschema.runs import execute, plan_run

__all__ = ["main", "build_parser"]


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"bodyschema: error: {message} (see `{self.prog} --help`)\n")


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"seed must be a non-negative integer, got {text!r}"
        ) from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"seed must be a non-negative integer, got {text!r}")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``bodyschema`` command."""

    p = _Parser(
        prog="bodyschema", description="Developmental body-schema learning in simulated robots."
    )
    p.add_argument("--version", action="version", version=f"bodyschema {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    ls = sub.add_parser(
        "list", help="experiments and their parameters (default, unit, paper value)"
    )
    ls.add_argument("experiment", nargs="?", help="show only this experiment")

    run = sub.add_parser("run", help="one seeded run of an experiment")
    run.add_argument("experiment", help="experiment name (see `bodyschema list`)")
    run.add_argument("--seed", type=_seed, default=0, help="run seed (default 0)")
    run.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config value by dotted key, e.g. --set tool.length=0.15 (repeatable)",
    )
    run.add_argument("--out", default="results", help="results folder (default ./results)")
    run.add_argument(
        "--quick", action="store_true", help="small preset (for tests and a first look)"
    )
    run.add_argument(
        "--video", action="store_true", help="also write video.mp4 of the camera stream"
    )
    run.add_argument(
        "--overwrite", action="store_true",
        help="run again even if a complete run of the same code and settings is in --out",
    )

    rep = sub.add_parser("reproduce", help="every experiment at paper settings, then the report")
    rep.add_argument("--out", default="results", help="results folder (default ./results)")
    rep.add_argument("--quick", action="store_true", help="small presets")
    rep.add_argument("--seed", type=_seed, default=0, help="run seed (default 0)")
    rep.add_argument(
        "--seeds", type=_seed, default=None, metavar="N",
        help="run every experiment over seeds 0..N-1 (local process pool) and report means with 95%% CIs",
    )
    rep.add_argument(
        "--workers", type=_seed, default=None, help="with --seeds: runs at a time (default: CPUs)"
    )


    add_sweep_parser(sub)

    rp = sub.add_parser("report", help="report.md and report.html from saved results")
    rp.add_argument("dir", help="a results folder written by run or reproduce")

    rs = sub.add_parser("runs", help="the runs under a folder: settings, seed, status, fingerprint, times")
    rs.add_argument("dir", help="a results folder written by run, reproduce or sweep")
    return p


class _ProgressSink:
    """Draws one rich progress bar per experiment phase."""

    def __init__(self, progress: Progress) -> None:
        self.progress = progress
        self.tasks: dict[str, TaskID] = {}

    def on_phase(self, name: str, total: int | None) -> None:
        self.tasks[name] = self.progress.add_task(name, total=total)

    def on_progress(self, name: str, done: int, total: int | None) -> None:
        if name not in self.tasks:
            self.on_phase(name, total)
        self.progress.update(self.tasks[name], completed=done, total=total)


def _progress(console: Console) -> Progress:
    return Progress(
        TextColumn("[bold]{task.description:<34}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=console,
        transient=False,
    )


def _run_one(
    name: str,
    seed: int,
    overrides: Sequence[str],
    out: str,
    quick: bool,
    video: bool,
    console: Console,
    overwrite: bool = False,
) -> Any:
    plan = plan_run(name, seed, overrides, quick=quick, out=out)  # validate before any work or output
    if plan.state == "complete" and not overwrite:
        console.print(f"{name} seed {seed}: already complete in {plan.folder} (same code and settings; "
                      "--overwrite runs it again)")
        return load_run(plan.folder, series=False)
    if plan.estimate is not None:
        console.print(
            f"{name} seed {seed}: about {plan.estimate.robot_time_s:.0f} s of robot time and "
            f"{plan.estimate.memory_bytes / 2**20:.0f} MiB of memory (estimated from the settings)"
        )
    if plan.state == "stale":
        console.print(f"{plan.folder} holds a run of other code or settings: it is kept beside the new one "
                      f"as {plan.folder.name}.stale-<fingerprint>")
    with _progress(console) as progress:
        sink = _ProgressSink(progress)
        ctx = registry.RunContext(on_progress=sink.on_progress, on_phase=sink.on_phase, video=video)
        _, folder = execute(name, seed, overrides, quick=quick, out=out, ctx=ctx, overwrite=overwrite)
    saved = load_run(folder, series=False)
    title = f"{name}, seed {seed}: ours beside the paper"
    console.print(comparison_table(comparison_rows([saved]), title).rich())
    console.print(
        f"robot time {saved.sim_time_s:.1f} s in {saved.wall_time_s:.1f} s wall time: "
        f"[bold]{saved.speedup:.1f}x faster than robot time[/]"
    )
    console.print(f"results: {folder}")
    return saved


def _cmd_list(args: argparse.Namespace, console: Console) -> int:
    names = [args.experiment] if args.experiment else registry.names()
    for name in names:
        spec = registry.get(name)
        columns = ["key", "default", "unit", "symbol", "paper", "meaning"]
        t = Table(columns, title=f"{spec.name}: {spec.title}")
        for row in describe(spec.config_cls):
            t.add(
                row["key"],
                fmt(row["default"]),
                row["unit"],
                row["symbol"] or "",
                fmt(row["paper"]) if row["paper"] is not None else "",
                row["doc"],
            )
        console.print(t.rich())
    return 0


def _cmd_run(args: argparse.Namespace, console: Console) -> int:
    _run_one(args.experiment, args.seed, args.overrides, args.out, args.quick, args.video, console,
             overwrite=args.overwrite)
    return 0


def _cmd_reproduce(args: argparse.Namespace, console: Console) -> int:
    if args.seeds is not None:
        if args.seeds < 1:
            raise BodySchemaError(f"--seeds {args.seeds}: give at least 1 seed")
        return reproduce_over_seeds(args.out, args.seeds, args.quick, console, workers=args.workers or None)

    names = registry.names()
    if not names:
        raise BodySchemaError("no experiments are registered")
    for name in names:
        console.rule(f"[bold]{name}")
        _run_one(name, args.seed, [], args.out, args.quick, False, console)
    md, html = build_report(args.out)
    console.print(f"report: {md} and {html}")
    return 0


def _cmd_report(args: argparse.Namespace, console: Console) -> int:

    md, html = build_report(Path(args.dir))
    console.print(f"report: {md} and {html}")
    return 0


def _cmd_sweep(args: argparse.Namespace, console: Console) -> int:

    return cmd_sweep(args, console)


def _cmd_runs(args: argparse.Namespace, console: Console) -> int:
    rows = list_runs(Path(args.dir))
    if not rows:
        console.print(f"{args.dir}: no runs")
        return 0
    console.print(runs_table(rows).rich())
    return 0


_COMMANDS = {
    "list": _cmd_list,
    "run": _cmd_run,
    "reproduce": _cmd_reproduce,
    "report": _cmd_report,
    "runs": _cmd_runs,
    "sweep": cmd_sweep,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``bodyschema`` command; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    console = Console(highlight=False)
    try:
        return _COMMANDS[args.command](args, console)
    except BodySchemaError as exc:
        print(f"bodyschema: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(
            "bodyschema: interrupted; finished runs are kept, the unfinished one left no files",
            file=sys.stderr,
        )
        return 130


if __name__ == "__main__":
    sys.exit(main())
