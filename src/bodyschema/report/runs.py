"""``bodyschema runs DIR``: one row per run found under a folder, whatever its state.

A row gives the experiment, the settings that differ from the defaults (the settings folder), the
seed, the status, the fingerprint and the robot and wall time:

- ``complete``: ``seed-N/metrics.json`` is there;
- ``partial``: a staging folder ``.seed-N.partial`` (a run being written now, or one interrupted);
- ``failed``: a sweep recorded the cell as failed and no complete run is there (with its error);
- ``stale``: a complete run of other code or settings, moved aside (``seed-N.stale-<fingerprint>``).
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from pathlib import Path

from bodyschema.errors import InputError
from bodyschema.report.format import fmt
from bodyschema.report.table import Table
from bodyschema.results.sweep import find_sweeps

__all__ = ["RunRow", "list_runs", "runs_table"]

_FOLDER = re.compile(r"(?P<hidden>\.)?seed-(?P<seed>\d+)(?P<rest>\.partial|\.stale-[\w-]+)?")


@dataclass(frozen=True)
class RunRow:
    """One run found under a folder (see the module docstring for ``status``)."""

    experiment: str
    settings: str
    seed: int
    status: str
    fingerprint: str
    sim_time_s: float | None
    wall_time_s: float | None
    folder: Path
    error: str = ""


def _row(root: Path, folder: Path) -> RunRow | None:
    m = _FOLDER.fullmatch(folder.name)
    if m is None:
        return None
    rest = m.group("rest") or ""
    if bool(m.group("hidden")) != (rest == ".partial"):
        return None
    parent = folder.parent
    rel = parent.relative_to(root).parts
    experiment = rel[0] if rel else root.name
    settings = parent.name if len(rel) > 1 else ""
    doc: dict = {}
    if (folder / "metrics.json").is_file():
        try:
            doc = json.loads((folder / "metrics.json").read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError):
            doc = {}
        experiment = doc.get("experiment", experiment)
    if rest == ".partial":
        status = "partial"
    elif rest.startswith(".stale-"):
        status = "stale"
    elif doc:
        status = "complete"
    else:
        return None
    return RunRow(
        experiment, settings, int(m.group("seed")), status, doc.get("fingerprint") or "",
        doc.get("sim_time_s"), doc.get("wall_time_s"), folder,
    )


def list_runs(root: str | os.PathLike[str]) -> list[RunRow]:
    """Every run below ``root``, sorted by experiment, settings, seed and status.

    Raises:
        InputError: If ``root`` is not a folder.
    """
    root = Path(root)
    if not root.is_dir():
        raise InputError(f"{root}: no such folder; give the --out folder of a run, reproduce or sweep")
    rows = [r for p in root.rglob("*seed-*") if p.is_dir() for r in [_row(root, p)] if r is not None]
    complete = {(r.experiment, r.settings, r.seed) for r in rows if r.status == "complete"}
    for rec in find_sweeps(root):
        for (label, seed), error in rec.failures.items():
            cell = next((c for c in rec.cells() if c.label == label and c.seed == seed), None)
            if cell is None:
                continue
            settings = cell.folder_label
            if (rec.experiment, settings, seed) not in complete:
                folder = cell.folder(rec.root)
                rows.append(RunRow(rec.experiment, settings, seed, "failed", "", None, None, folder, error))
    rows.sort(key=lambda r: (r.experiment, r.settings, r.seed, r.status, str(r.folder)))
    return rows


def runs_table(rows: list[RunRow]) -> Table:
    """The table of ``bodyschema runs``."""
    t = Table(["experiment", "settings", "seed", "status", "fingerprint", "robot time s", "wall time s"])
    for r in rows:
        status = r.status + (f": {r.error}" if r.error else "")
        t.add(
            r.experiment, r.settings or "(defaults)", str(r.seed), status, r.fingerprint or "—",
            fmt(r.sim_time_s), fmt(r.wall_time_s),
        )
    return t
