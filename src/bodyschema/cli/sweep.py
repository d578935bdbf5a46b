"""The ``bodyschema sweep`` subcommand and ``bodyschema reproduce --seeds N``.

::

    bodyschema sweep EXPERIMENT --vary key=v1,v2,... [--vary ...] [--preset NAME] [--seeds 0:10]
                     [--backend local|ray] [--workers N] [--address ADDR] [--out DIR] [--quick]
                     [--set key=value ...]

Everything is validated before anything runs; a bad key, value or option is one line and exit 2
(raised as :class:`~bodyschema.errors.BodySchemaError`, printed by :func:`bodyschema.cli.main`).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from bodyschema.errors import BodySchemaError, InputError
from bodyschema.experiments import registry
from bodyschema.report import build_report
from bodyschema.sweeps.backends import BACKENDS, make_backend
from bodyschema.sweeps.driver import run_sweep
from bodyschema.sweeps.grid import plan_sweep
from bodyschema.sweeps.presets import all_presets, get_preset

__all__ = ["add_sweep_parser", "cmd_sweep", "reproduce_over_seeds", "print_outcome"]


def _workers(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"workers must be a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"workers must be a positive integer, got {text!r}")
    return value


def add_sweep_parser(sub: Any) -> None:
    """Add the ``sweep`` subcommand to the subparsers ``sub``."""

    sw = sub.add_parser(
        "sweep",
        help="many runs over seeds and parameter values (local process pool or Ray)",
        description="Run EXPERIMENT over the grid of --vary values times --seeds; each cell is an "
        "ordinary run in DIR/<experiment>/<key=value,...>/seed-N. Complete cells are skipped when the "
        "same command is run again. Writes DIR/summary.csv, DIR/aggregate.csv and DIR/figures/.",
    )

    sw.epilog = "presets: " + "; ".join(f"{p.experiment} --preset {p.name} ({p.doc})" for p in all_presets())
    sw.add_argument("experiment", help="experiment name (see `bodyschema list`)")
    sw.add_argument(
        "--vary", action="append", default=[], metavar="KEY=V1,V2,...",
        help="a config key and its values, e.g. --vary tool.length=0.1,0.2 (repeatable: a grid)",
    )
    sw.add_argument("--preset", help="a named sweep of the paper (e.g. tool-use: delay, length)")
    sw.add_argument("--seeds", default="0:10", help="A:B (seeds A..B-1), a list 1,4,7, or a count N "
                    "(default 0:10)")
    sw.add_argument("--backend", default="local", choices=BACKENDS, help="where cells run (default local)")
    sw.add_argument("--workers", type=_workers, default=None, help="cells at a time (default: CPU count)")
    sw.add_argument("--address", default=None, help="Ray cluster address (ray only; default: a local Ray)")
    sw.add_argument("--out", default="sweeps", help="sweep folder (default ./sweeps)")
    sw.add_argument("--quick", action="store_true", help="the experiment's small preset in every cell")
    sw.add_argument(
        "--keep-stale", action="store_true",
        help="keep complete cells made by other code or settings (default: rerun them, old folders kept)",
    )
    sw.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
        help="a fixed config override for every cell (repeatable)",
    )


def print_outcome(outcome: Any, console: Any) -> None:
    """Print what a sweep did, then its failures with their error lines."""
    plan = outcome.plan
    console.print(
        f"{plan.experiment}: {len(plan.cells)} cell(s): {len(outcome.ran)} run, "
        f"{len(outcome.skipped)} already complete, {len(outcome.failures)} failed "
        f"in {outcome.wall_time_s:.1f} s"
    )
    if outcome.stale:
        console.print(
            f"{outcome.stale} complete cell(s) were made by other code or settings (another "
            "fingerprint): run again, their old folders kept as seed-N.stale-<fingerprint> "
            "(--keep-stale keeps them as results instead)"
        )
    if outcome.kept_stale:
        console.print(f"{outcome.kept_stale} cell(s) made by other code or settings kept (--keep-stale)")
    console.print(f"tables: {outcome.summary} and {outcome.aggregate}")
    for fig in outcome.figures:
        console.print(f"figure: {fig}")
    if outcome.failures:
        console.print(
            f"[bold red]{len(outcome.failures)} cell(s) failed[/] (rerun the same command to redo them):"
        )
        for f in outcome.failures:
            console.print(f"  {f.cell}: {f.error}", markup=False, highlight=False)


def cmd_sweep(args: argparse.Namespace, console: Any) -> int:
    """``bodyschema sweep``: exit 0 when every cell is complete, 1 when some failed."""
    vary = list(args.vary)
    if args.preset:
        name = registry.get(args.experiment).name
        vary = list(get_preset(name, args.preset).vary) + vary
    if args.address is not None and args.backend != "ray":
        raise InputError("--address is for --backend ray; drop it or add --backend ray")
    plan = plan_sweep(args.experiment, vary, args.seeds, sets=args.overrides, quick=args.quick, out=args.out)

    backend = make_backend(args.backend, args.workers, args.address)
    console.print(
        f"sweep {plan.experiment}: {len(plan.cells)} cell(s) "
        f"({len(plan.cells) // max(1, len(plan.seeds))} combination(s) x {len(plan.seeds)} seed(s)) "
        f"on the {backend.describe()} -> {Path(plan.root) / plan.experiment}"
    )
    outcome = run_sweep(plan, backend=backend, console=console, keep_stale=args.keep_stale)
    print_outcome(outcome, console)
    return 1 if outcome.failures else 0


def reproduce_over_seeds(
    out: str, seeds: int, quick: bool, console: Any, workers: int | None = None
) -> int:
    """``bodyschema reproduce --seeds N``: every experiment over seeds 0..N-1 on the local backend.

    Each experiment's runs land in ``out/<experiment>/seed-N`` (as ``run`` writes them), then
    ``out/summary.csv``, ``out/aggregate.csv`` and the report with means and 95% CIs.

    Returns:
        0 when every run completed, 1 when some failed.
    """
    names = registry.names()
    if not names:
        raise BodySchemaError("no experiments are registered")
    plans = [plan_sweep(n, [], int(seeds), quick=quick, out=out) for n in names]  # validate all first
    failed = 0
    for plan in plans:
        console.rule(f"[bold]{plan.experiment}: {seeds} seed(s)")
        outcome = run_sweep(plan, backend=make_backend("local", workers), console=console)
        print_outcome(outcome, console)
        failed += len(outcome.failures)
    md, html = build_report(out)
    console.print(f"report: {md} and {html}")
    return 1 if failed else 0
