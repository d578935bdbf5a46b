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

__all__ = [
    "DemonstratorStyle",
    "demonstrator_controller",
    "demonstrator_gesture",
    "GestureController",
    "GESTURES",
    "IndependentMover",
]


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
    start: np.ndarray | None = None,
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
        start: Where the hand is and returns to, world (3,) [m] (a continuous stream); default its
            home point displaced by up to ``style.start_jitter``.

    Returns:
        ``(controller, speed_factor, home)``: the controller's plan is already made; the speed
        factor and the jittered home are returned for the record.
    """
    base, _ = body.shoulder(arm)
    toward_self = base[:2] - workspace
    toward_self /= np.linalg.norm(toward_self)
    code = action_code(action)
    jit = lambda r: rng.uniform(-r, r, size=2)  # noqa: E731
    if start is None:
        start = np.asarray(body.home_point(arm), float).copy()
        start[:2] += jit(style.start_jitter)
    start = np.asarray(start, float).copy()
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


GESTURES = ("idle", "pass", "fidget")
PASS_HEIGHT = 0.17  # height above the table of a hand passing over it [m] (clears every object by 5 cm)
REST_HEIGHT = 0.05  # height above the table of a resting hand's grasp point [m]


class GestureController:
    """A movement of the demonstrator's hand through way points that acts on nothing.

    Each leg runs from one way point to the next along the minimum-jerk profile
    ``10 s^3 - 15 s^4 + 6 s^5`` (bell-shaped speed), with the fingers open; the same interface
    as :class:`~bodyschema.behaviour.synergies.SynergyController` (``update``, ``done``,
    ``holding``).

    Args:
        body: The embodiment (``posture_at``, ``set_arm_target``, ``set_fingers``).
        arm: The demonstrator's arm name.
        points: Way points, world (k, 3) [m]; the first is where the hand is now.
        durations: Time of each leg (k - 1,) [s].
    """

    def __init__(self, body: Any, arm: str, points: np.ndarray, durations: np.ndarray) -> None:
        self.body, self.arm = body, arm
        self.points = np.asarray(points, float).reshape(-1, 3)
        self.durations = np.asarray(durations, float).reshape(-1)
        if len(self.durations) != len(self.points) - 1 or np.any(self.durations <= 0):
            raise ValueError("a gesture needs k way points and k - 1 positive leg durations")
        self.holding = False
        self._t = 0.0
        self._ends = np.cumsum(self.durations)

    @property
    def done(self) -> bool:
        """Whether the last leg has been run."""
        return self._t >= float(self._ends[-1])

    def point(self, t: float) -> np.ndarray:
        """The hand's commanded point at time ``t`` [s] into the gesture, world (3,) [m]."""
        t = min(max(t, 0.0), float(self._ends[-1]))
        k = min(int(np.searchsorted(self._ends, t, side="right")), len(self.durations) - 1)
        t0 = float(self._ends[k] - self.durations[k])
        s = min(1.0, (t - t0) / float(self.durations[k]))
        h = s**3 * (10 - 15 * s + 6 * s * s)
        return self.points[k] + h * (self.points[k + 1] - self.points[k])

    def update(self, dt: float) -> None:
        """Advance ``dt`` seconds: the arm's servo target on the path, the fingers open."""
        self._t += dt
        self.body.set_arm_target(self.arm, self.body.posture_at(self.arm, self.point(self._t)))
        self.body.set_fingers(self.arm, 0.05)


def demonstrator_gesture(
    body: Any,
    arm: str,
    kind: str,
    duration: float,
    workspace: np.ndarray,
    style: DemonstratorStyle,
    rng: np.random.Generator,
    start: np.ndarray | None = None,
) -> GestureController:
    """A movement of the demonstrator that acts on no object (the stream's distractors).

    - ``idle``: the hand stays where it is for ``duration``;
    - ``pass``: the hand crosses over the table at :data:`PASS_HEIGHT`, through a point within
      0.06 m of ``workspace`` (over the objects, touching none), and comes back;
    - ``fidget``: the hand comes to rest low on its own side of the table and makes small
      movements (1-3 cm, 0.3-0.6 s each) until ``duration`` is over, then returns.

    Args:
        body: The embodiment (``home_point``, ``shoulder``, ``posture_at``).
        arm: The demonstrator's arm.
        kind: One of :data:`GESTURES`.
        duration: Length of the gesture [s] (``pass``: its crossing, scaled by the style's speed).
        workspace: Centre of the action workspace, world (2,) [m].
        style: The demonstrator's style (``speed_scale``).
        rng: Generator of the gesture's variation.
        start: Where the hand is, world (3,) [m] (default its home point).

    Raises:
        ValueError: For an unknown ``kind`` or a non-positive ``duration``.
    """
    if kind not in GESTURES:
        raise ValueError(f"unknown gesture {kind!r}; expected one of {GESTURES}")
    if not duration > 0:
        raise ValueError(f"gesture duration {duration}: expected a positive number of seconds")
    p0 = np.asarray(body.home_point(arm) if start is None else start, float).copy()
    if kind == "idle":
        return GestureController(body, arm, np.stack([p0, p0]), np.array([duration]))
    base, _ = body.shoulder(arm)
    toward_self = base[:2] - np.asarray(workspace, float)
    toward_self /= np.linalg.norm(toward_self)
    across = np.array([-toward_self[1], toward_self[0]])
    if kind == "pass":
        return _pass(body, arm, p0, np.asarray(workspace, float), across, duration / style.speed_scale, rng)
    return _fidget(body, arm, p0, np.asarray(workspace, float), toward_self, across, duration, rng)


def _pass(
    body: Any,
    arm: str,
    p0: np.ndarray,
    ws: np.ndarray,
    across: np.ndarray,
    t: float,
    rng: np.random.Generator,
) -> GestureController:
    """Over the table from one side of the objects to the other at the pass height, and back home."""
    mid = ws + across * rng.uniform(-0.06, 0.06)
    side = rng.choice([-1.0, 1.0])
    a = np.r_[mid - side * 0.12 * across, PASS_HEIGHT]
    b = np.r_[mid + side * 0.12 * across, PASS_HEIGHT]
    pts = np.stack([p0, a, b, p0])
    return GestureController(body, arm, pts, np.array([0.3, 0.4, 0.3]) * t)


def _fidget(
    body: Any,
    arm: str,
    p0: np.ndarray,
    ws: np.ndarray,
    toward_self: np.ndarray,
    across: np.ndarray,
    duration: float,
    rng: np.random.Generator,
) -> GestureController:
    """Down to rest on the near edge of the demonstrator's side, small movements, back up."""
    rest = np.r_[ws + toward_self * 0.2 + across * rng.uniform(-0.05, 0.05), REST_HEIGHT]
    pts, legs, left = [p0, rest], [0.6], duration
    while left > 0.3:
        d = float(rng.uniform(0.3, 0.6))
        off = rng.normal(0.0, 1.0, 3)
        off *= rng.uniform(0.01, 0.03) / max(float(np.linalg.norm(off)), 1e-9)
        pts.append(rest + off)
        legs.append(d)
        left -= d
    pts.append(p0)
    legs.append(0.6)
    return GestureController(body, arm, np.stack(pts), np.array(legs))
