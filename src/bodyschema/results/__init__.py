"""What a run returns and how it is stored.

A run's result is a :class:`RunResult`: its configuration, seed, scalar/structured ``metrics``, the
paper's values under the same keys (``paper``), and ``series``, a nested mapping of NumPy arrays (the
time series the figures are drawn from).  On disk a run is a folder::

    <out>/<experiment>[/<settings>]/seed-<N>/metrics.json   everything but the series (readable)
    <out>/<experiment>[/<settings>]/seed-<N>/series.h5      the series, one HDF5 dataset per array
    <out>/<experiment>[/<settings>]/seed-<N>/figures/*.png  drawn from the two files above

``<settings>`` names the settings that differ from the defaults (:mod:`bodyschema.results.naming`);
how folders are written, locked and kept is :mod:`bodyschema.results.store`.

Every file is written atomically (a temporary name in the same folder, then ``os.replace``), so an
interrupted run never leaves a half-written file, and a folder with ``metrics.json`` is complete:
``metrics.json`` is written last.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from bodyschema.errors import InputError

__all__ = [
    "RunResult",
    "Series",
    "atomic_path",
    "atomic_write_text",
    "save_run",
    "load_run",
    "is_complete",
    "to_jsonable",
]

Series = dict[str, Any]  # nested: str -> np.ndarray | Series

_UMASK = os.umask(0)
os.umask(_UMASK)


@dataclass
class RunResult:
    """The outcome of one seeded execution of an experiment.

    Attributes:
        experiment: Registered experiment name, e.g. ``"tool-use"``.
        seed: The run seed.
        config: The full configuration as plain data.
        metrics: Our measured quantities (JSON-compatible; NumPy scalars/arrays are converted).
        paper: The paper's values, keyed like ``metrics`` where the paper reports the quantity.
        series: Nested mapping of arrays for figures (stored in ``series.h5``).
        sim_time_s: Simulated robot time covered by the run, in seconds.
        wall_time_s: Wall-clock time the run took, in seconds.
        package_version: bodyschema version that produced the run.
        command: The command line that reproduces the run.
        timings: Wall and CPU times of the run's phases, s (kept out of ``metrics``, which must
            be the same bit for bit for the same seed and config).
        fingerprint: Hash of the package version, its source and the resolved config
            (:func:`bodyschema.results.provenance.fingerprint`); ``""`` for runs made before it.
        provenance: Where the run came from: source, library versions, machine, command, start
            time (:func:`bodyschema.results.provenance.provenance`).
    """

    experiment: str
    seed: int
    config: dict[str, Any]
    metrics: dict[str, Any]
    paper: dict[str, Any] = field(default_factory=dict)
    series: Series = field(default_factory=dict)
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    package_version: str = ""
    command: str = ""
    timings: dict[str, Any] = field(default_factory=dict)
    fingerprint: str = ""
    provenance: dict[str, Any] = field(default_factory=dict)

    @property
    def speedup(self) -> float:
        """How many times faster than robot time the run was (sim time / wall time)."""
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else math.inf

    def header(self) -> dict[str, Any]:
        """The ``metrics.json`` document."""
        return {
            "experiment": self.experiment,
            "seed": self.seed,
            "package_version": self.package_version,
            "config": self.config,
            "metrics": to_jsonable(self.metrics),
            "paper": to_jsonable(self.paper),
            "sim_time_s": float(self.sim_time_s),
            "wall_time_s": float(self.wall_time_s),
            "speedup": float(self.speedup) if math.isfinite(self.speedup) else None,
            "command": self.command,
            "timings": to_jsonable(self.timings),
            "fingerprint": self.fingerprint,
            "provenance": to_jsonable(self.provenance),
        }


def to_jsonable(value: Any) -> Any:
    """Convert NumPy scalars/arrays (and tuples) recursively to JSON-compatible Python values.

    Non-finite floats become ``None`` so the JSON stays standard.
    """
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, np.bool_ | bool):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating | float):
        f = float(value)
        return f if math.isfinite(f) else None
    return value


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; on success rename it onto ``target``.

    On an exception (or interruption) the temporary file is removed and ``target`` is untouched.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    os.chmod(tmp_path, 0o666 & ~_UMASK)  # mkstemp makes 0600; a result file is as readable as any other
    try:
        yield tmp_path
        os.replace(tmp_path, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        raise


def atomic_write_text(target: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``target`` atomically."""
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")


