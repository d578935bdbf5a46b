"""The sweep driver: skip complete cells, run the rest on a backend, survive failures, write tables.

:func:`run_sweep` takes a validated :class:`~bodyschema.sweeps.grid.SweepPlan`:

1. takes an exclusive lock on ``DIR/<experiment>/.sweep.lock`` (one driver per sweep folder);
2. writes the manifest ``DIR/<experiment>/sweep-<keys>.json`` (``sweep.json`` if only seeds vary);
3. skips every cell whose folder holds ``metrics.json`` (complete: cells are renamed into place
   only when whole), removes the hidden staging folders of unfinished ones, and runs the rest with
   at most ``workers`` in flight, drawing a progress bar (done, running, failed, time left);
4. a cell whose experiment raises is recorded as failed with its error line and the others go on;
   a cell whose worker process died is tried once more, then recorded as failed;
5. writes ``summary.csv``, ``aggregate.csv`` and a figure per varied parameter, and the failures
   into the manifest.

On Ctrl-C the workers are stopped, unfinished staging folders removed, and the tables written for
what is complete; running the same command again finishes the sweep.  A driver killed outright
leaves complete cells and hidden staging folders only, and its local workers exit on their own.
"""

from __future__ import annotations

import contextlib
import json
import sys
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bodyschema.errors import InputError
from bodyschema.experiments import registry
from bodyschema.plots.sweep import sweep_figures
from bodyschema.results import atomic_write_text, is_complete
from bodyschema.results.store import discard, exclusive_lock, read_fingerprint, staging_folder
from bodyschema.results.sweep import Cell, find_sweeps, manifest_path
from bodyschema.sweeps.aggregate import write_tables
from bodyschema.sweeps.backends import Backend, WorkerLost, make_backend
from bodyschema.sweeps.grid import SweepPlan
from bodyschema.sweeps.worker import CellOutcome, CellTask, spec_module

__all__ = ["SweepOutcome", "Failure", "run_sweep", "pending_cells"]

POLL_S = 0.25  # how often the driver wakes to refresh the progress bar, in seconds


@dataclass(frozen=True)
class Failure:
    """A cell that did not complete, with its one-line error."""

    cell: Cell
    error: str
    traceback: str = ""


@dataclass
class SweepOutcome:
    """What a sweep did.

    Attributes:
        plan: The sweep.
        ran: Cells run (and completed) now.
        skipped: Cells already complete before this run.
        failures: Cells that failed now.
        wall_time_s: Wall-clock time of the sweep, in seconds.
        summary: Path of ``summary.csv``; ``aggregate``: of ``aggregate.csv``; ``figures``: PNGs.
    """

    plan: SweepPlan
    ran: list[Cell] = field(default_factory=list)
    skipped: list[Cell] = field(default_factory=list)
    failures: list[Failure] = field(default_factory=list)
    wall_time_s: float = 0.0
    summary: Path | None = None
    aggregate: Path | None = None
    figures: list[Path] = field(default_factory=list)
    stale: int = 0
    kept_stale: int = 0


def cell_state(plan: SweepPlan, cell: Cell) -> str:
    """``"complete"`` (done with the plan's fingerprint), ``"stale"`` (done by other code or
    settings) or ``"pending"`` (not done)."""
    folder = cell.folder(plan.root)
    if not is_complete(folder):
        return "pending"
    return "complete" if read_fingerprint(folder) == plan.fingerprint(cell) else "stale"


def pending_cells(plan: SweepPlan, keep_stale: bool = False) -> list[Cell]:
    """The cells of ``plan`` that a run of the sweep would run (stale ones too, unless kept)."""
    keep = {"complete", "stale"} if keep_stale else {"complete"}
    return [c for c in plan.cells if cell_state(plan, c) not in keep]


def _lock(folder: Path) -> contextlib.AbstractContextManager[None]:
    """One driver per sweep folder (``DIR/<experiment>/.sweep.lock``)."""

    def busy(holder: str) -> Exception:
        return InputError(
            f"{folder}: another sweep is writing here right now; wait for it or use another --out"
        )

    return exclusive_lock(folder / ".sweep.lock", busy)


def _write_manifest(plan: SweepPlan, failures: list[Failure], backend: str, state: str) -> None:
    doc = plan.manifest()
    doc["backend"] = backend
    doc["state"] = state
    doc["failures"] = [
        {"cell": f.cell.label, "seed": f.cell.seed, "error": f.error, "traceback": f.traceback}
        for f in failures
    ]
    path = manifest_path(plan.root, plan.experiment, [k for k, _ in plan.vary])
    atomic_write_text(path, json.dumps(doc, indent=2) + "\n")


class _NullProgress:
    def update(self, **_: Any) -> None:
        pass


