"""Where the cells of a sweep run: a local process pool, or Ray, behind one small interface.

A :class:`Backend` runs :func:`~bodyschema.sweeps.worker.run_cell` on
:class:`~bodyschema.sweeps.worker.CellTask` objects: :meth:`Backend.submit` starts one,
:meth:`Backend.wait` returns the handles that finished, :meth:`Backend.result` gives a finished
cell's :class:`~bodyschema.sweeps.worker.CellOutcome` or raises :class:`WorkerLost` when the process
running it died.  Both backends ship the same function, so their result files are identical.

- :class:`LocalBackend`: a :class:`concurrent.futures.ProcessPoolExecutor` with the ``spawn`` start
  method (each worker starts a fresh interpreter and creates its own MuJoCo renderer).  A worker
  that dies breaks the pool; the backend starts a new pool for the remaining cells.
- :class:`RayBackend`: Ray tasks of one CPU each, on an existing cluster (``address``) or on a local
  Ray started for the sweep (``num_cpus = workers``, no dashboard) and shut down after it.
"""

from __future__ import annotations

import abc
import concurrent.futures as cf
import logging
import multiprocessing
import os
from collections.abc import Sequence
from types import TracebackType
from typing import Any

from bodyschema.errors import InputError
from bodyschema.sweeps.worker import CellOutcome, CellTask, init_local_worker, run_cell

__all__ = ["Backend", "LocalBackend", "RayBackend", "WorkerLost", "make_backend", "BACKENDS"]

BACKENDS = ("local", "ray")
RAY_HINT = "pip install 'bodyschema[ray]'"


class WorkerLost(Exception):
    """The process running a cell died (killed, out of memory, crashed) before reporting back."""


class Backend(abc.ABC):
    """Runs sweep cells; use as a context manager (``with backend: ...``).

    Args:
        workers: How many cells run at the same time.
    """

    name = "backend"

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise InputError(f"--workers {workers}: must be at least 1")
        self.workers = int(workers)

    def __enter__(self) -> Backend:
        self.start()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close(interrupted=exc is not None)

    @abc.abstractmethod
    def start(self) -> None:
        """Start the workers (or connect to them)."""

    @abc.abstractmethod
    def close(self, interrupted: bool = False) -> None:
        """Stop the workers; when ``interrupted``, without waiting for running cells."""

    @abc.abstractmethod
    def submit(self, task: CellTask) -> Any:
        """Start ``task``; returns a handle."""

    @abc.abstractmethod
    def wait(self, handles: Sequence[Any], timeout: float) -> list[Any]:
        """The handles among ``handles`` that finished, waiting at most ``timeout`` seconds."""

    @abc.abstractmethod
    def result(self, handle: Any) -> CellOutcome:
        """The outcome of a finished handle.

        Raises:
            WorkerLost: If the worker process died while running the cell.
        """

    def describe(self) -> str:
        """One line: backend and worker count."""
        return f"{self.name} backend, {self.workers} worker(s)"


class LocalBackend(Backend):
    """A process pool on this machine (``spawn`` start method)."""

    name = "local"

    def __init__(self, workers: int | None = None) -> None:
        super().__init__(workers or os.cpu_count() or 1)
        self._pool: cf.ProcessPoolExecutor | None = None

    def start(self) -> None:
        ctx = multiprocessing.get_context("spawn")
        self._pool = cf.ProcessPoolExecutor(
            max_workers=self.workers,
            mp_context=ctx,
            initializer=init_local_worker,
            initargs=(os.getpid(),),
        )

    def _terminate(self) -> None:
        pool = self._pool
        if pool is None:
            return
        procs = list(getattr(pool, "_processes", {}).values())  # no public API before 3.14
        for p in procs:
            if p.is_alive():
                p.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            p.join(timeout=5)

    def close(self, interrupted: bool = False) -> None:
        if self._pool is None:
            return
        if interrupted:
            self._terminate()
        else:
            self._pool.shutdown(wait=True)
        self._pool = None

    def submit(self, task: CellTask) -> cf.Future[CellOutcome]:
        if self._pool is None:
            self.start()
        assert self._pool is not None
        try:
            return self._pool.submit(run_cell, task)
        except cf.process.BrokenProcessPool:
            self._restart()
            assert self._pool is not None
            return self._pool.submit(run_cell, task)

    def _restart(self) -> None:
        self._terminate()
        self._pool = None
        self.start()

    def wait(self, handles: Sequence[Any], timeout: float) -> list[Any]:
        done, _ = cf.wait(list(handles), timeout=timeout, return_when=cf.FIRST_COMPLETED)
        return list(done)

    def result(self, handle: cf.Future[CellOutcome]) -> CellOutcome:
        try:
            return handle.result()
        except cf.process.BrokenProcessPool as exc:
            raise WorkerLost(f"a worker process died ({exc})") from None


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise InputError(f"--backend ray needs Ray, which is not installed; {RAY_HINT}") from None
    return ray


