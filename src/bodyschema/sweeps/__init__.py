"""Sweeps over seeds and parameters: many ordinary runs, on a local process pool or on Ray.

::

    from bodyschema.sweeps import plan_sweep, run_sweep
    plan = plan_sweep("tool-use", ["tool.length=0.1,0.2"], seeds="0:10", quick=True, out="sweeps")
    outcome = run_sweep(plan, backend="local", workers=2)   # or backend="ray"

Every cell is a run folder written exactly as ``bodyschema run`` writes it; the sweep folder gets
``summary.csv``, ``aggregate.csv`` (mean, sd, 95% Student-t CI per parameter value) and a figure per
varied parameter.  A sweep run again skips its complete cells.  See :mod:`bodyschema.sweeps.grid`
for the folder layout and :mod:`bodyschema.sweeps.aggregate` for the tables.
"""

from bodyschema.results.sweep import Cell, Stat, expand_grid, find_sweeps, mean_ci
from bodyschema.sweeps.aggregate import write_tables
from bodyschema.sweeps.backends import Backend, LocalBackend, RayBackend, make_backend
from bodyschema.sweeps.driver import Failure, SweepOutcome, pending_cells, run_sweep
from bodyschema.sweeps.grid import SweepPlan, parse_seeds, parse_vary, plan_sweep
from bodyschema.sweeps.presets import Preset, all_presets, get_preset

__all__ = [
    "Backend",
    "Cell",
    "Failure",
    "LocalBackend",
    "all_presets",
    "Preset",
    "RayBackend",
    "Stat",
    "SweepOutcome",
    "SweepPlan",
    "expand_grid",
    "find_sweeps",
    "get_preset",
    "make_backend",
    "mean_ci",
    "parse_seeds",
    "parse_vary",
    "pending_cells",
    "plan_sweep",
    "run_sweep",
    "write_tables",
]
