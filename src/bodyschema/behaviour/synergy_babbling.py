"""Motor babbling of the humanoid's arm for body discovery (section III-C, Fig. 9).

The robot moves its arm to random postures in synergy coordinates (yaw, reach, height in the
shoulder frame) and pauses after each move, so that the arm is seen both moving and still.  Moves
alternate between three regions: even moves go down to grasp height on the table (where targets
lie: these postures later decode target states), moves ``4k + 1`` go anywhere over the table
raised, the others stay round the rest posture (where held objects are carried).  Each move takes
``move_time`` x U(0.8, 1.2) along a minimum-jerk profile and is followed by ``pause_time``.

In each pause the fingers close and open once, :data:`WIGGLE_DELAY` after the arm stops: the
frames before and after the fingers close show where the hand is (what moved when only the fingers
moved), and the arm's correlation map is paused meanwhile (the fingers' motion is not the arm's).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from bodyschema.behaviour.profiles import min_jerk

__all__ = [
    "SynergyBabbling",
    "CompanionBabbling",
    "BabblingMove",
    "YAW_RANGE",
    "REACH_RANGE",
    "WIGGLE_DELAY",
    "WIGGLE_HOLD",
    "WIGGLE_QUIET",
]

YAW_RANGE = (-1.0, 0.15)  # yaw of the postures on the table [rad] (the arm's side of the view)
REACH_RANGE = (0.13, 0.35)  # horizontal reach of the postures on the table [m]
WIGGLE_DELAY = 0.3  # the fingers close this long after the arm stops [s]
WIGGLE_HOLD = 0.15  # and open again this long after they were closed [s]
WIGGLE_QUIET = 0.5  # the arm's correlation map pauses this long after the fingers start [s]


@dataclass
class BabblingMove:
    """One random move and the pause after it.

    Attributes:
        start: Synergy coordinates at the start (3,).
        goal: Synergy coordinates at the end (3,).
        move_time: Duration of the move [s].
        total: Move plus pause [s].
        open_width: Finger opening after the wiggle [m].
        frames: The frames taken when the fingers closed and when they opened (0-2 of them).
    """

    start: np.ndarray
    goal: np.ndarray
    move_time: float
    total: float
    open_width: float
    frames: list[np.ndarray] = field(default_factory=list)

    @property
    def wiggle_time(self) -> float:
        """When the fingers close, from the start of the move [s]."""
        return self.move_time + WIGGLE_DELAY

    def coords(self, t: float) -> np.ndarray:
        """Synergy coordinates (3,) at ``t`` [s] into the move (minimum jerk, then still)."""
        s = min(1.0, t / self.move_time)
        return self.start + min_jerk(s) * (self.goal - self.start)

    def fingers(self, t: float, frame: np.ndarray) -> float | None:
        """The finger command at a frame taken ``t`` [s] into the move, or None to leave them.

        The first frame at or after :attr:`wiggle_time` is kept and the fingers close (0 m); the
        first frame :data:`WIGGLE_HOLD` later is kept and they open again.
        """
        tw = self.wiggle_time
        if t >= tw and len(self.frames) == 0:
            self.frames.append(frame)
            return 0.0
        if len(self.frames) == 1 and t >= tw + WIGGLE_HOLD:
            self.frames.append(frame)
            return self.open_width
        return None

    def arm_only(self, t: float) -> bool:
        """Whether only the arm's joints move the body at ``t`` (not during the finger wiggle)."""
        tw = self.wiggle_time
        return not tw - 0.01 <= t <= tw + WIGGLE_QUIET

    def wiggle_frames(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The frames before and after the fingers closed, or None if the pause was too short."""
        return (self.frames[0], self.frames[1]) if len(self.frames) == 2 else None


class CompanionBabbling:
    """The other arm's babbling, in step with the first arm's moves.

    It heads for a random posture round its own rest posture while the first arm moves (the same
    minimum-jerk profile over the same move time) and rests in the first arm's pauses, so the
    correlation map sees it move when the joints move, and the first arm's finger wiggle stays the
    only motion of a pause.

    Args:
        rng: Generator of its goals.
        home: Synergy coordinates of its rest posture (3,).
        spread: Largest offset of a goal from ``home`` in (yaw [rad], reach [m], height [m]).
    """

    def __init__(
        self,
        rng: np.random.Generator,
        home: np.ndarray,
        spread: tuple[float, float, float] = (0.3, 0.06, 0.05),
    ) -> None:
        self.rng = rng
        self.home = np.asarray(home, float).copy()
        self.spread = np.asarray(spread, float)
        self.start = self.home.copy()
        self.goal = self.home.copy()

    def next_move(self) -> None:
        """Start a new move from where the last one ended."""
        self.start = self.goal.copy()
        self.goal = self.home + self.rng.uniform(-1.0, 1.0, size=3) * self.spread

    def coords(self, move: BabblingMove, t: float) -> np.ndarray:
        """Its synergy coordinates (3,) at ``t`` [s] into the first arm's ``move``."""
        s = min(1.0, t / move.move_time)
        return self.start + min_jerk(s) * (self.goal - self.start)


class SynergyBabbling:
    """Draws the random moves of the arm's babbling.

    Args:
        rng: Generator of the goals and durations.
        home: Synergy coordinates of the rest posture (3,).
        grasp_height: Height of the postures on the table [m].
        open_width: Open finger position [m].
        move_time: Nominal duration of a move [s].
        pause_time: Pause after each move [s].
    """

    def __init__(
        self,
        rng: np.random.Generator,
        home: np.ndarray,
        grasp_height: float,
        open_width: float,
        move_time: float,
        pause_time: float,
    ) -> None:
        self.rng = rng
        self.home = np.asarray(home, float).copy()
        self.grasp_height = float(grasp_height)
        self.open_width = float(open_width)
        self.move_time = float(move_time)
        self.pause_time = float(pause_time)

    def next_move(self, index: int, current: np.ndarray) -> BabblingMove:
        """Move number ``index`` from the synergy coordinates ``current`` (3,)."""
        rng = self.rng
        if index % 2 == 0:  # on the table, where targets lie
            goal = np.array([rng.uniform(*YAW_RANGE), rng.uniform(*REACH_RANGE), self.grasp_height])
        elif index % 4 == 1:  # raised, anywhere over the table
            goal = np.array(
                [rng.uniform(YAW_RANGE[0], 1.0), rng.uniform(0.18, 0.33), rng.uniform(0.09, 0.16)]
            )
        else:  # raised, round the rest posture (where held objects are carried)
            goal = self.home + np.array(
                [rng.uniform(-0.25, 0.25), rng.uniform(-0.05, 0.05), rng.uniform(-0.03, 0.04)]
            )
        t_move = self.move_time * float(rng.uniform(0.8, 1.2))
        total = t_move + self.pause_time
        return BabblingMove(np.asarray(current, float).copy(), goal, t_move, total, self.open_width)
