"""Execute a joint-command stream on the planar arm and record what the robot senses.

Every behaviour of the tool-use robot (reaching, joint babbling, stick swinging) ends in the same
loop: send the next commanded joint angles (``arm.move(command, control_dt)``), advance one control
period (50 ms: the paper's camera rate of 20 Hz, Table 1's dt = 0.05 s), read the switches, grab a
frame and find the markers. The record holds only what the robot's own sensors report (the
simulator's ground truth is noted by the experiment's grading, never here), per control step:

===================  ===========  ====  ==============================================
key                  shape        unit  meaning
===================  ===========  ====  ==============================================
``t``                (T,)         s     robot time at the end of the step
``theta_cmd``        (T, 2)       rad   commanded joint angles (efference copy)
``theta_meas``       (T, 2)       rad   measured joint angles (diagnostics)
``switches``         (T, 2) bool  -     palm switches A, B
``switch_forces``    (T, 2)       N     peak pad forces in the step
``vision/<name>``    (T, 2)       m     marker positions from the camera (NaN if unseen)
===================  ===========  ====  ==============================================

:func:`move_joints` is the plain minimum-jerk joint move between trials (no vision), and
:func:`concat_records` joins two consecutive records.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from bodyschema.behaviour.profiles import interpolate
from bodyschema.perception.markers import MarkerTracker
from bodyschema.sensors import check_finite

__all__ = ["run_commands", "move_joints", "concat_records", "StepCallback"]

StepCallback = Callable[[int, dict[str, Any], np.ndarray | None], bool | None]
"""``f(step, sample, frame) -> stop?``: called after every control step; return True to stop."""

_NAMES = ("hand", "stick_tip", "target")


def run_commands(
    arm: Any,
    commands: Iterable[np.ndarray],
    *,
    tracker: MarkerTracker | None = None,
    control_dt: float,
    on_step: StepCallback | None = None,
    frame_sink: Callable[[np.ndarray], None] | None = None,
    vision_every: int = 1,
) -> dict[str, Any]:
    """Send ``commands`` one per control period and record the readings.

    Args:
        arm: A :class:`~bodyschema.embodiments.planar_arm.PlanarArm` (duck-typed: ``move``,
            ``camera_frame`` and the readings of the record).
        commands: Joint-angle commands, each shape (2,), rad.
        tracker: Marker tracker; with it a frame is rendered every step and ``vision/*`` filled
            (NaN otherwise).
        control_dt: Control period, s.
        on_step: Called after each step with ``(step, sample, frame)``; returning True stops.
        frame_sink: Receives every rendered frame (e.g. a video writer).
        vision_every: Render and track only every ``vision_every``-th step (the others get NaN
            vision): rendering is most of the cost, and e.g. Jacobian learning samples every 500 ms.

    Returns:
        The record described in the module docstring (numpy arrays; ``vision`` is a dict of
        (T, 2) arrays).
    """
    rows: dict[str, list[Any]] = {
        k: [] for k in ("t", "theta_cmd", "theta_meas", "switches", "switch_forces")
    }
    vis: dict[str, list[np.ndarray]] = {n: [] for n in _NAMES}
    for k, cmd in enumerate(commands):
        arm.move(np.asarray(cmd, dtype=float), control_dt)
        frame = None
        look = (k + 1) % max(1, int(vision_every)) == 0
        if look and (tracker is not None or frame_sink is not None):
            frame = arm.camera_frame()
            if frame_sink is not None:
                frame_sink(frame)
        if tracker is not None and frame is not None:
            seen = tracker.positions(frame)
            for n in _NAMES:
                vis[n].append(seen.get(n, np.full(2, np.nan)))
        else:
            for n in _NAMES:
                vis[n].append(np.full(2, np.nan))
        sample = {
            "t": arm.time,
            "theta_cmd": arm.joint_angles(),
            "theta_meas": arm.measured_joint_angles(),
            "switches": arm.palm_switches(),
            "switch_forces": arm.switch_forces(),
        }
        check_finite("theta_cmd", k, sample["theta_cmd"])
        for key, val in sample.items():
            rows[key].append(val)
        sample["vision"] = {n: vis[n][-1] for n in _NAMES}
        if on_step is not None and on_step(k, sample, frame):
            break
    out: dict[str, Any] = {
        "t": np.asarray(rows["t"], dtype=float),
        "theta_cmd": np.asarray(rows["theta_cmd"], dtype=float).reshape(-1, 2),
        "theta_meas": np.asarray(rows["theta_meas"], dtype=float).reshape(-1, 2),
        "switches": np.asarray(rows["switches"], dtype=bool).reshape(-1, 2),
        "switch_forces": np.asarray(rows["switch_forces"], dtype=float).reshape(-1, 2),
        "vision": {n: np.asarray(v, dtype=float).reshape(-1, 2) for n, v in vis.items()},
    }
    return out


def move_joints(arm: Any, theta: np.ndarray, *, control_dt: float, duration_s: float) -> dict[str, Any]:
    """Move the joints from the current command to ``theta`` by a minimum-jerk profile, without vision.

    Args:
        arm: The embodiment.
        theta: Final joint command, shape (2,), rad.
        control_dt: Control period, s.
        duration_s: Duration of the move, s (at least two control periods).

    Returns:
        The record of :func:`run_commands` (vision NaN).
    """
    n = max(2, int(round(duration_s / control_dt)))
    cmds = interpolate(arm.joint_angles(), theta, np.linspace(0, 1, n + 1)[1:])
    return run_commands(arm, cmds, control_dt=control_dt)


def concat_records(a: dict[str, Any], b: dict[str, Any]) -> dict[str, Any]:
    """Two consecutive records as one: their per-step arrays (the nested ``vision`` too) joined.

    Entries of ``a`` that ``b`` lacks, and scalars (``touch_index``), are dropped.
    """
    out: dict[str, Any] = {}
    for key, va in a.items():
        if key not in b:
            continue
        vb = b[key]
        if isinstance(va, dict):
            out[key] = concat_records(va, vb)
        elif isinstance(va, np.ndarray) and va.ndim >= 1:
            out[key] = np.concatenate([va, vb])
    return out
