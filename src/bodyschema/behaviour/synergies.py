"""Motor synergy units, their target states, and sequential action codes (the paper's Table I, II).

An action is a sequence of single codes ``(unit, state)``: the unit is one of the synergy units
``LA, RA`` (left/right arm) or ``LH, RH`` (left/right hand); an arm's target state is one of
``HO, TA, NE, FA`` (home, target, near, far) and a hand's one of ``RE, GR`` (release, grasp).
Table II's actions are::

    hold   {LA,TA} {LH,GR} {LA,HO}
    place  {LA,TA} {LH,RE} {LA,HO}      (the paper prints {LH,HO}; a hand has no HO state)
    take   {LA,TA} {LA,NE}

A code is only a plan; where an arm state leads is decoded when it is executed, by a callable the
caller supplies (the robot's visuo-motor context: the target's seen location -> a posture), so the
same code acts on an object wherever it lies.  :class:`SynergyController` executes a code on one
arm and hand of a body, one control tick at a time:

- arm states move the grasp point through a chain of way points in the arm's *synergy coordinates*
  (any coordinates the caller maps to joint angles; the robot uses yaw, horizontal reach and
  height in its shoulder frame), with minimum-jerk timing; reaching ``TA`` goes over the target
  at an approach height and then down, ``HO`` lifts first, ``NE``/``FA`` slide along at the
  current height; a ``TA`` followed by ``NE``/``FA`` comes down behind the target (seen from the
  slide's end), closes the fingers into a paddle and so pushes the target along;
- ``GR`` closes the fingers, and the grasp reflex locks the grip as soon as both fingers feel the
  object (the sum of each finger's taxels ``T_i`` exceeds a threshold): the fingers then press
  with a fixed squeeze instead of closing further; ``RE`` opens them;
- after the last code the arm rests: if it is not home it lifts and returns home (the paper's take
  "retracted afterwards"; hold and place end at home already).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydantic import model_validator

from bodyschema.behaviour.profiles import min_jerk
from bodyschema.config import Config, param
from bodyschema.errors import InputError, UnknownNameError

__all__ = [
    "UNITS",
    "STATES",
    "ARM_STATES",
    "HAND_STATES",
    "ACTION_CODES",
    "action_code",
    "parse_code",
    "encode_code",
    "decode_code",
    "code_text",
    "random_code",
    "SynergyTiming",
    "SynergyController",
]

UNITS: tuple[str, ...] = ("LA", "RA", "LH", "RH")
STATES: tuple[str, ...] = ("HO", "TA", "NE", "FA", "RE", "GR")
ARM_STATES: tuple[str, ...] = ("HO", "TA", "NE", "FA")
HAND_STATES: tuple[str, ...] = ("RE", "GR")

Code = tuple[tuple[str, str], ...]

ACTION_CODES: dict[str, Code] = {
    "hold": (("LA", "TA"), ("LH", "GR"), ("LA", "HO")),
    "place": (("LA", "TA"), ("LH", "RE"), ("LA", "HO")),
    "take": (("LA", "TA"), ("LA", "NE")),
}


def action_code(name: str) -> Code:
    """Table II's sequential code of action ``name`` (``hold``, ``place``, ``take``).

    Raises:
        UnknownNameError: For any other name.
    """
    if name not in ACTION_CODES:
        raise UnknownNameError(f"unknown action {name!r}; expected one of {sorted(ACTION_CODES)}")
    return ACTION_CODES[name]


def parse_code(code: Sequence[Sequence[str]]) -> Code:
    """Validate a sequential action code and return it as a tuple of ``(unit, state)`` pairs.

    Raises:
        InputError: For an unknown unit or state, an arm state on a hand or the reverse.
    """
    out = []
    for k, step in enumerate(code):
        if len(step) != 2:
            raise InputError(
                f"action code step {k} = {step!r}: expected a (unit, state) pair like ('LA', 'TA')"
            )
        unit, state = str(step[0]), str(step[1])
        if unit not in UNITS:
            raise InputError(f"action code step {k}: unknown synergy unit {unit!r}; expected one of {UNITS}")
        allowed = ARM_STATES if unit.endswith("A") else HAND_STATES
        if state not in allowed:
            raise InputError(
                f"action code step {k}: {unit} has no target state {state!r}; expected one of {allowed}"
            )
        out.append((unit, state))
    if not out:
        raise InputError("empty action code: expected at least one (unit, state) pair")
    return tuple(out)


def encode_code(code: Sequence[Sequence[str]]) -> np.ndarray:
    """The code as the paper's couples of binary vectors: shape (n_steps, 4 + 6), one-hot unit, state."""
    c = parse_code(code)
    out = np.zeros((len(c), len(UNITS) + len(STATES)), dtype=np.uint8)
    for k, (u, s) in enumerate(c):
        out[k, UNITS.index(u)] = 1
        out[k, len(UNITS) + STATES.index(s)] = 1
    return out


