"""The person demonstrator's own controller: human-like reaches, grasps by touch, and gestures.

This is not the robot's synergy controller and does not run Table II's codes.  The person acts as
people do at a table (:mod:`bodyschema.behaviour.person_reach` has the movement models):

- every hand movement is a minimum-jerk path through a via point above and beside the straight
  line (curved, with a bell-shaped speed profile), timed by Fitts' law and divided by the trial's
  speed factor ``speed_scale * exp(N(0, speed_jitter))``; its end scatters by Schmidt's law (a
  faster movement scatters more), ``aim_jitter`` being the scatter of a nominal 0.3 m reach;
- the joint angles are solved by inverse kinematics (mink) on the person's own arms when each
  movement starts, from the arm's felt joint angles, and played to the position servos;
- a grasp closes the fingers until the thumb pad and a finger pad both press harder than
  ``grip_force``, then squeezes a little more; the object is held by friction alone and released by
  opening the hand.

The person perceives the scene as a person does: it reads where the objects are from the body
(``body.object_position``, as the twin demonstrator does) and feels its own joints and finger pads.
It never sets a pose after the scene's reset.

API (``hand`` is the person's own ``"right"`` or ``"left"``; ``body`` a
:class:`~bodyschema.embodiments.humanoid.Humanoid` built with ``demonstrator="person"``)::

    person_controller(body, hand, action, target, place_point, workspace, style, rng)
        -> (controller, speed_factor, home)
    person_gesture(body, hand, kind, duration, workspace, style, rng) -> controller

``action`` is one of :data:`ACTIONS`: ``hold`` (grasp and lift, keep it held), ``place`` (set a
held object down at ``place_point``, let go, hand home), ``take`` (grasp, pull it towards itself,
set it down, let go, hand home), ``pick`` (grasp it and bring it home, held: a later ``place``
starts from it).  ``kind`` is one of :data:`GESTURES`: ``pass`` (the hand passes high over the
table and back, touching nothing), ``fidget`` (it lowers to a free spot near its side, rests and
fidgets), ``idle`` (it stays still).  A controller has ``update(dt)`` (call every control tick
before the physics steps, ``dt`` [s]), ``done`` and ``holding`` (the pads' last grasp held).
"""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np

from bodyschema.behaviour.person_phases import Close, Move, Open, PersonController, Wait
from bodyschema.behaviour.person_reach import person_ik
from bodyschema.config import Config, param
from bodyschema.embodiments.humanoid_scene import (
    DISTRACTOR_POS,
    OBJECT_HALF_HEIGHT,
    OBJECTS,
    ROBOT_ARMS,
    TABLE_Z,
)
from bodyschema.embodiments.person import HANDS
from bodyschema.errors import UnknownNameError

__all__ = ["PersonStyle", "person_controller", "person_gesture", "ACTIONS", "GESTURES", "PersonController"]

ACTIONS = ("hold", "place", "take", "pick")
GESTURES = ("pass", "fidget", "idle")
PASS_HEIGHT = 0.21  # grasp-point height of a pass over the table [m]: the open hand clears 0.12 m
REST_HEIGHT = 0.085  # grasp-point height of a hand resting on the table's edge [m]
RELEASE = 0.3  # closure a release opens by before the hand lifts off (fingers just leave the object)


class PersonStyle(Config):
    """How the person moves: speed, its variation from trial to trial, and its grip."""

    speed_scale: float = param(
        1.0, doc="speed relative to a nominal adult reach (Fitts' law timing)", gt=0, le=4
    )
    speed_jitter: float = param(
        0.15, doc="log-normal spread of each trial's speed; at most 1 (a factor e either way)", ge=0, le=1.0
    )
    path_jitter: float = param(
        0.03,
        unit="m",
        doc="standard deviation of a via point's sideways displacement; at most 0.15 m",
        ge=0,
        le=0.15,
    )
    start_jitter: float = param(
        0.02,
        unit="m",
        doc="largest displacement of the home the hand returns to; at most 0.1 m",
        ge=0,
        le=0.1,
    )
    aim_jitter: float = param(
        0.004,
        unit="m",
        doc="end-point scatter (standard deviation) of a nominal 0.3 m reach; faster reaches scatter more "
        "(Schmidt's law); at most 0.03 m",
        ge=0,
        le=0.03,
    )
    lift: float = param(
        0.07,
        unit="m",
        doc="how far a reach's via point rises above the straight line (curved paths)",
        ge=0,
        le=0.2,
    )
    pull: float = param(0.17, unit="m", doc="how far towards itself a take pulls the object", gt=0, le=0.3)
    grip_force: float = param(
        0.4, unit="N", doc="pad force of thumb and a finger that ends the closing of a grasp", gt=0, le=5
    )
    squeeze: float = param(
        0.12, doc="closure added after contact (the grip), of a full fist's 1", ge=0, le=0.5
    )
    hold_time: float = param(
        0.6, unit="s", doc="how long a hold keeps the object up before it is done", ge=0, le=5
    )


