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

from typing import Any

import numpy as np

from bodyschema.behaviour.synergies import SynergyController, SynergyTiming, action_code
from bodyschema.config import Config, param

__all__ = ["DemonstratorStyle", "demonstrator_controller", "IndependentMover"]


class DemonstratorStyle(Config):
    """How the demonstrator moves (its natural variation from trial to trial)."""

    speed_scale: float = param(
        1.0, doc="speed of the demonstrator relative to the robot's synergies", gt=0, le=4
    )
    speed_jitter: float = param(
        0.15,
        doc="log-normal spread of each trial's speed; at most 1 (a factor e either way, one trial in "
        "twenty beyond 7x)",
        ge=0,
        le=1.0,
    )
    path_jitter: float = param(
        0.03,
        unit="m",
        doc="largest way-point displacement per transport; at most 0.15 m (half the table's depth)",
        ge=0,
        le=0.15,
    )
    start_jitter: float = param(
        0.02, unit="m", doc="largest displacement of the start position; at most 0.1 m", ge=0, le=0.1
    )
    aim_jitter: float = param(
        0.008,
        unit="m",
        doc="largest error of where it grasps, places and pushes; at most 0.05 m (an object's size: "
        "beyond, it misses every object)",
        ge=0,
        le=0.05,
    )
    pull: float = param(
        0.17,
        unit="m",
        doc="how far towards itself it pulls an object in a take; at most 0.3 m (its arm's reach)",
        gt=0,
        le=0.3,
    )


def demonstrator_controller(
    body: Any,
    arm: str,
    action: str,
    target: str,
    place_point: np.ndarray,
    workspace: np.ndarray,
    style: DemonstratorStyle,
    rng: np.random.Generator,
    timing: SynergyTiming | None = None,
    holding_opening: float | None = None,
) -> tuple[SynergyController, float, np.ndarray]:
    """A controller that will perform ``action`` on object ``target`` with the demonstrator's arm.

    The demonstrator is a person: it looks at the scene, so it reads where the object is and where
    it stands itself from the body (``object_position``, ``shoulder``, ``home_point``).

    Args:
        body: The embodiment (``posture_at``, ``object_position``, ``shoulder``, ``home_point``).
        arm: The demonstrator's arm name.
        action: ``"hold"``, ``"place"`` or ``"take"``.
        target: The object's name.
        place_point: Where a place action sets the object down, world (2,) [m].
        workspace: Centre of the action workspace, world (2,) [m]; "towards itself" is from there
            to the demonstrator's shoulder.
        style: Variation parameters.
        rng: Generator of the trial's variation.
        timing: Synergy timing (defaults to the robot's).
        holding_opening: Finger opening [m] when the hand already holds the object (place).

    Returns:
        ``(controller, speed_factor, home)``: the controller's plan is already made; the speed
        factor and the jittered home are returned for the record.
    """
    base, _ = body.shoulder(arm)
    toward_self = base[:2] - workspace
    toward_self /= np.linalg.norm(toward_self)
    code = action_code(action)
    jit = lambda r: rng.uniform(-r, r, size=2)  # noqa: E731
    start = np.asarray(body.home_point(arm), float).copy()
    start[:2] += jit(style.start_jitter)
    ctl = SynergyController(body, arm, lambda c: body.posture_at(arm, c), start, timing or SynergyTiming())
    tgt = np.asarray(body.object_position(target), float)[:2] + jit(style.aim_jitter)
    plc = np.asarray(place_point, float)[:2] + jit(style.aim_jitter)
    near = tgt + toward_self * style.pull

    def decode(state: str, cur: np.ndarray) -> np.ndarray:
        if state == "TA":
            return plc if ctl.holding else tgt
        if state == "NE":
            return near
        if state == "FA":
            return tgt - toward_self * style.pull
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


class IndependentMover:
    """The demonstrator's hand moving on its own while the robot babbles (body discovery, Fig. 9).

    It moves in its own rhythm, independent of the robot's arm: every 0.3-0.9 s it either rests
    (probability 0.4) or heads for a random point near its home, along a smoothstep profile
    ``3 s^2 - 2 s^3``.

    Args:
        home: Its home point, world (3,) [m].
        rng: Generator of its rhythm and targets.
    """

    def __init__(self, home: np.ndarray, rng: np.random.Generator) -> None:
        self.home = np.asarray(home, float).copy()
        self.rng = rng
        self.point = self.home.copy()
        self._from, self._to = self.point.copy(), self.point.copy()
        self._t0, self._duration = 0.0, 0.5

    def _target(self) -> np.ndarray:
        r = self.rng
        return self.home + np.array([r.uniform(-0.07, 0.07), r.uniform(-0.05, 0.07), r.uniform(-0.04, 0.05)])

    def update(self, clock: float) -> np.ndarray:
        """Its hand's point at time ``clock`` [s] (non-decreasing between calls), world (3,) [m]."""
        if clock - self._t0 >= self._duration:
            still = self.rng.random() < 0.4  # sometimes it rests
            self._from, self._t0 = self.point.copy(), clock
            self._to = self.point.copy() if still else self._target()
            self._duration = float(self.rng.uniform(0.3, 0.9))
        hs = min(1.0, (clock - self._t0) / self._duration)
        self.point = self._from + hs * hs * (3 - 2 * hs) * (self._to - self._from)
        return self.point
