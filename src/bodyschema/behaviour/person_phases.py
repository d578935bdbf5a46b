"""The phases of the person's movements and the controller that runs them in turn.

A :class:`PersonController` holds a queue of phases; each phase starts when the previous one has
finished (so a reach is planned from where the hand really is, as felt by the arm's joints) and is
stepped every control tick:

- :class:`Move`: a minimum-jerk hand path through a via point, timed by Fitts' law at the trial's
  speed, its end scattered by Schmidt's law, solved by IK at its start and played to the servos;
- :class:`Close`: close the fingers until thumb and a finger feel ``grip_force``, then squeeze;
- :class:`Open`: open the hand (the object, if any, is let go);
- :class:`Wait`: keep the posture.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from bodyschema.behaviour.person_reach import (
    IK_DT,
    PersonIK,
    endpoint_scatter,
    fitts_duration,
    min_jerk,
    min_jerk_via,
    palm_down,
)
from bodyschema.embodiments.person import OPEN_CLOSURE, PersonBody
from bodyschema.embodiments.person_mjcf import PERSON

__all__ = ["PersonController", "Move", "Close", "Open", "Wait", "CLOSE_RATE", "SETTLE"]

CLOSE_RATE = 2.5  # closure per second while closing (a full fist in 0.4 s)
SETTLE = 0.08  # time the servos get after a planned path ends [s]
OPEN_TIME = 0.3  # time to open the hand [s]


class PersonController:
    """Runs the person's phases for one hand, one after the other.

    Args:
        person: The person's body (``body.person``).
        hand: ``"right"`` or ``"left"``.
        ik: The person's inverse kinematics.
        style: A :class:`~bodyschema.behaviour.person.PersonStyle`.
        speed: The trial's speed factor (movement times are divided by it).
        rng: Generator of the movements' variation.

    Attributes:
        phases: The phases still to run.
        done: Every phase has finished.
        holding: The last grasp closed on something (thumb and a finger pressed), not yet opened.
        closure: The fingers' commanded closure (0 open, 1 a fist).
    """

    def __init__(
        self, person: PersonBody, hand: str, ik: PersonIK, style: Any, speed: float, rng: np.random.Generator
    ) -> None:
        self.person, self.hand, self.ik, self.style = person, hand, ik, style
        self.speed, self.rng = float(speed), rng
        self.phases: deque[Any] = deque()
        self.current: Any = None
        self.done = False
        self.holding = False
        self.closure = OPEN_CLOSURE

    def update(self, dt: float) -> None:
        """Advance the current phase by ``dt`` [s] (starting the next one when it is due)."""
        if self.done:
            return
        if self.current is None:
            if not self.phases:
                self.done = True
                return
            self.current = self.phases.popleft()
            self.current.start(self)
        if self.current.step(self, dt):
            self.current = None
            self.done = not self.phases

    def shoulder(self) -> np.ndarray:
        """World (x, y) of this hand's shoulder [m] (the person knows its own body)."""
        side = 1.0 if self.hand == "left" else -1.0
        c, s = math.cos(self.person.yaw), math.sin(self.person.yaw)
        fx, fy = PERSON.shoulder_forward, side * PERSON.shoulder_half_width
        return self.person.base[:2] + np.array([c * fx - s * fy, s * fx + c * fy])