def _check(hand: str, name: str, allowed: tuple[str, ...], what: str) -> None:
    if hand not in HANDS:
        raise UnknownNameError(f"unknown hand {hand!r}; expected one of {list(HANDS)}")
    if name not in allowed:
        raise UnknownNameError(f"unknown person {what} {name!r}; expected one of {list(allowed)}")


def _new(
    body: Any, hand: str, style: PersonStyle, rng: np.random.Generator
) -> tuple[PersonController, float]:
    """A controller of ``hand`` at the trial's speed factor (drawn from ``rng``)."""
    speed = float(style.speed_scale * np.exp(rng.normal(0.0, style.speed_jitter)))
    ik = person_ik(body.person.kinematic_xml())
    return PersonController(body.person, hand, ik, style, speed, rng), speed


def _home(ctl: PersonController, style: PersonStyle, rng: np.random.Generator) -> np.ndarray:
    """Where the hand returns: its rest point displaced by up to ``start_jitter``, world (3,) [m]."""
    home, _ = ctl.ik.forward(ctl.hand, ctl.person.rest_posture(ctl.hand))
    home[:2] += rng.uniform(-style.start_jitter, style.start_jitter, size=2)
    return home


def _grasp_height(obj: str, centre: np.ndarray) -> float:
    """Grasp-point height [m] for ``obj`` standing with its centre at ``centre``: its middle.

    A tall object held nearer its top hangs tilted from the grip (the bottle by 14-26 degrees) and
    falls when set down so, then rolls: in 30 of the person's own hold-and-put-back trials it stood
    4 times held 0.025 m below its top, 17 times held round its middle (tilted grips remain).
    """
    return float(centre[2] + 0.004)


def _grasp(body: Any, ctl: PersonController, target: str) -> list[Any]:
    """Phases that reach ``target`` (seen where it stands now), close on it and lift it a little."""
    c = body.object_position(target)
    goal = np.array([c[0], c[1], _grasp_height(target, c)])
    return [
        Move(lambda _: goal, aim=True),
        Close(),
        Move(lambda cur: cur + [0.0, 0.0, 0.03], lift=0.0),
    ]


def _put_down(ctl: PersonController, target: str, body: Any, xy: np.ndarray, home: np.ndarray) -> list[Any]:
    """Phases that set the held ``target`` down at ``xy`` (2,), let go and bring the hand home."""

    def above(cur: np.ndarray) -> np.ndarray:
        # where the object sits in the hand (seen); an empty hand goes down to where it would be
        off = body.object_position(target) - cur if ctl.holding else np.zeros(3)
        z = TABLE_Z + OBJECT_HALF_HEIGHT[target] - off[2] + 0.004
        return np.array([xy[0] - off[0], xy[1] - off[1], z])

    return [
        Move(above, aim=True),
        Wait(0.1),
        Open(by=RELEASE),
        Move(lambda cur: cur + [0.0, 0.0, 0.07], lift=0.0),
        Move(lambda _: home, closure=0.0),
    ]


def person_controller(
    body: Any,
    hand: str,
    action: str,
    target: str,
    place_point: np.ndarray,
    workspace: np.ndarray,
    style: PersonStyle,
    rng: np.random.Generator,
) -> tuple[PersonController, float, np.ndarray]:
    """A controller that will perform ``action`` on ``target`` with the person's ``hand``.

    Args:
        body: The humanoid with the person (``body.person``, ``body.object_position``).
        hand: ``"right"`` or ``"left"``, the person's own.
        action: One of :data:`ACTIONS`.
        target: The object's name.
        place_point: Where a place sets the object down, world (2,) [m].
        workspace: Centre of the action workspace, world (2,) [m]; "towards itself" is from there
            to the person's root.
        style: How the person moves.
        rng: Generator of the trial's variation (speed, paths, aim, home).

    Returns:
        ``(controller, speed_factor, home (3,) [m])``.

    Raises:
        UnknownNameError: For an unknown hand, action or object.
    """
    _check(hand, action, ACTIONS, "action")
    if target not in OBJECTS:
        raise UnknownNameError(f"unknown object {target!r}; expected one of {list(OBJECTS)}")
    ctl, speed = _new(body, hand, style, rng)
    home = _home(ctl, style, rng)
    toward = body.person.base[:2] - np.asarray(workspace, float)[:2]
    toward /= np.linalg.norm(toward)
    if action == "place":
        phases = _put_down(ctl, target, body, np.asarray(place_point, float)[:2], home)
        ctl.holding = bool(np.any(body.person.pad_forces(hand)[1:] > style.grip_force)) and bool(
            body.person.pad_forces(hand)[0] > style.grip_force
        )
    else:
        phases = _grasp(body, ctl, target)
        if action == "hold":
            phases += [Move(lambda cur: cur + [0.0, 0.0, 0.08], lift=0.0), Wait(style.hold_time)]
        elif action == "pick":
            phases += [Move(lambda _: home)]
        else:  # take: pull it towards itself along the table, set it down
            start = body.object_position(target)[:2]
            dest = start + toward * style.pull
            phases += _put_down(ctl, target, body, dest, home)
    ctl.phases = deque(phases)
    return ctl, speed, home