def decode_code(bits: np.ndarray) -> Code:
    """Inverse of :func:`encode_code`."""
    b = np.asarray(bits)
    if b.ndim != 2 or b.shape[1] != len(UNITS) + len(STATES):
        raise InputError(
            f"binary action code of shape {b.shape}: expected (n_steps, {len(UNITS) + len(STATES)})"
        )
    return parse_code(
        [(UNITS[int(np.argmax(r[: len(UNITS)]))], STATES[int(np.argmax(r[len(UNITS) :]))]) for r in b]
    )


def code_text(code: Sequence[Sequence[str]]) -> str:
    """``{{LA,TA},{LH,GR},...}`` as in the paper."""
    return "{" + ",".join("{" + u + "," + s + "}" for u, s in parse_code(code)) + "}"


def random_code(rng: np.random.Generator, max_len: int = 3, side: str = "L") -> Code:
    """A random sequential code for action babbling: 1..max_len steps of one side's arm and hand.

    Consecutive steps never repeat the same unit and state.
    """
    n = int(rng.integers(1, max_len + 1))
    steps: list[tuple[str, str]] = []
    choices = [(side + "A", s) for s in ARM_STATES] + [(side + "H", s) for s in HAND_STATES]
    while len(steps) < n:
        c = choices[int(rng.integers(len(choices)))]
        if steps and steps[-1] == c:
            continue
        steps.append(c)
    return tuple(steps)


class SynergyTiming(Config):
    """Timing and geometry of the synergies (the paper gives none; chosen for the simulated humanoid)."""

    speed: float = param(
        0.25,
        unit="m/s",
        doc="grasp-point travel speed of the synergies, in synergy coordinates per second (m/s for "
        "metric ones); at most 2 m/s, faster than a human arm moves an object",
        gt=0,
        le=2.0,
    )
    min_duration: float = param(
        0.35,
        unit="s",
        doc="shortest movement; at most 5 s (a code then lasts longer than a clip)",
        gt=0,
        le=5.0,
    )
    approach_height: float = param(
        0.11,
        unit="m",
        doc="height of the way point above a target; at most 0.3 m (the arm's reach above the table)",
        gt=0,
        le=0.3,
    )
    grasp_height: float = param(
        0.03,
        unit="m",
        doc="height of the grasp point when grasping on the table; below approach_height, at most 0.15 m",
        gt=0,
        le=0.15,
    )
    place_height: float = param(
        0.035,
        unit="m",
        doc="height of the grasp point when setting a held object down; below approach_height, at most "
        "0.15 m",
        gt=0,
        le=0.15,
    )
    grip_time: float = param(0.5, unit="s", doc="time the fingers take to close; at most 5 s", gt=0, le=5.0)
    release_time: float = param(
        0.35, unit="s", doc="time the fingers take to open; at most 5 s", gt=0, le=5.0
    )
    settle: float = param(0.15, unit="s", doc="pause after each code; at most 5 s", ge=0, le=5.0)
    open_width: float = param(
        0.05,
        unit="m",
        doc="finger slide position when open; at most 0.07 m, the end of the finger slides' range",
        gt=0,
        le=0.07,
    )
    squeeze: float = param(
        0.02,
        unit="m",
        doc="how far the grip reflex presses past the contact; at most 0.05 m (the slides' servo "
        "then presses with its full force)",
        ge=0,
        le=0.05,
    )
    touch_threshold: float = param(
        0.05,
        unit="N",
        symbol="T_i",
        doc="finger activation T_i (eq. 12) that counts as touch; at most 6 N, the finger servos' "
        "largest force (a higher threshold is never reached)",
        gt=0,
        le=6.0,
    )
    push_offset: float = param(
        0.07,
        unit="m",
        doc="how far behind a target the hand comes down before pushing it; at most 0.2 m",
        ge=0,
        le=0.2,
    )

    @model_validator(mode="after")
    def _heights(self) -> SynergyTiming:
        if max(self.grasp_height, self.place_height) >= self.approach_height:
            raise ValueError(
                f"grasp_height={self.grasp_height:g} and place_height={self.place_height:g} must be below "
                f"approach_height={self.approach_height:g} (the way point is above the target)"
            )
        return self


@dataclass
class _Segment:
    duration: float
    start: np.ndarray | None  # synergy coordinates (None: hold still)
    end: np.ndarray | None
    fingers: str | None = None  # "close", "open" or None
    label: str = ""


