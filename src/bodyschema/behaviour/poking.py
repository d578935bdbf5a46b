"""The experimenter's decoy touch: pushing the target into the held stick's shaft while the arm is still.

The tool-use paper's claim is that timing decides what joins the body schema.  A touch that no
tracked point caused is the cleanest decoy: the arm holds still with the stick, the experimenter
pushes the target across the stick's shaft (away from its tip), the palm switches close, but
neither the hand nor the tip approached anything.  The robot must not attribute that touch to the
stick's tip.

:func:`poke_path` is the push's geometry (where along the shaft, from which side, how deep) and
:func:`push_target` performs it while the arm holds its posture.  The stick's pose comes from the
experimenter (who sees the scene), not from the robot's senses.

Example:
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> path = poke_path(np.array([0.0, 0.3]), np.array([0.0, 0.18]), rng, PokeConfig(),
    ...                  stick_length=0.12, contact_m=0.022, control_dt=0.05)
    >>> path.shape
    (30, 2)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from bodyschema.behaviour.recording import StepCallback, run_commands
from bodyschema.config import Config, param
from bodyschema.perception.markers import MarkerTracker

__all__ = ["PokeConfig", "poke_path", "push_target"]


class PokeConfig(Config):
    """Geometry and timing of one decoy push (the paper has no decoys; all choices are ours)."""

    tip_gap_m: float = param(
        0.04,
        unit="m",
        doc="a poke lands at least this far from the stick tip (nearer, it is a tip touch)"
        "; at most tool.length's largest value",
        gt=0,
        le=0.4,
    )
    shaft_fraction: float = param(
        0.8,
        unit="",
        doc="a poke lands at most this fraction of the stick's length back from the tip (short of the palm)",
        gt=0,
        le=1,
    )
    start_m: float = param(
        0.05, unit="m", doc="gap between target and stick when a poke starts; at most 0.5 m", gt=0, le=0.5
    )
    depth_m: float = param(
        0.01, unit="m", doc="how far a poke pushes past the stick's surface; at most 0.1 m", gt=0, le=0.1
    )
    duration_s: float = param(
        1.5, unit="s", doc="duration of the push; 0.05-30 s of robot time", ge=0.05, le=30
    )
    settle_s: float = param(
        0.5,
        unit="s",
        doc="the arm keeps still this long beyond the visual delay after the push"
        "; at most 30 s of robot time",
        ge=0,
        le=30,
    )


def poke_path(
    stick_tip: np.ndarray,
    hand: np.ndarray,
    rng: np.random.Generator,
    config: PokeConfig,
    *,
    stick_length: float,
    contact_m: float,
    control_dt: float,
) -> np.ndarray:
    """Target centres of one push across the stick's shaft, one per control period.

    The push lands ``U(tip_gap_m, max(tip_gap_m, shaft_fraction * stick_length))`` back from the
    tip along the stick, comes from a random side (left or right of the stick) and moves the target
    centre along the stick's normal from ``contact_m + start_m`` to ``contact_m - depth_m``.

    Args:
        stick_tip: Position of the stick's tip, shape (2,), m.
        hand: Position of the hand point (the stick's other end), shape (2,), m.
        rng: Draws where the push lands and its side (in that order).
        config: The push's geometry and duration.
        stick_length: Stick length beyond the hand point, m.
        contact_m: Distance of the target's centre from the stick's axis at contact (target
            radius + stick radius), m.
        control_dt: Control period, s.

    Returns:
        The target centres, shape (round(duration_s / control_dt), 2), m.
    """
    axis = stick_tip - hand
    back = rng.uniform(config.tip_gap_m, max(config.tip_gap_m, config.shaft_fraction * stick_length))
    on_stick = stick_tip - back * axis / np.linalg.norm(axis)
    normal = np.array([-axis[1], axis[0]]) / np.linalg.norm(axis) * rng.choice([-1.0, 1.0])
    gaps = np.linspace(
        contact_m + config.start_m, contact_m - config.depth_m, int(round(config.duration_s / control_dt))
    )
    return on_stick[None, :] + normal[None, :] * gaps[:, None]


def push_target(
    arm: Any,
    path: np.ndarray,
    *,
    tracker: MarkerTracker | None,
    control_dt: float,
    hold_after_s: float,
    on_step: StepCallback | None = None,
    frame_sink: Callable[[np.ndarray], None] | None = None,
) -> dict[str, Any]:
    """Push the target along ``path`` while the arm holds its posture, and record the senses.

    The target is put at ``path[0]`` and moved to the next point after each control period; the
    arm keeps its current command for the push and ``hold_after_s`` beyond it.

    Args:
        arm: The embodiment (``set_target``, ``joint_angles`` and what recording needs).
        path: Target centres, shape (T, 2), m (:func:`poke_path`).
        tracker: Marker tracker (vision recorded when given).
        control_dt: Control period, s.
        hold_after_s: Time the arm keeps still after the push, s.
        on_step: Per-step callback (e.g. a :class:`~bodyschema.behaviour.hit_judge.HitJudge`).
        frame_sink: Receives every rendered frame.

    Returns:
        The record of :func:`~bodyschema.behaviour.recording.run_commands`.
    """
    hold = [arm.joint_angles()] * (len(path) + int(round(hold_after_s / control_dt)))

    def _push(k: int, sample: dict[str, Any], frame: np.ndarray | None) -> bool:
        arm.set_target(path[min(k + 1, len(path) - 1)])
        return bool(on_step(k, sample, frame)) if on_step is not None else False

    arm.set_target(path[0])
    return run_commands(
        arm, hold, tracker=tracker, control_dt=control_dt, on_step=_push, frame_sink=frame_sink
    )
