"""Cost of the person demonstrator against the twin: physics steps, rendering, the controller's IK.

Run: ``python benchmarks/bench_person.py [--effects N]``.  For each demonstrator (``twin``,
``person``) in the lit scene with the distractor, prints the physics step time at rest and while
the demonstrator's hand holds an object (its finger contacts active), the render time of a 160x120
frame, and the wall time of a whole hold (physics and controller, the person's IK included).

``--effects N`` also has the person perform ``N`` holds, places (each after a pick of the object
in the same simulation) and takes in each condition (standing opposite, left, right; either hand;
speed 0.5x and 2x), each on an object drawn at random near the workspace centre, and prints how
often the intended effect happened, graded as the experiment grades it (``EffectJudge``), with
Wilson 95 % intervals.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from benchtools import median_time

from bodyschema.behaviour.demonstrator import DemonstratorStyle, demonstrator_controller
from bodyschema.behaviour.person import PersonStyle, person_controller
from bodyschema.embodiments.humanoid import OBJECTS, WORKSPACE, HeadCameraConfig, Humanoid, SceneConfig
from bodyschema.experiments.action_mirroring.grading import EffectJudge
from bodyschema.experiments.action_mirroring.metrics import wilson_interval

CONTROL_DT = 0.02  # the session's control tick [s]
START = WORKSPACE + np.array([0.01, -0.02])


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


CONDITIONS = (  # (side, hand, speed scale)
    ("opposite", "right", 1.0),
    ("left", "right", 1.0),
    ("right", "right", 1.0),
    ("opposite", "left", 1.0),
    ("opposite", "right", 0.5),
    ("opposite", "right", 2.0),
)


def _run(body: Humanoid, ctl, limit: float = 20.0) -> None:
    steps = int(round(CONTROL_DT / body.timestep))
    t = 0.0
    while not ctl.done and t < limit:
        ctl.update(CONTROL_DT)
        body.step(steps)
        t += CONTROL_DT
    body.step(400)  # let it come to rest


def _effect(body: Humanoid, hand: str, action: str, style: PersonStyle, rng: np.random.Generator) -> bool:
    """One action of the person on a random object near the workspace; whether its effect happened."""
    obj = OBJECTS[int(rng.integers(len(OBJECTS)))]
    pos = WORKSPACE + rng.uniform(-0.03, 0.03, size=2)
    body.reset(objects={obj: pos})
    body.step(50)
    place = WORKSPACE + rng.uniform(-0.02, 0.02, size=2)
    if action == "place":
        pick, _, _ = person_controller(body, hand, "pick", obj, place, WORKSPACE, style, rng)
        _run(body, pick)
    judge = EffectJudge(body, obj, "human", action == "place")
    ctl, _, _ = person_controller(body, hand, action, obj, place, WORKSPACE, style, rng)
    _run(body, ctl)
    return judge.effect() == action


def effects(n: int) -> None:
    """The person's effect success per condition and action (``n`` trials each)."""
    rng = np.random.default_rng(0)
    for side, hand, speed in CONDITIONS:
        with Humanoid(HeadCameraConfig(width=64, height=48), side=side, demonstrator="person") as body:
            style = PersonStyle(speed_scale=speed)
            row = []
            for action in ("hold", "place", "take"):
                k = sum(_effect(body, hand, action, style, rng) for _ in range(n))
                lo, hi = wilson_interval(k, n)
                row.append(f"{action} {k}/{n} [{lo:.2f}, {hi:.2f}]")
            print(f"person {side}, {hand} hand, speed {speed}x: " + ", ".join(row))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--effects", type=int, default=0, help="trials per action and condition")
    args = ap.parse_args()
    scene = SceneConfig(lighting="lit", distractor=True)
    for kind in ("twin", "person"):
        with Humanoid(HeadCameraConfig(width=160, height=120), scene=scene, demonstrator=kind) as body:
            m = body.model
            body.reset(objects={"ball": START})
            body.camera_frame()
            render = median_time(body.camera_frame)
            rest = median_time(lambda body=body: body.step(100)) / 100
            wall, robot = _act(body, kind)
            held = median_time(lambda body=body: body.step(100)) / 100
            ncon = body.data.ncon
            print(
                f"{kind:6s}: nv {m.nv}, nu {m.nu}, ngeom {m.ngeom}; step {1e6 * rest:.0f} us at rest, "
                f"{1e6 * held:.0f} us holding ({ncon} contacts); render {1e3 * render:.2f} ms/frame; "
                f"a hold: {wall:.2f} s wall for {robot:.2f} s robot ({robot / wall:.1f}x real time, "
                "physics and controller, no rendering)"
            )
    if args.effects:
        effects(args.effects)


if __name__ == "__main__":
    main()