@dataclass
class _Plan:
    """The segments of one code's execution, built move by move from the current coordinates."""

    timing: SynergyTiming
    metric: np.ndarray | None
    speed_scale: float
    via: Callable[[np.ndarray, np.ndarray], np.ndarray] | None
    cur: np.ndarray
    segments: list[_Segment] = field(default_factory=list)

    def move(self, to: np.ndarray, label: str, fingers: str | None = None, scale: float = 1.0) -> None:
        """A minimum-jerk move of the grasp point to ``to`` at the synergies' speed."""
        tm = self.timing
        to = np.asarray(to, float)
        d = np.abs(to - self.cur) * (self.metric if self.metric is not None else 1.0)
        dur = max(tm.min_duration, float(np.linalg.norm(d)) / (tm.speed * self.speed_scale * scale))
        self.segments.append(_Segment(dur, self.cur.copy(), to.copy(), fingers, label))
        self.cur = to.copy()

    def transport(self, to: np.ndarray, label: str) -> None:
        """A move to ``to``, through the ``via`` way point if there is one."""
        if self.via is not None:
            self.move(np.asarray(self.via(self.cur, to), float), label)
        self.move(to, label)

    def pause(self, duration: float, fingers: str | None, label: str) -> None:
        """The arm still for ``duration`` [s] while the fingers do ``fingers`` (or nothing)."""
        self.segments.append(_Segment(duration, None, None, fingers, label))


