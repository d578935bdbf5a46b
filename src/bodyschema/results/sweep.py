"""A sweep as recorded on disk: its manifest, its cells and their statistics (reading only).

Written by :mod:`bodyschema.sweeps` (grid, driver, tables); read by the plots, the report and the
sweeps alike, so it lives with the run record at the bottom of the layers.  Folder layout below a
sweep folder ``DIR``::

    DIR/<experiment>/<key1=v1,key2=v2>/seed-<N>/   one cell: an ordinary run folder, as `run` writes it
    DIR/<experiment>/seed-<N>/                     the same when nothing is varied (a seeds-only sweep)
    DIR/<experiment>/sweep-<key1,key2>.json        the sweep's manifest (grid, seeds, failures);
                                                   sweep.json for a seeds-only sweep

Over the ``n`` complete seeds of a combination, :func:`mean_ci` gives the mean, the sample standard
deviation (``ddof=1``), ``sem = sd / sqrt(n)`` and the 95% interval ``mean +- t_{0.975, n-1} sem``.
"""

from __future__ import annotations

import itertools
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from scipy import stats

from bodyschema.errors import InputError
from bodyschema.results.naming import cell_label, config_label, override_text, value_text

__all__ = [
    "MANIFEST",
    "manifest_path",
    "Cell",
    "expand_grid",
    "SweepRecord",
    "CellRow",
    "Stat",
    "mean_ci",
    "scalar_metrics",
    "is_timing",
    "find_sweeps",
    "load_sweep",
    "summary_rows",
    "aggregate",
]


@dataclass(frozen=True)
class Cell:
    """One seeded run of a sweep.

    Attributes:
        experiment: Registered experiment name.
        params: The varied ``(dotted key, value)`` pairs, in ``--vary`` order.
        seed: Run seed.
    """

    experiment: str
    params: tuple[tuple[str, Any], ...]
    seed: int
    where: str | None = None

    @property
    def label(self) -> str:
        """Name of the parameter combination (``""`` when nothing is varied)."""
        return cell_label(self.params)

    @property
    def folder_label(self) -> str:
        """Folder name of the cell's settings: ``where`` (the settings that differ from the defaults,
        as a single run names them) or, for sweeps recorded without it, the combination's name."""
        return self.label if self.where is None else self.where

    @property
    def overrides(self) -> list[str]:
        """The varied values as ``--set`` strings."""
        return [override_text(k, v) for k, v in self.params]

    def folder(self, root: str | Path) -> Path:
        """The run folder of this cell below the sweep folder ``root``."""
        base = Path(root) / self.experiment
        if self.folder_label:
            base = base / self.folder_label
        return base / f"seed-{self.seed}"

    def __str__(self) -> str:
        where = ", ".join(f"{k}={value_text(v)}" for k, v in self.params)
        return f"{self.experiment} [{where}] seed {self.seed}" if where else (
            f"{self.experiment} seed {self.seed}"
        )


def expand_grid(
    experiment: str,
    vary: Sequence[tuple[str, Sequence[Any]]],
    seeds: Iterable[int],
    *,
    fixed: Sequence[tuple[str, Any]] = (),
    base: Mapping[str, Any] | None = None,
    quick: bool = False,
) -> tuple[Cell, ...]:
    """Every combination of the varied values (in ``--vary`` order, last key fastest) times seeds.

    Args:
        experiment: Registered experiment name.
        vary: ``(dotted key, values)`` per varied parameter.
        seeds: The seeds of every combination.
        fixed: The ``--set`` settings of every cell, as the config holds them.
        base: The values settings are compared with to name a cell's folder (the defaults, or the
            quick preset's); ``None`` names folders by the varied values only (older sweeps).
        quick: Whether the quick preset applies.
    """
    keys = [k for k, _ in vary]
    seeds = tuple(seeds)
    cells: list[Cell] = []
    for combo in itertools.product(*[tuple(v) for _, v in vary]):
        params = tuple(zip(keys, combo, strict=True))
        where = None if base is None else config_label([*fixed, *params], base, quick)
        cells.extend(Cell(experiment, params, int(s), where) for s in seeds)
    return tuple(cells)


MANIFEST = "sweep.json"


def manifest_path(root: str | Path, experiment: str, keys: Sequence[str]) -> Path:
    """Where a sweep's manifest lives: ``root/<experiment>/sweep.json`` for a seeds-only sweep,
    ``root/<experiment>/sweep-<key1,key2>.json`` otherwise, so sweeps of the same experiment over
    different keys (e.g. two paper presets) share one folder and one report."""
    name = MANIFEST if not keys else "sweep-" + cell_label([(k, "") for k in keys]).replace("=", "") + ".json"
    return Path(root) / experiment / name


@dataclass(frozen=True)
class Stat:
    """Mean, spread and 95% confidence interval of one metric over seeds."""

    n: int
    mean: float
    sd: float
    sem: float
    half_width: float

    @property
    def low(self) -> float:
        return self.mean - self.half_width

    @property
    def high(self) -> float:
        return self.mean + self.half_width


def mean_ci(values: Sequence[float], level: float = 0.95) -> Stat | None:
    """Mean and Student-t confidence interval of ``values`` (non-finite values are dropped).

    Args:
        values: One number per seed.
        level: Confidence level of the two-sided interval.

    Returns:
        ``None`` without finite values; with one value the spread is NaN.
    """
    xs = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    n = len(xs)
    if n == 0:
        return None
    mean = math.fsum(xs) / n
    if n == 1:
        return Stat(1, mean, math.nan, math.nan, math.nan)
    sd = math.sqrt(math.fsum((x - mean) ** 2 for x in xs) / (n - 1))
    sem = sd / math.sqrt(n)
    t = float(stats.t.ppf(0.5 + level / 2.0, n - 1))
    return Stat(n, mean, sd, sem, t * sem)


