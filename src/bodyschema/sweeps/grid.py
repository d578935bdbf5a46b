"""The grid of a sweep: parameter values times seeds, validated, each cell with its own folder.

A sweep varies dotted config keys of one experiment over lists of values (``--vary key=v1,v2``) and
repeats every combination over seeds (``--seeds 0:10``).  :func:`plan_sweep` parses and validates
everything against the experiment's config *before* anything runs, and expands the grid into
:class:`Cell` objects, one seeded run each.

Folders, manifests and their names are described in :mod:`bodyschema.results.sweep` and
:mod:`bodyschema.results.naming`.
"""

from __future__ import annotations

import itertools
import shlex
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bodyschema.config import apply_overrides, flatten, parse_assignment
from bodyschema.errors import ConfigError, InputError
from bodyschema.experiments import registry
from bodyschema.results.naming import cell_label, same_value, value_text
from bodyschema.results.provenance import fingerprint
from bodyschema.results.sweep import Cell, expand_grid
from bodyschema.runs import build_config

__all__ = [
    "SweepPlan",
    "parse_vary",
    "parse_seeds",
    "plan_sweep",
]

@dataclass(frozen=True)
class SweepPlan:
    """A validated sweep: what to run and where.

    Attributes:
        experiment: Registered experiment name.
        vary: ``(dotted key, values)`` per varied parameter; values as the config holds them.
        seeds: The seeds every combination is run with.
        sets: Fixed ``--set`` overrides applied to every cell (after the quick preset).
        quick: Whether the experiment's quick preset is applied first.
        root: The sweep folder.
        cells: The expanded grid (parameter combinations outer, seeds inner).
    """

    experiment: str
    vary: tuple[tuple[str, tuple[Any, ...]], ...]
    seeds: tuple[int, ...]
    sets: tuple[str, ...] = ()
    quick: bool = False
    root: Path = Path("sweeps")
    cells: tuple[Cell, ...] = field(default=())
    fixed: tuple[tuple[str, Any], ...] = ()
    base: dict[str, Any] = field(default_factory=dict)
    fingerprints: dict[str, str] = field(default_factory=dict)

    def overrides(self, cell: Cell) -> list[str]:
        """All ``--set`` strings of a cell: the fixed ones, then its varied values."""
        return [*self.sets, *cell.overrides]

    def command(self) -> str:
        """The ``bodyschema sweep`` command that reproduces this sweep."""
        parts = ["bodyschema", "sweep", self.experiment]
        for key, values in self.vary:
            parts += ["--vary", f"{key}=" + ",".join(value_text(v) for v in values)]
        parts += ["--seeds", _seeds_text(self.seeds)]
        for s in self.sets:
            parts += ["--set", s]
        if self.quick:
            parts.append("--quick")
        parts += ["--out", str(self.root)]
        return " ".join(shlex.quote(p) for p in parts)

    def manifest(self) -> dict[str, Any]:
        """The plan as plain data (written to the sweep's manifest)."""
        return {
            "experiment": self.experiment,
            "vary": [[k, list(v)] for k, v in self.vary],
            "seeds": list(self.seeds),
            "sets": list(self.sets),
            "quick": self.quick,
            "command": self.command(),
            "fixed": [[k, v] for k, v in self.fixed],
            "base": self.base,
        }

    def fingerprint(self, cell: Cell) -> str:
        """The fingerprint a complete run of ``cell`` must carry to count as current."""
        return self.fingerprints[cell.label]


def _seeds_text(seeds: Sequence[int]) -> str:
    s = list(seeds)
    if s and s == list(range(s[0], s[-1] + 1)):
        return f"{s[0]}:{s[-1] + 1}"
    return ",".join(str(x) for x in s)


def parse_seeds(text: str | int) -> tuple[int, ...]:
    """Seeds from ``"A:B"`` (A to B-1), ``"a,b,c"`` or ``"N"`` (0 to N-1).

    Raises:
        InputError: For anything else, an empty range or a negative seed.
    """
    raw = str(text).strip()
    hint = "use A:B (seeds A..B-1, e.g. 0:10), a list like 1,4,7, or a count N (seeds 0..N-1)"
    try:
        if ":" in raw:
            a, b = raw.split(":", 1)
            seeds = tuple(range(int(a), int(b)))
        elif "," in raw:
            seeds = tuple(int(x) for x in raw.split(","))
        else:
            seeds = tuple(range(int(raw)))
    except ValueError:
        raise InputError(f"--seeds {raw!r}: not understood; {hint}") from None
    if not seeds:
        raise InputError(f"--seeds {raw!r}: no seeds in it; {hint}")
    if min(seeds) < 0:
        raise InputError(f"--seeds {raw!r}: seeds must be non-negative; {hint}")
    if len(set(seeds)) != len(seeds):
        raise InputError(f"--seeds {raw!r}: a seed is repeated; give each seed once")
    return seeds


