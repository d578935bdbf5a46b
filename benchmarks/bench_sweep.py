"""Scaling of a sweep from 1 to 2 (or more) local workers.

Runs the same seeds-only sweep with each worker count into a fresh folder and reports the wall time,
the throughput (cells per second) and the speed-up over one worker.  The default workload is
``bench-physics``: a MuJoCo simulation of a chain of ten hinged links falling onto a floor for
``--steps`` steps per cell (pure CPU, no rendering), defined here so that the benchmark does not
depend on any paper experiment.  ``--experiment tool-use --quick`` measures a paper experiment
instead.  Each measurement starts a new pool, so the times include the workers' start-up (a fresh
``spawn``-ed interpreter importing bodyschema), as a user's sweep does.

::

    python benchmarks/bench_sweep.py                       # bench-physics, 8 cells, workers 1 and 2
    python benchmarks/bench_sweep.py --experiment tool-use --quick --cells 4
    python benchmarks/bench_sweep.py --repeat 3 --json results/bench_sweep.json

On a shared machine the numbers depend on what else runs: the script prints the load average
before and after.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

from bodyschema.config import Config, param
from bodyschema.experiments import registry
from bodyschema.results import RunResult

NAME = "bench-physics"

_CHAIN = """
<mujoco model="bench-chain">
  <option timestep="0.002"/>
  <visual><quality shadowsize="0" offsamples="0"/></visual>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    {bodies}
  </worldbody>
</mujoco>
"""


def _chain(links: int) -> str:
    """MJCF of ``links`` capsules (0.1 m) joined by ball joints, the first one free, 1.2 m up."""
    body = ""
    for i in reversed(range(links)):
        joint = (
            '<freejoint name="root"/>' if i == 0 else f'<joint name="ball{i}" type="ball" damping="0.01"/>'
        )
        pos = "0 0 1.2" if i == 0 else "0.1 0 0"
        body = (
            f'<body name="link{i}" pos="{pos}">{joint}'
            f'<geom name="geom{i}" type="capsule" fromto="0 0 0 0.1 0 0" size="0.02"/>{body}</body>'
        )
    return _CHAIN.format(bodies=body)


class BenchConfig(Config):
    """Size of one benchmark cell."""

    steps: int = param(20000, doc="simulation steps per cell (0.002 s each)", ge=1)
    links: int = param(10, doc="links in the falling chain", ge=1)


def run(cfg: BenchConfig, seed: int, ctx: registry.RunContext) -> RunResult:
    """Simulate the chain from a seeded random initial velocity; report its final height."""
    from bodyschema._mujoco import load_model, mujoco
    from bodyschema.rng import RngStreams

    model = load_model(_chain(cfg.links))
    data = mujoco.MjData(model)
    data.qvel[:] = RngStreams(seed)["protocol"].normal(0.0, 0.5, size=model.nv)
    mujoco.mj_step(model, data, cfg.steps)
    return RunResult(
        experiment=NAME, seed=seed, config={},
        metrics={"final_height_m": float(data.xpos[1:, 2].mean()), "contacts": int(data.ncon)},
        series={"qpos": data.qpos.copy()}, sim_time_s=cfg.steps * model.opt.timestep,
    )


def figures(result: RunResult, folder: Path) -> list[Path]:
    """No figures: the benchmark times the runs."""
    return []


SPEC = registry.ExperimentSpec(
    name=NAME, title="Sweep benchmark: a falling chain", paper_file="",
    summary="CPU-bound MuJoCo simulation used to measure sweep scaling.",
    config_cls=BenchConfig, run=run, figures=figures, quick={"steps": 5000},
)


def measure(experiment: str, cells: int, workers: int, quick: bool, sets: list[str]) -> dict:
    """Wall time of a fresh ``cells``-seed sweep on ``workers`` local workers."""
    from bodyschema.sweeps import plan_sweep, run_sweep

    out = Path(tempfile.mkdtemp(prefix="bench-sweep-"))
    try:
        plan = plan_sweep(experiment, [], cells, sets=sets, quick=quick, out=out)
        t0 = time.perf_counter()
        outcome = run_sweep(plan, workers=workers, progress=False)
        wall = time.perf_counter() - t0
        if outcome.failures:
            raise SystemExit(f"bench: {len(outcome.failures)} cell(s) failed: {outcome.failures[0].error}")
        cell_times = [
            json.loads((c.folder(out) / "metrics.json").read_text())["wall_time_s"] for c in plan.cells
        ]
    finally:
        shutil.rmtree(out, ignore_errors=True)
    return {
        "workers": workers,
        "cells": cells,
        "wall_s": wall,
        "cells_per_s": cells / wall,
        "mean_cell_s": sum(cell_times) / len(cell_times),
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--experiment", default=NAME, help=f"experiment to sweep (default {NAME})")
    p.add_argument("--cells", type=int, default=8, help="seeds in the sweep (default 8)")
    p.add_argument("--workers", default="1,2", help="worker counts to compare (default 1,2)")
    p.add_argument("--quick", action="store_true", help="the experiment's quick preset")
    p.add_argument("--set", dest="sets", action="append", default=[], help="config override")
    p.add_argument("--repeat", type=int, default=1,
                   help="measure each worker count this many times, interleaved; report the median")
    p.add_argument("--json", help="also write the measurements to this JSON file")
    args = p.parse_args(argv)
    registry.register(SPEC)
    # The driver's own imports (tables, figures) are paid once, not by the first measurement.
    import scipy.stats  # noqa: F401

    import bodyschema.plots  # noqa: F401
    import bodyschema.plots.sweep  # noqa: F401

    counts = [int(w) for w in args.workers.split(",")]
    load0 = os.getloadavg()
    raw: dict[int, list[dict]] = {w: [] for w in counts}
    for _ in range(max(1, args.repeat)):  # interleaved, so a change in the machine's load hits both
        for w in counts:
            raw[w].append(measure(args.experiment, args.cells, w, args.quick, args.sets))
    rows = []
    for w in counts:
        runs = sorted(raw[w], key=lambda r: r["wall_s"])
        row = dict(runs[len(runs) // 2])
        row["wall_s_all"] = [r["wall_s"] for r in raw[w]]
        rows.append(row)
    load1 = os.getloadavg()
    print(f"{args.experiment}: {args.cells} cells, median of {max(1, args.repeat)}, "
          f"cpu_count {os.cpu_count()}, load average before {load0[0]:.2f}, after {load1[0]:.2f}")
    print(f"{'workers':>7} {'wall s':>8} {'cells/s':>8} {'s/cell':>8} {'speed-up':>8} {'efficiency':>10}")
    for r in rows:
        speedup = rows[0]["wall_s"] / r["wall_s"]
        r["speedup"] = speedup
        r["efficiency"] = speedup / (r["workers"] / rows[0]["workers"])
        print(f"{r['workers']:>7} {r['wall_s']:>8.2f} {r['cells_per_s']:>8.2f} {r['mean_cell_s']:>8.2f} "
              f"{speedup:>8.2f} {r['efficiency']:>10.2f}")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        doc = {"experiment": args.experiment, "quick": args.quick, "sets": args.sets,
               "cpu_count": os.cpu_count(), "loadavg_before": load0, "loadavg_after": load1,
               "python": sys.version.split()[0], "rows": rows}
        Path(args.json).write_text(json.dumps(doc, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
