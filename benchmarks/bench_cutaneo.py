"""What one cutaneo-motor micro-movement costs: robot time against wall and CPU time.

Run: ``python benchmarks/bench_cutaneo.py [--movements N]``.  Prints the cost of each stage of a
movement (servo settling, the 50 Hz frame period, the penetration field, the array's frame, the
features and the learning step) and the whole circular-reaction loop, with its speed-up over robot
time.  Not a test: it asserts nothing and measures this machine.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from threadpoolctl import threadpool_limits

from bodyschema.behaviour.circular_reaction import CircularReactionConfig, collect_movements
from bodyschema.behaviour.touch import Toucher
from bodyschema.embodiments.fingertip import Fingertip
from bodyschema.embodiments.touch_rig import TouchRig
from bodyschema.models.feature_maps import CoordinationConfig, CutaneoMotorCoordination
from bodyschema.sensors.tactile_array import FRAME_RATE_HZ, TactileArray, TactileArrayConfig


def timed(fn, n: int) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """Mean wall and CPU time of ``fn()`` over ``n`` calls, s."""
    w0, c0 = time.perf_counter(), time.process_time()
    for _ in range(n):
        fn()
    return (time.perf_counter() - w0) / n, (time.process_time() - c0) / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--movements", type=int, default=1000, help="movements of the loop measurement")
    args = ap.parse_args()
    with threadpool_limits(1):
        finger = Fingertip()
        array = TactileArray(finger.grid_u, finger.grid_v, TactileArrayConfig(), np.random.default_rng(0))
        toucher = Toucher(TouchRig(finger, array))
        toucher.start(0.02, 0.0, 0.0, 13.0)
        pen = finger.penetration_field()
        frame = array.frame(pen)
        coord = CutaneoMotorCoordination.from_config(CoordinationConfig(), np.random.default_rng(0))
        n = 300
        rows = [
            (
                f"servo settling + contact refresh ({finger.settle_s * 1e3:.0f} ms robot)",
                timed(lambda: finger.move(finger.command()), n),
            ),
            (
                "frame period (20 ms robot)",
                timed(lambda: finger.move(finger.command(), duration_s=1 / FRAME_RATE_HZ), n),
            ),
            # the public call is cached per simulation state; this is the computation itself
            ("penetration field", timed(finger.field.compute, n)),
            ("array frame (EF, sites, FSR, noise, filter)", timed(lambda: array.frame(pen), n)),
            (
                "features (eq. 1)",
                timed(lambda: toucher.features(frame), n),
            ),
            (
                "learning step (eqs. 3-6)",
                timed(lambda: coord.learn(np.array([3e-4, -2e-4, 0.1]), np.ones(3)), n),
            ),
        ]
        print(f"{'stage':46s} {'wall ms':>9s} {'cpu ms':>9s}")
        for name, (w, c) in rows:
            print(f"{name:46s} {w * 1e3:9.3f} {c * 1e3:9.3f}")
        t0 = toucher.rig.robot_time
        w0, c0 = time.perf_counter(), time.process_time()
        collect_movements(
            toucher, np.random.default_rng(1), args.movements, CircularReactionConfig(), (0.0102, 0.0298)
        )
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        robot = toucher.rig.robot_time - t0
        print(
            f"\ncircular-reaction loop, {args.movements} movements (with restarts and presses):\n"
            f"  robot time {robot:.1f} s ({robot / args.movements * 1e3:.0f} ms per movement; "
            f"a bare movement is {(finger.settle_s + 1 / FRAME_RATE_HZ) * 1e3:.0f} ms)\n"
            f"  wall {wall:.2f} s ({wall / args.movements * 1e3:.2f} ms per movement) -> "
            f"{robot / wall:.0f}x robot time\n"
            f"  cpu  {cpu:.2f} s ({cpu / args.movements * 1e3:.2f} ms per movement) -> "
            f"{robot / cpu:.0f}x robot time"
        )


if __name__ == "__main__":
    main()
