"""Speed of the whole tool-use experiment, phase by phase, against robot time.

Run ``python benchmarks/bench_tool_use.py [--quick] [--seed N]``.  It runs the experiment once
(without figures) and prints, for each protocol phase, its wall time, and for the run the robot time
simulated and how many times faster than robot time the run was.  The issue's target is >= 20x on a
2-core machine without GPU.
"""

from __future__ import annotations

import argparse
import tempfile

from bodyschema.runs import execute


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="the --quick preset instead of the paper's settings")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as out:
        result, _ = execute("tool-use", args.seed, quick=args.quick, out=out, figures=False)
    phases = result.timings["phase_wall_s"]
    width = max(len(k) for k in phases)
    for name, wall in phases.items():
        print(f"{name:<{width}}  {wall:8.2f} s wall")
    print(
        f"{'total':<{width}}  {result.wall_time_s:8.2f} s wall for {result.sim_time_s:.1f} s of robot time: "
        f"{result.sim_time_s / result.wall_time_s:.1f}x faster than robot time"
    )


if __name__ == "__main__":
    main()