class Move:
    """A reach of the hand's grasp point to ``goal(current)`` (3,) [m] along a curved min-jerk path.

    Args:
        goal: Maps the felt current grasp point (3,) to the goal (3,) [m] (read when the move starts).
        lift: Rise of the via point above the straight line [m] (``style.lift`` if None), scaled
            down for moves shorter than 0.3 m.
        aim: Scatter the end point by Schmidt's law (reaches to a target).
        closure: Finger closure to reach by the end of the move (unchanged if None).
    """

    def __init__(
        self,
        goal: Callable[[np.ndarray], np.ndarray],
        lift: float | None = None,
        aim: bool = False,
        closure: float | None = None,
    ) -> None:
        self.goal, self.lift, self.aim, self.closure = goal, lift, aim, closure
        self.t = 0.0

    def start(self, ctl: PersonController) -> None:
        """Plan the path from the felt posture and solve its joint angles."""
        st, rng = ctl.style, ctl.rng
        q0 = ctl.person.joint_angles(ctl.hand)
        p0, r0 = ctl.ik.forward(ctl.hand, q0)
        goal = np.asarray(self.goal(p0), float).copy()
        dist = float(np.linalg.norm(goal - p0))
        self.duration = fitts_duration(dist) / ctl.speed
        if self.aim:
            sd = endpoint_scatter(dist, self.duration, st.aim_jitter)
            goal[:2] += np.clip(rng.normal(0.0, sd, size=2), -2.5 * sd, 2.5 * sd)
        span = goal - p0
        across = np.array([-span[1], span[0], 0.0]) / max(float(np.hypot(span[0], span[1])), 1e-6)
        lift = (st.lift if self.lift is None else self.lift) * min(1.0, dist / 0.3)
        via = (
            0.5 * (p0 + goal)
            + [0.0, 0.0, lift]
            + across * rng.normal(0.0, st.path_jitter) * min(1.0, dist / 0.3)
        )
        n = max(2, int(math.ceil(self.duration / IK_DT)) + 1)
        s = np.linspace(0.0, 1.0, n)
        points, _ = min_jerk_via(p0, via, goal, s)
        # the hand turns from how it is to palm down, fingers away from the shoulder (slerp, min-jerk phase)
        ends = Rotation.from_matrix(np.stack([r0, palm_down(goal[:2] - ctl.shoulder())]))
        rots = Slerp([0.0, 1.0], ends)(min_jerk(np.zeros(1), np.ones(1), s)[:, 0]).as_matrix()
        self.plan = ctl.ik.plan(ctl.hand, q0, points, rots)
        self.c0 = ctl.closure
        self.lag = ctl.person.servo_lag(ctl.hand)  # the targets lead by the servos' lag
        self.t = 0.0

    def step(self, ctl: PersonController, dt: float) -> bool:
        """Command the planned posture at the move's time; True when it has ended and settled."""
        self.t += dt
        u = min(1.0, self.t / self.duration) * (len(self.plan) - 1)
        i = min(int(u), len(self.plan) - 2)
        dq = self.plan[i + 1] - self.plan[i]
        rate = dq * (len(self.plan) - 1) / self.duration if self.t < self.duration else 0.0 * dq
        ctl.person.set_arm_target(ctl.hand, self.plan[i] + (u - i) * dq + self.lag * rate)
        if self.closure is not None:
            ctl.closure = self.c0 + (self.closure - self.c0) * min(1.0, self.t / self.duration)
            ctl.person.set_closure(ctl.hand, ctl.closure)
        return self.t >= self.duration + SETTLE


class Close:
    """Close the fingers until the thumb pad and a finger pad both feel ``style.grip_force``, then squeeze."""

    def start(self, ctl: PersonController) -> None:
        """Begin closing from the current closure."""
        self.gripped_at: float | None = None
        self.t = 0.0

    def step(self, ctl: PersonController, dt: float) -> bool:
        """Close a little more, or squeeze once both pads press; True when the grip has settled or missed."""
        self.t += dt
        if self.gripped_at is not None:
            return self.t - self.gripped_at >= 0.15
        pads = ctl.person.pad_forces(ctl.hand)
        if pads[0] > ctl.style.grip_force and pads[1:].max() > ctl.style.grip_force:
            ctl.closure += ctl.style.squeeze
            ctl.holding, self.gripped_at = True, self.t
        elif ctl.closure >= 1.1:  # a fist and nothing in it: a miss
            ctl.holding = False
            return True
        else:
            ctl.closure += CLOSE_RATE * dt
        ctl.person.set_closure(ctl.hand, ctl.closure)
        return False


class Open:
    """Open the hand over :data:`OPEN_TIME` (what it held is let go).

    Args:
        by: Open by this much closure only (a release: the fingers just leave the object, so they
            do not push it; the hand opens fully on its way home), fully if None.
    """

    def __init__(self, by: float | None = None) -> None:
        self.by = by

    def start(self, ctl: PersonController) -> None:
        """Begin opening."""
        self.t, self.c0 = 0.0, ctl.closure
        self.c1 = OPEN_CLOSURE if self.by is None else max(OPEN_CLOSURE, self.c0 - self.by)
        ctl.holding = False

    def step(self, ctl: PersonController, dt: float) -> bool:
        """Open a little more; True when open."""
        self.t += dt
        ctl.closure = self.c0 + (self.c1 - self.c0) * min(1.0, self.t / OPEN_TIME)
        ctl.person.set_closure(ctl.hand, ctl.closure)
        return self.t >= OPEN_TIME + 0.05


class Wait:
    """Keep the posture for ``duration`` [s]."""

    def __init__(self, duration: float) -> None:
        self.duration = float(duration)

    def start(self, ctl: PersonController) -> None:
        """Begin waiting."""
        self.t = 0.0

    def step(self, ctl: PersonController, dt: float) -> bool:
        """True when the time is up."""
        self.t += dt
        return self.t >= self.duration
