"""Speed of the tool-use robot: physics steps/s, render fps, tracking cost, reach and babbling.

Run ``python benchmarks/bench_planar_arm.py``. Prints one line per measurement (median of
``--repeats`` runs). The issue's target is that the experiment runs at least 20x faster than robot
time on a 2-core machine without GPU; a reach records vision at every 50 ms control step.
"""

from __future__ import annotations

import argparse

import numpy as np
from benchtools import median_time

from bodyschema.behaviour import babbling, effectors, paths, reaching
from bodyschema.behaviour.calibration import calibrate_camera, marker_tracker
from bodyschema.behaviour.recording import run_commands
from bodyschema.embodiments.planar_arm import PlanarArm
from bodyschema.rng import RngStreams

DT = 0.05  # s, control period


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    arm = PlanarArm()
    tracker = marker_tracker(arm, calibrate_camera(arm))
    q = arm.joint_angles()

    def physics() -> None:
        for k in range(200):
            arm.move(q + 0.001 * np.sin(k), DT)

    wall = median_time(physics, args.repeats)
    n_sub = arm.steps_for(DT)
    print(f"physics: {200 * n_sub / wall:,.0f} steps/s ({200 * 0.05 / wall:,.0f}x robot time)")
    frame = arm.camera_frame()
    wall = median_time(lambda: [arm.camera_frame() for _ in range(200)], args.repeats)
    print(f"render 320x240: {200 / wall:,.0f} fps")
    wall = median_time(lambda: [tracker.positions(frame) for _ in range(200)], args.repeats)
    print(f"marker tracking: {wall / 200 * 1e3:.2f} ms/frame")

    c = arm.config
    hand = effectors.hand_effector(c.l1, c.l2)
    target = (0.0, 0.12)
    found = paths.find_start(c.l1, c.l2, target, 60.0, arm.joint_limits)
    assert found is not None

    def reach() -> float:
        arm.reset(found[1], stick=False, target_xy=target)
        seen = tracker.positions(arm.camera_frame())
        plan = reaching.plan_paths(
            hand,
            arm.joint_angles(),
            seen["hand"],
            seen["target"],
            limits=arm.joint_limits,
            speed=0.08,
            phis_deg=paths.PAPER_PHIS_DEG,
        )
        chosen = reaching.choose_plan(plans=plan)
        assert chosen is not None
        log = reaching.execute(arm, chosen, tracker, control_dt=DT, hold_s=1.5)
        return float(log["t"][-1])

    robot = reach()
    wall = median_time(reach, args.repeats)
    print(
        f"hand reach (4 paths simulated, 1 executed, vision every step): robot {robot:.2f} s, "
        f"wall {wall * 1e3:.0f} ms -> {robot / wall:.1f}x robot time"
    )
    for every in (1, 10):

        def babble(every: int = every) -> None:
            arm.reset(np.radians([60.0, 90.0]), stick=True)
            rng = RngStreams(0)["protocol"]
            cmds = babbling.joint_babbling(arm.joint_angles(), arm.joint_limits, rng, control_dt=DT)
            run_commands(arm, cmds, tracker=tracker, control_dt=DT, vision_every=every)

        wall = median_time(babble, args.repeats)
        print(f"25 s babbling episode, vision every {every} step(s): {25.0 / wall:.1f}x robot time")
    arm.close()


if __name__ == "__main__":
    main()
