"""Speed of the action-mirroring pipeline: rendering, perception per frame, physics, a quick run.

Run: ``python benchmarks/bench_action_mirroring.py [--run]``.  Prints one line per measurement
(median of repeats); ``--run`` also times a ``--quick`` run of the experiment and reports robot
time / wall time.
"""

from __future__ import annotations

import argparse
import tempfile
import time

import numpy as np
from benchtools import median_time

from bodyschema.embodiments.humanoid import HeadCameraConfig, Humanoid
from bodyschema.perception.body_filter import BodyAppearance
from bodyschema.perception.motion import segment_motion
from bodyschema.perception.objects import cue_channels
from bodyschema.runs import execute


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--run", action="store_true", help="also time a --quick experiment run")
    args = ap.parse_args()
    for w, h in ((160, 120), (320, 240)):
        with Humanoid(HeadCameraConfig(width=w, height=h)) as body:
            body.reset(objects={"ball": (-0.06, 0.0)})
            body.camera_frame()
            t = median_time(body.camera_frame)
            a = body.camera_frame()
            body.set_arm_target("left", body.posture_at("left", np.array([-0.06, 0.0, 0.1])))
            body.step(25)
            b = body.camera_frame()
            rng = np.random.default_rng(0)
            app = BodyAppearance()
            app.add(a, body.segmentation() == 1)
            t_cue = median_time(lambda a=a, b=b: cue_channels(b))
            t_mot = median_time(lambda a=a, b=b, rng=rng: segment_motion(b, a, rng))
            t_app = median_time(lambda b=b, app=app: app.segment(b))
            print(
                f"{w}x{h}: render {1e3 * t:.2f} ms/frame ({1 / t:.0f} frames/s), "
                f"cue channels {1e3 * t_cue:.2f} ms, motion segmentation {1e3 * t_mot:.2f} ms, "
                f"body by appearance {1e3 * t_app:.2f} ms"
            )
            steps = 1000
            t0 = time.perf_counter()
            body.step(steps)
            dt = time.perf_counter() - t0
            print(f"  physics: {steps * body.timestep / dt:.0f}x real time ({1e6 * dt / steps:.1f} us/step)")
    if args.run:
        with tempfile.TemporaryDirectory() as d:
            r, _ = execute("action-mirroring", seed=0, quick=True, out=d, figures=False)
        print(f"quick run: robot time {r.sim_time_s:.1f} s in {r.wall_time_s:.1f} s wall: {r.speedup:.1f}x")


if __name__ == "__main__":
    main()