def _free_spot(body: Any, home: np.ndarray, toward: np.ndarray, ws: np.ndarray) -> np.ndarray:
    """A resting spot near ``home`` (3,) [m], towards the person, as far as it sees from everything.

    What it keeps clear of: the objects (it sees where they are), the mug and where the robot's
    hands rest (the robot's home points, not the simulator's state);
    it stays on its side (no nearer the workspace centre ``ws`` (2,) than ``home``).
    """
    side = np.array([-toward[1], toward[0]])
    seen = [body.object_position(o)[:2] for o in OBJECTS] + [DISTRACTOR_POS]
    seen += [body.home_point(a)[:2] for a in ROBOT_ARMS]
    best, clear = home[:2], -1.0
    for a in (0.0, 0.06, 0.12, 0.18, 0.24):
        for b in (-0.12, -0.08, -0.04, 0.0, 0.04, 0.08, 0.12):
            p = home[:2] + a * toward + b * side
            if np.linalg.norm(p - ws) < np.linalg.norm(home[:2] - ws):
                continue
            d = min(float(np.linalg.norm(p - q)) for q in seen)
            if d > clear:
                best, clear = p, d
    return np.array([best[0], best[1], TABLE_Z + REST_HEIGHT])


def person_gesture(
    body: Any,
    hand: str,
    kind: str,
    duration: float,
    workspace: np.ndarray,
    style: PersonStyle,
    rng: np.random.Generator,
) -> PersonController:
    """A controller of a movement that demonstrates nothing: ``kind`` of :data:`GESTURES`.

    Args:
        body: The humanoid with the person.
        hand: ``"right"`` or ``"left"``.
        kind: ``"pass"``, ``"fidget"`` or ``"idle"``.
        duration: How long the gesture lasts [s] (a pass takes at least its two movements).
        workspace: Centre of the action workspace, world (2,) [m].
        style: How the person moves.
        rng: Generator of the gesture's variation.

    Raises:
        UnknownNameError: For an unknown hand or gesture.
    """
    _check(hand, kind, GESTURES, "gesture")
    ctl, _ = _new(body, hand, style, rng)
    home = _home(ctl, style, rng)
    ws = np.asarray(workspace, float)[:2]
    toward = body.person.base[:2] - ws
    toward /= np.linalg.norm(toward)
    if kind == "idle":
        phases: list[Any] = [Wait(duration)]
    elif kind == "pass":
        side = np.array([-toward[1], toward[0]]) * rng.uniform(-0.15, 0.15)
        far = np.array([*(ws + side), TABLE_Z + PASS_HEIGHT])
        up = np.array([home[0], home[1], max(home[2], TABLE_Z + PASS_HEIGHT)])
        phases = [
            Move(lambda _: up, lift=0.02),
            Move(lambda _: far, lift=0.04),
            Wait(max(0.0, duration - 2.5)),
        ]
        phases += [Move(lambda _: up, lift=0.04), Move(lambda _: home, lift=0.0)]
    else:
        spot = _free_spot(body, home, toward, ws)
        phases = [Move(lambda _: spot, lift=0.02)]
        t = 0.0
        while t < max(duration - 1.5, 0.3):
            wiggle = spot + np.r_[rng.uniform(-0.02, 0.02, size=2), rng.uniform(0.0, 0.02)]
            phases += [Move(lambda _, w=wiggle: w, lift=0.0, closure=float(rng.uniform(0.0, 0.35)))]
            t += 0.45
        phases += [Move(lambda _: home, lift=0.02, closure=0.0)]
    ctl.phases = deque(phases)
    return ctl