class RayBackend(Backend):
    """Ray tasks of one CPU each.

    Args:
        workers: Cells at a time; also ``num_cpus`` of the local Ray started when ``address`` is
            ``None``.
        address: Address of an existing Ray cluster (``"auto"``, ``"ray://host:10001"``, ...);
            bodyschema must be installed on its nodes, and the sweep folder must be on a file
            system every node sees (cells are written by the workers).
    """

    name = "ray"

    def __init__(self, workers: int | None = None, address: str | None = None) -> None:
        super().__init__(workers or os.cpu_count() or 1)
        self.address = address
        self._ray = _ray()
        self._started = False
        self._remote: Any = None

    def start(self) -> None:
        ray = self._ray
        if ray.is_initialized():
            self._started = False
        elif self.address is None:
            try:
                ray.init(
                    num_cpus=self.workers,
                    include_dashboard=False,
                    log_to_driver=False,
                    logging_level=logging.ERROR,
                    configure_logging=True,
                )
            except (RuntimeError, ConnectionError, OSError) as exc:
                first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
                raise InputError(
                    f"--backend ray: a local Ray could not be started ({first}); "
                    "try --backend local, or start Ray yourself and pass --address"
                ) from None
            self._started = True
        else:
            try:
                ray.init(address=self.address, log_to_driver=False, logging_level=logging.ERROR)
            except ConnectionError as exc:
                raise InputError(
                    f"--address {self.address}: cannot connect to a Ray cluster ({exc}); "
                    "check the address, or leave --address out to start a local Ray"
                ) from None
            self._started = True
        # Failed cells report their error; a lost worker is retried by the driver, not by Ray.
        self._remote = ray.remote(num_cpus=1, max_retries=0)(run_cell)

    def close(self, interrupted: bool = False) -> None:
        if self._started:
            self._ray.shutdown()
            self._started = False

    def submit(self, task: CellTask) -> Any:
        if self._remote is None:
            self.start()
        return self._remote.remote(task)

    def wait(self, handles: Sequence[Any], timeout: float) -> list[Any]:
        ready, _ = self._ray.wait(list(handles), num_returns=1, timeout=timeout)
        return list(ready)

    def result(self, handle: Any) -> CellOutcome:
        from ray.exceptions import RayError

        try:
            return self._ray.get(handle)
        except RayError as exc:
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
            raise WorkerLost(f"{type(exc).__name__}: {first}") from None

    def describe(self) -> str:
        where = f"cluster at {self.address}" if self.address else "a local Ray"
        return f"ray backend on {where}, {self.workers} task(s) at a time"


def make_backend(name: str, workers: int | None = None, address: str | None = None) -> Backend:
    """The backend called ``name`` (``"local"`` or ``"ray"``).

    Raises:
        InputError: For an unknown backend, ``address`` with ``local``, or Ray not installed.
    """
    if name == "local":
        if address is not None:
            raise InputError("--address is for --backend ray; drop it or add --backend ray")
        return LocalBackend(workers)
    if name == "ray":
        return RayBackend(workers, address)
    raise InputError(f"--backend {name!r}: unknown; use one of {', '.join(BACKENDS)}")