def _progress(console: Any, total: int, done: int) -> tuple[Any, Callable[..., None]]:
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    prog = Progress(
        TextColumn("[bold]sweep"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("running {task.fields[running]}, [red]failed {task.fields[failed]}[/]"),
        TimeElapsedColumn(),
        TextColumn("left"),
        TimeRemainingColumn(),
        console=console,
        transient=False,
    )
    # Cells already complete start the bar, so they do not count as speed for the time left.
    task = prog.add_task("sweep", total=total, completed=done, running=0, failed=0)

    def update(**kw: Any) -> None:
        prog.update(task, **kw)

    return prog, update


def run_sweep(
    plan: SweepPlan,
    *,
    backend: str | Backend = "local",
    workers: int | None = None,
    address: str | None = None,
    console: Any = None,
    progress: bool = True,
    on_done: Callable[[Cell, CellOutcome], None] | None = None,
    keep_stale: bool = False,
) -> SweepOutcome:
    """Run every incomplete cell of ``plan`` and write the sweep's tables and figures.

    Args:
        plan: A validated sweep (:func:`~bodyschema.sweeps.grid.plan_sweep`).
        backend: ``"local"``, ``"ray"`` or a :class:`~bodyschema.sweeps.backends.Backend`.
        workers: Cells at a time (default: the CPU count).
        address: Ray cluster address (``ray`` only); a local Ray is started without it.
        console: A ``rich.console.Console`` for the progress bar.
        progress: Draw the progress bar.
        on_done: Called in the driver after each finished cell.
        keep_stale: Keep complete cells whose fingerprint differs from this sweep's (made by other
            code or settings) instead of running them again; by default they are rerun and their
            old folders moved aside (``seed-N.stale-<fingerprint>``).

    Returns:
        What ran, what was skipped and what failed, with the paths written.

    Raises:
        InputError: If another driver holds the sweep folder, or the backend cannot start.
    """
    t0 = time.perf_counter()
    be = backend if isinstance(backend, Backend) else make_backend(backend, workers, address)
    outcome = SweepOutcome(plan)
    with _lock(plan.root / plan.experiment):
        todo = _tasks(plan, outcome, keep_stale)
        _write_manifest(plan, [], be.name, "running")
        if progress and console is not None:
            prog, update = _progress(console, len(plan.cells), len(outcome.skipped))
        else:
            prog, update = contextlib.nullcontext(), _NullProgress().update
        inflight: dict[Any, CellTask] = {}
        interrupted = False
        try:
            # Nothing to run: do not start a pool or a Ray for it.
            with prog, be if todo else contextlib.nullcontext():
                _drive(plan, be, todo, inflight, outcome, update, on_done)
        except KeyboardInterrupt:
            interrupted = True
            raise
        finally:
            for task in inflight.values():  # stopped workers leave only staging folders
                discard(staging_folder(task.folder))
            state = "interrupted" if interrupted or inflight else "done"
            _write_manifest(plan, outcome.failures, be.name, state)
            _finish(plan, outcome)
    outcome.wall_time_s = time.perf_counter() - t0
    return outcome


def _tasks(plan: SweepPlan, outcome: SweepOutcome, keep_stale: bool) -> list[CellTask]:
    """The cells to run, as worker tasks; complete cells (and stale ones, if kept) are skipped."""
    module = spec_module(registry.get(plan.experiment))
    todo = []
    for idx, cell in enumerate(plan.cells):
        folder = cell.folder(plan.root)
        state = cell_state(plan, cell)
        if state == "complete" or (state == "stale" and keep_stale):
            outcome.skipped.append(cell)
            outcome.kept_stale += state == "stale"
            continue
        outcome.stale += state == "stale"
        discard(staging_folder(folder))
        todo.append(
            CellTask(
                index=idx,
                experiment=plan.experiment,
                seed=cell.seed,
                overrides=tuple(plan.overrides(cell)),
                quick=plan.quick,
                folder=str(folder.resolve()),
                spec_module=module,
                sys_path=tuple(sys.path),
            )
        )
    return todo


def _drive(
    plan: SweepPlan,
    be: Backend,
    todo: list[CellTask],
    inflight: dict[Any, CellTask],
    outcome: SweepOutcome,
    update: Callable[..., None],
    on_done: Callable[[Cell, CellOutcome], None] | None,
) -> None:
    """Keep the backend's workers busy until every task has an outcome (a lost worker: one retry)."""
    attempts: dict[int, int] = {}
    queue = deque(todo)
    while queue or inflight:
        while queue and len(inflight) < be.workers:
            task = queue.popleft()
            inflight[be.submit(task)] = task
        update(running=len(inflight))
        for handle in be.wait(list(inflight), POLL_S):
            task = inflight.pop(handle)
            cell = plan.cells[task.index]
            try:
                res = be.result(handle)
            except WorkerLost as exc:
                attempts[task.index] = attempts.get(task.index, 0) + 1
                if attempts[task.index] < 2:
                    queue.appendleft(task)
                    continue
                res = CellOutcome(
                    task.index, False, f"WorkerLost: the worker process died twice running this cell ({exc})"
                )
            if res.ok:
                outcome.ran.append(cell)
            else:
                outcome.failures.append(Failure(cell, res.error, res.traceback))
            if on_done is not None:
                on_done(cell, res)
            update(
                completed=len(outcome.skipped) + len(outcome.ran) + len(outcome.failures),
                failed=len(outcome.failures),
                running=len(inflight),
            )


def _finish(plan: SweepPlan, outcome: SweepOutcome) -> None:
    outcome.summary, outcome.aggregate = write_tables(plan.root)
    keys = [k for k, _ in plan.vary]
    for rec in find_sweeps(plan.root):
        if rec.experiment == plan.experiment and rec.keys == keys:
            outcome.figures = sweep_figures(rec)