def _write_group(group: h5py.Group, series: Mapping[str, Any]) -> None:
    for key, value in series.items():
        if isinstance(value, Mapping):
            _write_group(group.create_group(str(key)), value)
            continue
        arr = np.asarray(value)
        if arr.dtype.kind in "US":
            group.create_dataset(str(key), data=arr.astype("S"))
        elif arr.dtype.kind == "O":
            raise TypeError(f"series {key!r}: object arrays cannot be stored; use numbers")
        else:
            kw = {"compression": "gzip", "compression_opts": 4} if arr.size > 256 else {}
            group.create_dataset(str(key), data=arr, **kw)


def _read_group(group: h5py.Group) -> Series:
    out: Series = {}
    for key, item in group.items():
        if isinstance(item, h5py.Group):
            out[key] = _read_group(item)
        else:
            arr = item[()]
            if isinstance(arr, np.ndarray) and arr.dtype.kind == "S":
                arr = arr.astype(str)
            elif isinstance(arr, bytes):
                arr = arr.decode()
            out[key] = arr
    return out


def save_run(result: RunResult, directory: str | os.PathLike[str]) -> Path:
    """Write ``series.h5`` then ``metrics.json`` (atomically) into ``directory``.

    Returns:
        The run folder.
    """
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    with atomic_path(d / "series.h5") as tmp:
        with h5py.File(tmp, "w") as f:
            f.attrs["experiment"] = result.experiment
            f.attrs["seed"] = int(result.seed)
            _write_group(f, result.series)
    atomic_write_text(d / "metrics.json", json.dumps(result.header(), indent=2, sort_keys=False))
    return d


def is_complete(directory: str | os.PathLike[str]) -> bool:
    """Whether ``directory`` holds a finished run (``metrics.json`` is written last)."""
    return (Path(directory) / "metrics.json").is_file()


def load_run(directory: str | os.PathLike[str], *, series: bool = True) -> RunResult:
    """Read a run folder written by :func:`save_run`.

    Raises:
        InputError: If the folder is not a complete run or a file is unreadable.
    """
    d = Path(directory)
    mpath = d / "metrics.json"
    if not mpath.is_file():
        raise InputError(f"{d}: no metrics.json; not a finished run folder")
    try:
        doc = json.loads(mpath.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError(f"{mpath}: cannot be read as JSON ({exc})") from None
    for key in ("experiment", "seed", "metrics"):
        if key not in doc:
            raise InputError(f"{mpath}: missing key {key!r}; not a bodyschema metrics file")
    data: Series = {}
    spath = d / "series.h5"
    if series and spath.is_file():
        try:
            with h5py.File(spath, "r") as f:
                data = _read_group(f)
        except OSError as exc:
            raise InputError(f"{spath}: cannot be read as HDF5 ({exc})") from None
    return RunResult(
        experiment=doc["experiment"],
        seed=int(doc["seed"]),
        config=doc.get("config", {}),
        metrics=doc["metrics"],
        paper=doc.get("paper", {}),
        series=data,
        sim_time_s=float(doc.get("sim_time_s") or 0.0),
        wall_time_s=float(doc.get("wall_time_s") or 0.0),
        package_version=doc.get("package_version", ""),
        command=doc.get("command", ""),
        timings=doc.get("timings") or {},
        fingerprint=doc.get("fingerprint") or "",
        provenance=doc.get("provenance") or {},
    )
