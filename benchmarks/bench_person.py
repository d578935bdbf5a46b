"""Cost of the person demonstrator against the twin: physics steps, rendering, the controller's IK.

Run: ``python benchmarks/bench_person.py``.  For each demonstrator (``twin``, ``person``) in the lit
scene with the distractor, prints the physics step time at rest and while the demonstrator's hand
holds an object (its finger contacts active), the render time of a 160x120 frame, and for the
person the controller's cost per movement (the IK of a planned path) and over a whole hold: wall
time per robot second of the demonstrator acting.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from bodyschema.behaviour.demonstrator import DemonstratorStyle, demonstrator_controller
from bodyschema.behaviour.person import PersonStyle, person_controller
from bodyschema.embodiments.humanoid import WORKSPACE, HeadCameraConfig, Humanoid, SceneConfig

CONTROL_DT = 0.02  # the session's control tick [s]
START = WORKSPACE + np.array([0.01, -0.02])


def _median(fn, repeats: int = 20) -> float:
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out)


def _act(body: Humanoid, kind: str) -> tuple[float, float]:
    """Run a hold on the ball; (wall time, robot time) [s] of the demonstrator acting."""
    rng = np.random.default_rng(0)
    if kind == "person":
        ctl, _, _ = person_controller(body, "right", "hold", "ball", WORKSPACE, WORKSPACE, PersonStyle(), rng)
    else:
        ctl, _, _ = demonstrator_controller(
            body, "human", "hold", "ball", WORKSPACE, WORKSPACE, DemonstratorStyle(), rng
        )
    steps = int(round(CONTROL_DT / body.timestep))
    t, t0 = 0.0, time.perf_counter()
    while not ctl.done and t < 15.0:
        ctl.update(CONTROL_DT)
        body.step(steps)
        t += CONTROL_DT
    return time.perf_counter() - t0, t


def main() -> None:
    scene = SceneConfig(lighting="lit", distractor=True)
    for kind in ("twin", "person"):
        with Humanoid(HeadCameraConfig(width=160, height=120), scene=scene, demonstrator=kind) as body:
            m = body.model
            body.reset(objects={"ball": START})
            body.camera_frame()
            render = _median(body.camera_frame)
            rest = _median(lambda body=body: body.step(100)) / 100
            wall, robot = _act(body, kind)
            held = _median(lambda body=body: body.step(100)) / 100
            ncon = body.data.ncon
            print(
                f"{kind:6s}: nv {m.nv}, nu {m.nu}, ngeom {m.ngeom}; step {1e6 * rest:.0f} us at rest, "
                f"{1e6 * held:.0f} us holding ({ncon} contacts); render {1e3 * render:.2f} ms/frame; "
                f"a hold: {wall:.2f} s wall for {robot:.2f} s robot ({robot / wall:.1f}x real time, "
                "physics and controller, no rendering)"
            )


if __name__ == "__main__":
    main()