def is_timing(key: str) -> bool:
    """Whether a dotted metric key is a wall-clock timing (any part containing ``wall_time``)."""
    return any("wall_time" in part for part in key.split("."))


def scalar_metrics(metrics: Mapping[str, Any], prefix: str = "", timings: bool = False) -> dict[str, Any]:
    """Flatten nested metrics to ``{dotted key: number or bool}``; lists and text are left out.

    Args:
        metrics: A run's ``metrics``.
        prefix: Prepended to every key.
        timings: Keep wall-clock timings (:func:`is_timing`); they differ from run to run, so the
            sweep tables leave them out to stay identical across backends and reruns.
    """
    out: dict[str, Any] = {}
    for k, v in metrics.items():
        key = f"{prefix}{k}"
        if not timings and is_timing(key):
            continue
        if isinstance(v, Mapping):
            out.update(scalar_metrics(v, key + ".", timings))
        elif isinstance(v, bool | int | float) or v is None:
            out[key] = v
    return out


@dataclass
class SweepRecord:
    """A sweep as recorded on disk: its manifest and the grid it describes."""

    root: Path
    experiment: str
    vary: list[tuple[str, list[Any]]]
    seeds: list[int]
    quick: bool
    sets: list[str]
    command: str
    failures: dict[tuple[str, int], str] = field(default_factory=dict)
    backend: str = ""
    fixed: list[tuple[str, Any]] = field(default_factory=list)
    base: dict[str, Any] | None = None

    @property
    def keys(self) -> list[str]:
        return [k for k, _ in self.vary]

    def cells(self) -> tuple[Cell, ...]:
        return expand_grid(
            self.experiment, self.vary, self.seeds, fixed=self.fixed, base=self.base, quick=self.quick
        )


@dataclass
class CellRow:
    """One cell of a recorded sweep, with its metrics when complete."""

    cell: Cell
    status: str
    metrics: dict[str, Any]
    sim_time_s: float | None = None
    error: str = ""
    paper: dict[str, Any] = field(default_factory=dict)


def load_sweep(manifest: str | Path) -> SweepRecord:
    """Read a sweep manifest (``sweep.json`` / ``sweep-<keys>.json``).

    Raises:
        InputError: If it cannot be read or lacks the sweep's keys.
    """
    path = Path(manifest)
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        failures = {(f["cell"], int(f["seed"])): f["error"] for f in doc.get("failures", [])}
        return SweepRecord(
            root=path.parent.parent,
            experiment=doc["experiment"],
            vary=[(k, list(v)) for k, v in doc["vary"]],
            seeds=[int(s) for s in doc["seeds"]],
            quick=bool(doc.get("quick", False)),
            sets=list(doc.get("sets", [])),
            command=doc.get("command", ""),
            failures=failures,
            backend=doc.get("backend", ""),
            fixed=[(k, v) for k, v in doc.get("fixed", [])],
            base=doc.get("base"),
        )
    except (OSError, json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
        raise InputError(f"{path}: not a readable sweep manifest ({exc})") from None


def find_sweeps(root: str | Path) -> list[SweepRecord]:
    """Every sweep recorded in ``root`` (``root/<experiment>/sweep*.json``), by experiment and keys."""
    root = Path(root)
    return [load_sweep(p) for p in sorted(root.glob("*/sweep*.json"))]


def _read_metrics(folder: Path) -> dict[str, Any] | None:
    path = folder / "metrics.json"
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError(f"{path}: cannot be read as JSON ({exc})") from None


def summary_rows(record: SweepRecord) -> list[CellRow]:
    """The state of every cell of ``record`` as found on disk, in grid order."""
    rows = []
    for cell in record.cells():
        doc = _read_metrics(cell.folder(record.root))
        if doc is not None:
            rows.append(
                CellRow(
                    cell, "ok", scalar_metrics(doc.get("metrics", {})),
                    doc.get("sim_time_s"), paper=doc.get("paper", {}) or {},
                )
            )
        elif (cell.label, cell.seed) in record.failures:
            rows.append(CellRow(cell, "failed", {}, error=record.failures[(cell.label, cell.seed)]))
        else:
            rows.append(CellRow(cell, "missing", {}))
    return rows


def _combos(rows: Sequence[CellRow]) -> dict[str, list[CellRow]]:
    groups: dict[str, list[CellRow]] = {}
    for r in rows:
        groups.setdefault(r.cell.label, []).append(r)
    return groups


def aggregate(rows: Sequence[CellRow]) -> list[tuple[Cell, str, Stat]]:
    """``(first cell of the combination, metric, Stat)`` per parameter combination and metric."""
    out: list[tuple[Cell, str, Stat]] = []
    for members in _combos(rows).values():
        ok = [r for r in members if r.status == "ok"]
        keys: list[str] = []
        for r in ok:
            keys += [k for k in r.metrics if k not in keys]
        for key in keys:
            vals = [r.metrics.get(key) for r in ok]
            nums = [float(v) for v in vals if isinstance(v, bool | int | float)]
            st = mean_ci(nums)
            if st is not None:
                out.append((members[0].cell, key, st))
    return out