def parse_vary(text: str) -> tuple[str, tuple[Any, ...]]:
    """Split ``"key=v1,v2,..."`` into the key and its values (each parsed like a ``--set`` value).

    Values are split at every comma, so a list-valued key (``protocol.approach_deg``) cannot be
    varied this way; vary a scalar key, or run one sweep per list with ``--set``.

    Raises:
        InputError: Without ``=``, with an empty key or value list, or with a repeated value.
    """
    if "=" not in text:
        raise InputError(f"--vary {text!r}: expected key=v1,v2,..., e.g. --vary tool.length=0.1,0.2")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key:
        raise InputError(f"--vary {text!r}: the key before '=' is empty")
    items = [v.strip() for v in raw.split(",")]
    if not raw.strip() or any(not v for v in items):
        raise InputError(f"--vary {text!r}: empty value; give values separated by commas")
    values = tuple(parse_assignment(f"{key}={v}")[1] for v in items)
    return key, values


def _held_values(base: Any, key: str, values: Sequence[Any]) -> tuple[Any, ...]:
    """The values of ``--vary key`` as the config holds them, each validated, none repeated."""
    held = []
    for v in values:
        try:
            cfg = apply_overrides(base, {key: v})
        except ConfigError as exc:
            raise ConfigError(f"--vary {key}: {exc}") from None
        held.append(flatten(cfg)[key])
    for i, v in enumerate(held):
        if any(same_value(v, w) for w in held[:i]):
            raise InputError(f"--vary {key}: value {value_text(v)} is repeated; give it once")
    return tuple(held)


def plan_sweep(
    experiment: str,
    vary: Sequence[str] = (),
    seeds: str | int | Sequence[int] = "0:10",
    *,
    sets: Sequence[str] = (),
    quick: bool = False,
    out: str | Path = "sweeps",
) -> SweepPlan:
    """Parse and validate a sweep and expand its grid; nothing runs and nothing is written.

    Every ``--vary`` key and value and every ``--set`` is checked against the experiment's config
    (with the quick preset when ``quick``); values are stored as the config holds them (``1`` for a
    float field becomes ``1.0``).

    Args:
        experiment: Registered experiment name.
        vary: ``"key=v1,v2,..."`` strings, one per varied parameter.
        seeds: ``"A:B"``, ``"a,b,c"``, a count, or a sequence of seeds.
        sets: Fixed ``"key=value"`` overrides for every cell.
        quick: Apply the experiment's quick preset first.
        out: The sweep folder.

    Raises:
        UnknownNameError: For an unknown experiment (with the closest name).
        ConfigError: For an unknown key (with the closest valid key) or an invalid value.
        InputError: For malformed ``--vary`` / ``--seeds``.
    """
    spec = registry.get(experiment)
    seed_tuple = (
        parse_seeds(seeds) if isinstance(seeds, str | int) else tuple(int(s) for s in seeds)
    )
    if not seed_tuple:
        raise InputError("no seeds given; use --seeds A:B, e.g. --seeds 0:10")
    base = build_config(spec.name, sets, quick)
    parsed = [parse_vary(v) for v in vary]
    keys = [k for k, _ in parsed]
    for k in keys:
        if keys.count(k) > 1:
            raise InputError(f"--vary {k}: given twice; list all its values in one --vary")
    set_keys = {parse_assignment(s)[0] for s in sets}
    clash = set_keys & set(keys)
    if clash:
        k = sorted(clash)[0]
        raise InputError(f"{k}: both --set and --vary; keep it in one of them")
    normalised = [(key, _held_values(base, key, values)) for key, values in parsed]
    defaults = flatten(build_config(spec.name, (), quick))
    with_sets = flatten(base)
    fixed = tuple((k, with_sets[k]) for k in dict.fromkeys(parse_assignment(s)[0] for s in sets))
    named = {k: defaults[k] for k in [*keys, *(k for k, _ in fixed)]}
    cells = expand_grid(spec.name, normalised, seed_tuple, fixed=fixed, base=named, quick=quick)
    # Jointly invalid combinations (a validator across fields) are caught here, before any run.
    fingerprints: dict[str, str] = {}
    for combo in itertools.product(*[v for _, v in normalised]):
        params = tuple(zip(keys, combo, strict=True))
        cfg = apply_overrides(base, dict(params))
        fingerprints[cell_label(params)] = fingerprint(cfg.to_dict())
    return SweepPlan(
        experiment=spec.name,
        vary=tuple(normalised),
        seeds=seed_tuple,
        sets=tuple(sets),
        quick=quick,
        root=Path(out),
        cells=cells,
        fixed=fixed,
        base=named,
        fingerprints=fingerprints,
    )
