"""What runs in a sweep worker: one cell, written atomically as a whole folder.

:func:`run_cell` is the only function a backend ships to its workers (a process of the local pool or
a Ray task), so both backends run exactly the same code and give the same files.  A cell is run by
:func:`bodyschema.runs.execute`, which writes it into a hidden staging folder beside its final one
(``.seed-N.partial``) and renames it onto ``seed-N`` only once the run, its ``metrics.json`` and its
figures are written (:mod:`bodyschema.results.store`).  A cell folder therefore either is complete or
does not exist; a worker killed half-way leaves only the hidden staging folder, which the next attempt
removes first.

Numerical libraries are limited to one thread inside the worker: the parallelism is across cells, and
a fixed thread count keeps floating-point reductions identical whichever backend runs the cell.
"""

from __future__ import annotations

import importlib
import os
import signal
import sys
import sysconfig
import threading
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bodyschema.experiments import registry
from bodyschema.runs import execute

__all__ = ["CellTask", "CellOutcome", "run_cell", "error_line", "spec_module"]


@dataclass(frozen=True)
class CellTask:
    """Everything a worker needs to run one cell (plain, picklable data).

    Attributes:
        index: Position of the cell in the sweep's grid.
        experiment: Registered experiment name.
        seed: Run seed.
        overrides: ``--set`` strings (fixed ones, then the cell's varied values).
        quick: Apply the quick preset first.
        folder: The cell's final run folder.
        spec_module: The module that defines the experiment's
            :class:`~bodyschema.experiments.registry.ExperimentSpec`, so that an experiment
            registered only in the driver (a plug-in, a test) is known in the worker: the worker
            imports it and registers the spec of that name it finds there.
        sys_path: The driver's ``sys.path``, appended in the worker so ``spec_module`` imports.
    """

    index: int
    experiment: str
    seed: int
    overrides: tuple[str, ...]
    quick: bool
    folder: str
    spec_module: str | None = None
    sys_path: tuple[str, ...] = ()


@dataclass
class CellOutcome:
    """What a worker reports back about one cell.

    Attributes:
        index: Position of the cell in the grid.
        ok: Whether the run finished and its folder is complete.
        error: One line ``ExceptionType: message (file:line)`` when it failed.
        traceback: The full traceback when it failed.
        wall_time_s: Time the cell took in the worker, in seconds.
        pid: Process id of the worker that ran it.
    """

    index: int
    ok: bool
    error: str = ""
    traceback: str = ""
    wall_time_s: float = 0.0
    pid: int = field(default_factory=os.getpid)


def spec_module(spec: Any) -> str | None:
    """The name of the module defining ``spec`` (where its ``run`` function lives), or ``None``."""
    module = getattr(getattr(spec, "run", None), "__module__", None)
    return module if isinstance(module, str) and module != "__main__" else None


def _library_dirs() -> tuple[str, ...]:
    paths = sysconfig.get_paths()
    return tuple(str(Path(paths[k]).resolve()) for k in ("stdlib", "purelib", "platlib") if k in paths)


def error_line(exc: BaseException) -> str:
    """``"Type: first line of message (file:line)"``, at the innermost frame outside installed
    libraries (the experiment's own code rather than, say, pydantic's)."""
    msg = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    where = ""
    tb = traceback.extract_tb(exc.__traceback__)
    if tb:
        libs = _library_dirs()
        own = [f for f in tb if not str(Path(f.filename).resolve()).startswith(libs)]
        last = (own or tb)[-1]
        where = f" ({Path(last.filename).name}:{last.lineno})"
    return f"{type(exc).__name__}: {msg}{where}" if msg else f"{type(exc).__name__}{where}"


def _limit_threads() -> Any:
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - threadpoolctl comes with scikit-learn
        return None
    return threadpool_limits(limits=1)


def _ensure_registered(task: CellTask) -> None:
    for p in task.sys_path:
        if p not in sys.path:
            sys.path.append(p)
    if task.spec_module is not None and task.experiment not in registry.registered():
        try:
            module = importlib.import_module(task.spec_module)
        except ImportError:
            module = None
        for value in vars(module).values() if module is not None else ():
            if isinstance(value, registry.ExperimentSpec) and value.name == task.experiment:
                registry.register(value)
                return
    registry.get(task.experiment)


def run_cell(task: CellTask) -> CellOutcome:
    """Run one cell into its staging folder and rename it into place.

    Never raises for a failing experiment: the error comes back in the outcome, so one failing
    cell does not stop the others.
    """
    t0 = time.perf_counter()
    try:
        _ensure_registered(task)
        limits = _limit_threads()
        try:
            execute(task.experiment, task.seed, list(task.overrides), quick=task.quick, folder=task.folder)
        finally:
            if limits is not None:
                limits.restore_original_limits()
    except Exception as exc:
        return CellOutcome(
            task.index, False, error_line(exc), traceback.format_exc(), time.perf_counter() - t0
        )
    return CellOutcome(task.index, True, wall_time_s=time.perf_counter() - t0)


def _watch_parent(parent_pid: int, period_s: float = 0.2) -> None:
    while True:
        if os.getppid() != parent_pid:
            os._exit(1)  # the driver died: stop, leaving only a hidden staging folder
        time.sleep(period_s)


def init_local_worker(parent_pid: int) -> None:
    """Initializer of a local-pool worker.

    The worker ignores Ctrl-C (the driver stops the pool and removes unfinished staging folders) and
    exits when the driver process dies (e.g. SIGKILL), so no orphan keeps writing.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True).start()