@dataclass
class SynergyController:
    """Executes sequential action codes on one arm and hand of a body.

    Args:
        body: The embodiment (``set_arm_target``, ``set_fingers``, ``finger_touch``, ``finger_opening``).
        arm: The arm's name in the body.
        to_joints: Synergy coordinates (3,) -> joint angles (4,) [rad].
        home: Synergy coordinates of the home posture (3,).
        timing: Speeds, heights and grip parameters.
        metric: Per-coordinate scale that turns coordinate differences into travel distance (3,)
            (e.g. the reach for a yaw angle); default ones.

    Attributes:
        holding: Whether the grip reflex holds something.
        log: One entry per executed code: label, start and end time [s].
    """

    body: Any
    arm: str
    to_joints: Callable[[np.ndarray], np.ndarray]
    home: np.ndarray
    timing: SynergyTiming = field(default_factory=SynergyTiming)
    metric: np.ndarray | None = None
    holding: bool = False
    log: list[tuple[str, float, float]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.home = np.asarray(self.home, float)
        self.coords = self.home.copy()
        self._segments: list[_Segment] = []
        self._t = 0.0  # time into the current segment [s]
        self._clock = 0.0
        self._finger_cmd = self.timing.open_width
        self._grip_from = self.timing.open_width
        self._lock: float | None = None
        self._current: _Segment | None = None

    # ------------------------------------------------------------------ planning
    def start(
        self,
        code: Sequence[Sequence[str]],
        decode: Callable[[str, np.ndarray], np.ndarray],
        speed_scale: float = 1.0,
        via: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
    ) -> None:
        """Plan the execution of ``code``.

        Args:
            code: Sequential action code.
            decode: ``decode(state, coords)`` -> synergy coordinates (x, y part) of an arm target
                state given the current coordinates; the height is set by the controller.
            speed_scale: Multiplies every speed (1 = nominal).
            via: Optional ``via(start, end)`` -> an intermediate way point for transport moves
                (path variation); ``None`` moves straight.

        Raises:
            InputError: For an invalid code or a non-positive speed scale.
        """
        c = parse_code(code)
        if not speed_scale > 0:
            raise InputError(f"speed_scale={speed_scale}: expected a positive number")
        tm = self.timing
        plan = _Plan(tm, self.metric, speed_scale, via, self.coords.copy())
        holding = self.holding
        at_home = bool(np.allclose(plan.cur, self.home, atol=1e-3))
        for k, (unit, state) in enumerate(c):
            label = f"{unit},{state}"
            if unit.endswith("A"):
                if state == "HO":
                    plan.move(np.r_[plan.cur[:2], max(plan.cur[2], tm.approach_height)], label)
                    plan.transport(self.home, label)
                    at_home = True
                    continue
                xy = np.asarray(decode(state, plan.cur), float)[:2]
                if state == "TA":
                    nxt = c[k + 1] if k + 1 < len(c) else None
                    push = nxt is not None and nxt[0] == unit and nxt[1] in ("NE", "FA") and not holding
                    self._plan_target(plan, xy, nxt[1] if push and nxt else None, decode, holding, label)
                else:  # NE, FA: slide at the current height
                    plan.move(np.r_[xy, plan.cur[2]], label, scale=0.6)
                at_home = False
            else:
                if state == "GR":
                    plan.pause(tm.grip_time, "close", label)
                    holding = True
                else:
                    plan.pause(tm.release_time, "open", label)
                    holding = False
            plan.pause(tm.settle, None, label)
        if not at_home:  # rest: lift (opening an empty hand) and return home
            plan.move(
                np.r_[plan.cur[:2], max(plan.cur[2], tm.approach_height)], "rest", None if holding else "open"
            )
            plan.transport(self.home, "rest")
        self._segments = plan.segments
        self._t = 0.0
        self._current = None

    def _plan_target(
        self,
        plan: _Plan,
        xy: np.ndarray,
        push_to: str | None,
        decode: Callable[[str, np.ndarray], np.ndarray],
        holding: bool,
        label: str,
    ) -> None:
        """Reach state ``TA`` at ``xy``: over the target at the approach height, then down.

        With ``push_to`` (the next state, ``NE`` or ``FA``) the hand comes down behind the target,
        seen from where it will be pushed, and closes its fingers into a paddle.
        """
        tm = self.timing
        metric = self.metric if self.metric is not None else np.ones(3)
        low = tm.place_height if holding else tm.grasp_height
        if push_to is not None:
            dest = np.asarray(decode(push_to, np.r_[xy, low]), dtype=np.float64)[:2]
            away = (xy - dest) * metric[:2]
            n = float(np.linalg.norm(away))
            if n > 1e-9:
                xy = xy + away / n * tm.push_offset / metric[:2]
        if plan.cur[2] < tm.approach_height - 1e-3:
            plan.move(np.r_[plan.cur[:2], tm.approach_height], label)
        plan.transport(np.r_[xy, tm.approach_height], label)
        plan.move(np.r_[xy, low], label, scale=0.5)
        if push_to is not None:  # fingers together: the hand becomes a paddle
            plan.pause(tm.grip_time * 0.6, "paddle", label)

    @property
    def done(self) -> bool:
        """Whether every planned segment has been executed."""
        return not self._segments and self._current is None

    # ------------------------------------------------------------------ execution
    def update(self, dt: float) -> None:
        """Advance ``dt`` seconds: set the arm's servo targets and the fingers' command."""
        self._clock += dt
        if self._current is None and self._segments:
            self._current = self._segments.pop(0)
            self._t = 0.0
            if self._current.fingers in ("close", "paddle"):
                self._grip_from = float(np.mean(self.body.finger_opening(self.arm)))
                self._lock = None
            if not self.log or self.log[-1][0] != self._current.label:
                self.log.append((self._current.label, self._clock - dt, self._clock))
        seg = self._current
        if seg is not None:
            self._t += dt
            s = min(1.0, self._t / seg.duration)
            if seg.start is not None and seg.end is not None:
                self.coords = seg.start + min_jerk(s) * (seg.end - seg.start)
            if seg.fingers == "close":
                self._grip(s)
            elif seg.fingers == "paddle":
                self._finger_cmd = self._grip_from * (1.0 - s)
            elif seg.fingers == "open":
                self._lock = None
                self.holding = False
                self._finger_cmd = self._finger_cmd + (self.timing.open_width - self._finger_cmd) * min(
                    1.0, s * 2
                )
            if self._t >= seg.duration:
                self._current = None
                label, t0, _ = self.log[-1]
                self.log[-1] = (label, t0, self._clock)
        self.body.set_arm_target(self.arm, self.to_joints(self.coords))
        self.body.set_fingers(self.arm, self._finger_cmd)

    def _grip(self, s: float) -> None:
        tm = self.timing
        if self._lock is None:
            touch = self.body.finger_touch(self.arm).sum(axis=1)  # T_i, eq. (12)
            if np.all(touch > tm.touch_threshold):  # grasp reflex: both fingers feel the object
                self._lock = float(np.mean(self.body.finger_opening(self.arm))) - tm.squeeze
                self.holding = True
            else:
                self._finger_cmd = self._grip_from * (1.0 - s)
                self.holding = False
        if self._lock is not None:
            self._finger_cmd = self._lock

    def set_holding(self, holding: bool, opening: float | None = None) -> None:
        """Declare the hand's initial state (e.g. an object put in the hand before a place)."""
        self.holding = bool(holding)
        if holding and opening is not None:
            self._lock = float(opening) - self.timing.squeeze
            self._finger_cmd = self._lock
        elif not holding:
            self._lock = None
            self._finger_cmd = self.timing.open_width
