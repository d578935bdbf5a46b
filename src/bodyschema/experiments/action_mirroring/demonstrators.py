"""Who demonstrates: the robot's twin (a control) or a person with its own body and controller.

``demonstrator.kind`` picks one; both give controllers with the same interface (``update(dt)``,
``done``, ``holding``) for the stream's actions and gestures and for the hand that moves on its
own while the robot babbles (body discovery).  The twin runs the robot's synergies on an arm
built like the robot's (:mod:`bodyschema.behaviour.demonstrator`); the person runs its own
minimum-jerk reaches solved by inverse kinematics on its own arms
(:mod:`bodyschema.behaviour.person`).  Either reads where the objects are from the scene, as a
person looking at the table does; neither is seen by the robot except through the camera.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bodyschema.behaviour.demonstrator import (
    DemonstratorStyle,
    IndependentMover,
    demonstrator_controller,
    demonstrator_gesture,
)
from bodyschema.behaviour.person import PersonStyle, person_controller, person_gesture
from bodyschema.embodiments.humanoid import WORKSPACE, Humanoid
from bodyschema.experiments.action_mirroring.config import DemonstratorConfig
from bodyschema.experiments.action_mirroring.session import CONTROL_DT

__all__ = ["Demonstrator", "person_style", "HELD_OPENING"]

HELD_OPENING = 0.005  # the twin's finger opening above which its closed hand holds something [m]
SHARED = ("speed_scale", "speed_jitter", "path_jitter", "start_jitter", "pull")  # one value for both


def person_style(d: DemonstratorStyle) -> PersonStyle:
    """The person's style with the fields it shares with the twin's taken from ``d`` (one value each).

    The person's own fields (aim scatter, grip force, squeeze, via-point lift, hold time) keep
    :class:`PersonStyle`'s defaults.
    """
    return PersonStyle().model_copy(update={k: getattr(d, k) for k in SHARED})


class Demonstrator:
    """The demonstrator of a run: builds its controllers on the session's current body.

    Args:
        cfg: The demonstrator's settings (``kind``, ``hand``, the style).
        body: The humanoid (built with the same ``kind``).
    """

    def __init__(self, cfg: DemonstratorConfig, body: Humanoid) -> None:
        self.cfg, self.body = cfg, body
        self.kind, self.hand = cfg.kind, cfg.hand

    def action(
        self,
        kind: str,
        target: str,
        place: np.ndarray,
        style: DemonstratorStyle,
        rng: np.random.Generator,
        home: np.ndarray,
        opening: float | None,
    ) -> tuple[Any, float]:
        """A controller of action ``kind`` on ``target`` (``place``: where a place sets it down)."""
        if self.kind == "person":
            ctl, speed, _ = person_controller(
                self.body, self.hand, kind, target, place, WORKSPACE, person_style(style), rng
            )
            return ctl, speed
        ctl, speed, _ = demonstrator_controller(
            self.body, "human", kind, target, place, WORKSPACE, style, rng, None, opening, start=home
        )
        return ctl, speed

    def gesture(
        self, kind: str, duration: float, style: DemonstratorStyle, rng: np.random.Generator, home: np.ndarray
    ) -> Any:
        """A controller of a movement that acts on nothing (``idle``, ``pass``, ``fidget``)."""
        if self.kind == "person":
            return person_gesture(self.body, self.hand, kind, duration, WORKSPACE, person_style(style), rng)
        return demonstrator_gesture(self.body, "human", kind, duration, WORKSPACE, style, rng, start=home)

    def holds(self, ctl: Any) -> float | None:
        """Whether the demonstrator feels it holds something after ``ctl``: the twin's finger opening
        (its hand closed on something, not shut), the person's pads; None when it does not."""
        if self.kind == "person":
            return 1.0 if ctl.holding else None
        opening = float(np.mean(self.body.finger_opening("human")))
        return opening if opening > HELD_OPENING else None

    def home(self, rng: np.random.Generator, jitter: float) -> np.ndarray:
        """Where the twin's hand rests in a stream (home displaced by up to ``jitter``), world (3,) [m]."""
        if self.kind == "person":
            return np.zeros(3)  # the person's controllers draw their own home
        home = np.asarray(self.body.home_point("human"), float).copy()
        home[:2] += rng.uniform(-jitter, jitter, size=2)
        return home

    def mover(self, rng: np.random.Generator) -> Any:
        """The demonstrator's hand moving on its own while the robot babbles: ``step(clock)`` per tick."""
        if self.kind == "person":
            return _PersonMover(self, rng)
        return _TwinMover(self.body, IndependentMover(self.body.home_point("human"), rng))


class _TwinMover:
    def __init__(self, body: Humanoid, mover: IndependentMover) -> None:
        self.body, self.mover = body, mover

    def step(self, clock: float) -> None:
        """Command the twin's arm to the independent mover's point at ``clock`` [s]."""
        self.body.set_arm_target("human", self.body.posture_at("human", self.mover.update(clock)))


class _PersonMover:
    """The person rests, fidgets and passes a hand over the table in its own rhythm."""

    def __init__(self, d: Demonstrator, rng: np.random.Generator) -> None:
        self.d, self.rng, self.ctl = d, rng, None
        self.style = DemonstratorStyle.model_validate(
            {k: getattr(d.cfg, k) for k in DemonstratorStyle.model_fields}
        )

    def step(self, clock: float) -> None:
        """Advance the current gesture one control tick; start the next when it is done."""
        if self.ctl is None or self.ctl.done:
            kind = str(self.rng.choice(["fidget", "idle", "fidget", "pass"]))
            self.ctl = self.d.gesture(
                kind, float(self.rng.uniform(1.0, 3.0)), self.style, self.rng, np.zeros(3)
            )
        self.ctl.update(CONTROL_DT)
