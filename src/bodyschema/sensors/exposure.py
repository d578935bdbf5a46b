"""The camera's shutter: which simulator states one exposed frame integrates (motion blur).

A CCD frame is not an instant: the sensor collects light for the exposure time before the frame is
read out, so whatever moves during it is smeared along its path.  :class:`Shutter` keeps the
states (joint positions, mocap positions) of the physics steps of the last ``exposure_s`` and, when
a frame is taken, picks the sub-frame states to render and average
(:meth:`~bodyschema.sensors.camera.Camera.exposed_frame`): the midpoints of ``n`` equal slices of
the exposure, each the nearest recorded physics step.

``n`` follows the motion: consecutive sub-frames lie at most :data:`SUBFRAME_PX` of marker motion
apart, and a still scene is one render (the blur of a still scene is the scene).  The motion is
bounded from the joints' travel over the exposure times each joint's lever arm (the longest
distance from the joint's axis to a marker), plus the largest mocap displacement:
``n = clip(ceil(motion_px / SUBFRAME_PX), 1, max_subframes)``.

Cost: one render per sub-frame (about 3.5 ms each for the planar arm's lit scene at 320x240); the
states cost a copy of ``qpos`` and ``mocap_pos`` for each of the last ``exposure_s / timestep``
physics steps of a control period.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence

import numpy as np

__all__ = ["Shutter", "SUBFRAME_PX"]

SUBFRAME_PX = 2.0
"""Largest marker motion between consecutive sub-frames, px: the centroid of the averaged copies is
the centroid of the continuous smear (both the mean position), and 2 px steps are below what the
1-2 px edge softening of the lens's resampling and the sensor noise leave visible."""


class Shutter:
    """Records the last ``exposure_s`` of simulator states and picks those one frame integrates.

    Args:
        exposure_s: Exposure time, s (0: instantaneous frames, :meth:`states` always empty).
        timestep: Physics time step, s.
        max_subframes: Most sub-frames averaged into one frame.
        metres_per_px: Size of one pixel on the marker plane, m.
        joints: ``qpos`` indices of the joints that move markers.
        levers_m: Each joint's lever arm, m (the farthest marker from its axis), same length as ``joints``.
    """

    def __init__(
        self,
        exposure_s: float,
        timestep: float,
        max_subframes: int,
        metres_per_px: float,
        joints: Sequence[int],
        levers_m: Sequence[float],
    ) -> None:
        self.exposure_s = float(exposure_s)
        self.max_subframes = int(max_subframes)
        self.metres_per_px = float(metres_per_px)
        self._joints = np.asarray(joints, dtype=int)
        self._levers = np.asarray(levers_m, dtype=float)
        self.keep_steps = math.ceil(self.exposure_s / timestep - 1e-9) if self.exposure_s > 0 else 0
        """Physics steps at the end of each control period whose states are kept."""
        self._states: deque[tuple[float, np.ndarray, np.ndarray]] = deque(maxlen=max(1, self.keep_steps))
        self.subframes: list[int] = []
        """Sub-frames of every exposed frame taken (diagnostics)."""

    def clear(self) -> None:
        """Forget the recorded states (after a reset or a jump of the scene)."""
        self._states.clear()

    def note(self, time_s: float, qpos: np.ndarray, mocap_pos: np.ndarray) -> None:
        """Record the state after one physics step (copies are kept)."""
        if self.keep_steps:
            self._states.append((float(time_s), qpos.copy(), mocap_pos.copy()))

    def motion_px(self) -> float:
        """Bound on the marker motion over the recorded exposure, px."""
        if len(self._states) < 2:
            return 0.0
        (_, q0, m0), (_, q1, m1) = self._states[0], self._states[-1]
        joint = float(np.abs(q1[self._joints] - q0[self._joints]) @ self._levers)
        mocap = float(np.max(np.linalg.norm(m1 - m0, axis=1))) if len(m0) else 0.0
        return (joint + mocap) / self.metres_per_px

    def states(self, now_s: float) -> list[tuple[np.ndarray, np.ndarray]]:
        """The sub-frame states of a frame taken at ``now_s``, oldest first; empty when one render of
        the current state is the frame (no exposure, no motion, or no recorded steps)."""
        if not self.keep_steps or len(self._states) < 2:
            return []
        n = min(self.max_subframes, len(self._states), math.ceil(self.motion_px() / SUBFRAME_PX))
        if n <= 1:
            self.subframes.append(1)
            return []
        times = np.array([s[0] for s in self._states])
        picks = now_s - self.exposure_s * (np.arange(n)[::-1] + 0.5) / n
        idx = np.abs(times[None, :] - picks[:, None]).argmin(axis=1)
        self.subframes.append(n)
        return [(self._states[i][1], self._states[i][2]) for i in idx]
