"""The robot as the tool-use protocol drives it: the body (through the grading witness), its tracker
and the experiment's settings, with the few moves several steps share (placing the arm, looking,
swinging the stick across the target)."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from bodyschema.behaviour import babbling
from bodyschema.behaviour.hit_judge import HitJudge
from bodyschema.behaviour.recording import move_joints
from bodyschema.behaviour.workspace import Zones
from bodyschema.config import apply_overrides
from bodyschema.experiments.tool_use.config import ToolUseConfig
from bodyschema.experiments.tool_use.grading import Truth, Witness
from bodyschema.perception.approach import distance_and_direction
from bodyschema.perception.markers import MarkerTracker
from bodyschema.sensors.delay import TouchDelay

__all__ = ["Rig", "timed", "arm_config", "turned_limits"]


def turned_limits(limits: np.ndarray, turn: float) -> np.ndarray:
    """Joint limits of the line to the tool's end: the elbow's turned by ``turn`` rad."""
    return np.asarray(limits, dtype=float) + np.array([[0.0, 0.0], [turn, turn]])


def arm_config(cfg: ToolUseConfig) -> Any:
    """The body's settings with the tool of ``cfg.tool`` in the hand."""
    t = cfg.tool
    return apply_overrides(
        cfg.arm,
        {
            "stick_length": t.length,
            "tool_shape": t.shape,
            "tool_bend_deg": t.bend_deg,
            "rake_width": t.rake_width,
        },
    )


@contextlib.contextmanager
def timed(timings: dict[str, float], name: str) -> Iterator[None]:
    """Record the wall time of the block under ``name`` (s)."""
    t0 = time.perf_counter()
    yield
    timings[name] = time.perf_counter() - t0


@dataclass
class Rig:
    """The robot as every step drives it.

    Attributes:
        arm: The body, seen through the :class:`~.Witness` (behaviours command it as the body).
        tracker: The calibrated marker tracker.
        cfg: The experiment's configuration.
        zones: Radial zones of the hand's and the stick's reach (the experimenter's geometry).
        sink: Receives rendered frames for the video, or ``None``.
    """

    arm: Witness
    tracker: MarkerTracker
    cfg: ToolUseConfig
    zones: Zones
    sink: Callable[[np.ndarray], None] | None = None

    @property
    def dt(self) -> float:
        """Control period, s."""
        return self.cfg.timing.control_period_s

    @property
    def limits(self) -> np.ndarray:
        """Joint limits, shape (2, 2), rad."""
        return np.asarray(self.arm.joint_limits)

    def place(self, theta: np.ndarray) -> None:
        """Move the joints to ``theta`` without vision (between trials)."""
        move_joints(self.arm, theta, control_dt=self.dt, duration_s=self.cfg.protocol.move_s)

    def grade(self, rec: dict[str, Any]) -> Truth:
        """The simulator's truth of a record just made (its vision errors are kept for the metrics)."""
        return self.arm.grade(rec)

    def tip_bar(self) -> Callable[[np.ndarray], np.ndarray] | None:
        """How the robot reads its tool's end from a frame when the end is a bar, else ``None``.

        The rake's head touches with its whole crossbar, and its tip marker is painted along the
        crossbar (``embodiments.planar_arm_mjcf``): a judge of its hits takes the seen bar's point
        nearest the target (:class:`~bodyschema.behaviour.hit_judge.HitJudge`, ``tip_bar``).  The
        straight and bent sticks' markers are discs on their working end, judged by the centre.
        """
        if self.cfg.tool.shape != "rake":
            return None
        frames = getattr(self.tracker, "tracker", self.tracker)  # the frame-by-frame finder under a track
        return lambda frame: frames.bar(frame, "stick_tip")

    def see(self) -> dict[str, np.ndarray]:
        """The marker positions in the current camera frame, ``{name: (2,)}`` m."""
        return self.tracker.positions(self.arm.camera_frame())

    def streams(self, rec: dict[str, Any], point: str) -> tuple[np.ndarray, ...]:
        """The memory's streams of a record for one seen point: ``t``, ``d``, ``phi``, ``touch``."""
        d, phi = distance_and_direction(rec["vision"][point], rec["vision"]["target"])
        return rec["t"], d, phi, rec["switches"].astype(float)

    def swing(
        self,
        target: np.ndarray,
        centre: np.ndarray,
        delay_s: float,
        rng: np.random.Generator,
        judge: HitJudge,
        max_s: float,
        crossed: bool = False,
    ) -> tuple[dict[str, Any], float, int]:
        """Put the arm at the swing centre and the target in its path, then swing with touch ``delay_s`` late.

        Args:
            target: Where the experimenter puts the target, shape (2,), m.
            centre: The swing's centre posture, shape (2,), rad.
            delay_s: Delay of touch behind vision, s (:class:`~bodyschema.sensors.delay.TouchDelay`).
            rng: Draws the swings.
            judge: Judges each hit as it comes, and says when to stop.
            max_s: Longest swing, s of robot time.
            crossed: Cross the switch wires (:class:`~bodyschema.sensors.delay.TouchDelay`).

        Returns:
            The swing's record, the robot time it started, and the delay in control periods.
        """
        self.arm.hide_target()
        self.place(centre)
        self.arm.set_target(target)
        start_s = float(self.arm.time)
        body = TouchDelay(self.arm, delay_s, self.dt, crossed=crossed)
        rec = babbling.swing_until_hits(
            body,
            self.tracker,
            rng,
            self.cfg.swing,
            control_dt=self.dt,
            max_time_s=max_s,
            theta_center=centre,
            n_hits=None,
            on_step=judge,
        )
        return rec, start_s, body.delay_steps
