"""The scripted human demonstrator: hold, place and take, with natural variation.

The demonstrator is a person: it knows where the objects are (the script reads their positions)
and moves its own arm by position servos, so it acts on the objects only through the physics.  It
uses the same sequential codes as the robot (the actions are defined by their effect, not by the
body), expressed in world coordinates of its own hand, and varies from trial to trial in

- speed: every movement's speed is scaled by ``speed_scale`` times a random factor
  ``exp(N(0, speed_jitter))``;
- path: each transport passes through a way point displaced at random by up to ``path_jitter``;
- start position: the home posture is displaced at random by up to ``start_jitter``;
- aim: where it grasps, places and pushes is off by up to ``aim_jitter``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bodyschema.behaviour.synergies import SynergyController, SynergyTiming, action_code

__all__ = ["DemonstratorStyle", "demonstrator_controller"]


@dataclass(frozen=True)
class DemonstratorStyle:
    """How the demonstrator moves.

    Attributes:
        speed_scale: Overall speed factor (1 = as fast as the robot).
        speed_jitter: Log-normal spread of the per-trial speed factor.
        path_jitter: Largest way-point displacement [m].
        start_jitter: Largest displacement of the start (home) position [m].
        aim_jitter: Largest error of grasp, place and push locations [m].
        pull: How far towards itself it pulls an object in a take [m].
    """

    speed_scale: float = 1.0
    speed_jitter: float = 0.15
    path_jitter: float = 0.03
    start_jitter: float = 0.02
    aim_jitter: float = 0.008
    pull: float = 0.17


def demonstrator_controller(
    body: object,
    arm: str,
    action: str,
    target: np.ndarray,
    place_point: np.ndarray,
    home: np.ndarray,
    toward_self: np.ndarray,
    style: DemonstratorStyle,
    rng: np.random.Generator,
    timing: SynergyTiming | None = None,
    holding_opening: float | None = None,
) -> tuple[SynergyController, float, np.ndarray]:
    """A controller that will perform ``action`` on the object at ``target`` with the demonstrator's arm.

    Args:
        body: The embodiment (needs ``posture_at``).
        arm: The demonstrator's arm name.
        action: ``"hold"``, ``"place"`` or ``"take"``.
        target: The object's world position (3,) [m].
        place_point: Where a place action sets the object down, world (2,) [m].
        home: The demonstrator's home grasp-point position, world (3,) [m].
        toward_self: Unit vector (2,) from the table towards the demonstrator.
        style: Variation parameters.
        rng: Generator of the trial's variation.
        timing: Synergy timing (defaults to the robot's).
        holding_opening: Finger opening [m] when the hand already holds the object (place).

    Returns:
        ``(controller, speed_factor, home)``: call ``controller.start`` with the returned plan
        already made; the speed factor and the jittered home are returned for the record.
    """
    code = action_code(action)
    jit = lambda r: rng.uniform(-r, r, size=2)  # noqa: E731
    start = np.asarray(home, float).copy()
    start[:2] += jit(style.start_jitter)
    ctl = SynergyController(body, arm, lambda c: body.posture_at(arm, c), start, timing or SynergyTiming())  # type: ignore[attr-defined]
    tgt = np.asarray(target, float)[:2] + jit(style.aim_jitter)
    plc = np.asarray(place_point, float)[:2] + jit(style.aim_jitter)
    near = tgt + np.asarray(toward_self, float)[:2] * style.pull

    def decode(state: str, cur: np.ndarray) -> np.ndarray:
        if state == "TA":
            return plc if ctl.holding else tgt
        if state == "NE":
            return near
        if state == "FA":
            return tgt - np.asarray(toward_self, float)[:2] * style.pull
        return start[:2]

    def via(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        w = 0.5 * (a + b)
        w[:2] += jit(style.path_jitter)
        return w

    speed = float(style.speed_scale * np.exp(rng.normal(0.0, style.speed_jitter)))
    ctl.coords = start.copy()
    if holding_opening is not None:
        ctl.set_holding(True, holding_opening)
    ctl.start(code, decode, speed_scale=speed, via=via)
    return ctl, speed, start
