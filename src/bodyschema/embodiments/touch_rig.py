"""The fingertip with a tactile array mounted on its pad, sensed together (paper 001, Figs. 7-9).

A :class:`TouchRig` is a body with an attached sensor: the
:class:`~bodyschema.embodiments.fingertip.Fingertip` and a
:class:`~bodyschema.sensors.tactile_array.TactileArray` on its pad grid (any array on any fingertip
with a pad grid).  It reads one 50 Hz frame of the array with the wrist force/torque sensor beside it,
holding the pose for the frame period, and keeps the robot time across resets.  It returns raw
readings; features of the frames (eq. 1) are perception's
(:class:`~bodyschema.perception.tactile_features.ArrayFeatures`).

Readings (:class:`TouchReading`)::

    field     shape     meaning
    pattern   (16, 16)  the array's frame, full-scale units (the mean of ``frames`` frames)
    force_ft  ()        wrist F/T sensor's normal force, N (its reading: noise, resolution, drift)
    force_ef  ()        the array's elastic-foundation pressure integral, N
    encoders  (6,)      wrist joint positions, m and rad

Commands: :meth:`TouchRig.start` (reset at a cone height and press to a force), :meth:`TouchRig.sense`
(hold still), :meth:`TouchRig.micro_move` (a feature-enhancement micro-movement along alpha, theta
and z), each followed by a reading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bodyschema.config import Config, param
from bodyschema.embodiments.fingertip import Fingertip
from bodyschema.errors import InputError
from bodyschema.sensors.ft_sensor import ForceTorqueConfig, ForceTorqueSensor
from bodyschema.sensors.tactile_array import FRAME_RATE_HZ, TactileArray

__all__ = ["TouchReading", "TouchRig", "PoseErrorConfig", "MICRO_MOVEMENT_JOINTS"]

# the wrist joints a micro-movement (d_alpha, d_theta, d_z) moves, in that order (pose indices)
MICRO_MOVEMENT_JOINTS: tuple[int, int, int] = (5, 4, 2)
# the wrist sensor of a rig built without one: the physics' force, unchanged
_PERFECT_FT = ForceTorqueConfig(noise_std_n=0.0, resolution_n=0.0, bias_drift_n_per_sqrt_s=0.0)


class PoseErrorConfig(Config):
    """The arm that places the finger: its repeatability (a fresh pose error at every press), its
    travel between presses and its hold before a fresh press is read."""

    repeatability_mm: float = param(
        0.1,
        unit="mm",
        ge=0,
        le=2.0,
        doc="position repeatability (3 s.d., per axis) of each press's pose; the paper's arm is a PUMA, "
        "whose data sheet gives +-0.1 mm; at most 2 mm, beyond which a press misses its cone height",
    )
    repeatability_deg: float = param(
        0.05,
        unit="deg",
        ge=0,
        le=2.0,
        doc="orientation repeatability (3 s.d.) of theta and alpha at each press: 0.1 mm over the "
        "wrist's ~100 mm lever is about 0.05 deg; at most 2 deg",
    )
    transfer_s: float = param(
        1.0,
        unit="s",
        ge=0,
        le=10.0,
        doc="time from lifting the finger off one press to the start of the next (lift clear, travel "
        "to the next cone height, approach), during which the pad bears no load and the polymer "
        "relaxes; paper silent: 1 s, a PUMA moving a few cm at a safe speed near the cones; 0 = the "
        "next press follows at once",
    )
    dwell_s: float = param(
        1.0,
        unit="s",
        ge=0,
        le=10.0,
        doc="time the arm holds a fresh press still before the first reading, so that the polymer's "
        "creep after the rising load has settled (to e^-1 of its lag at the 1 s creep time "
        "constant); paper silent; 0 = read at once",
    )


@dataclass
class TouchReading:
    """One sensed frame with the force readings beside it (see the module docstring)."""

    pattern: np.ndarray
    force_ft: float
    force_ef: float
    encoders: np.ndarray


class TouchRig:
    """The fingertip and the tactile array on its pad.

    Args:
        finger: The body.
        array: The array, on ``finger``'s pad grid (it is attached to the finger).
        ft: The wrist force/torque sensor the rig reads and presses by (attached to the finger);
            ``None``: a perfect one (the physics' force).
        pose_error: The arm's repeatability at each press; ``None``: exact placement.
        rng: Generator of the pose errors.

    Attributes:
        max_force: Safety threshold of the wrist F/T sensor, N (``finger.config.force_limit_n``).
        force_log: ``(normal force, force_ef)`` of every frame that pressed more than 0.5 N: the
            physics' force (not the F/T reading) beside the pressure integral, a regression check of
            the pad's elastic-foundation contact loop.
    """

    def __init__(
        self,
        finger: Fingertip,
        array: TactileArray,
        ft: ForceTorqueSensor | None = None,
        pose_error: PoseErrorConfig | None = None,
        rng: np.random.Generator | None = None,
    ) -> None:
        if array.grid_u.shape != finger.grid_u.shape or array.grid_v.shape != finger.grid_v.shape:
            raise InputError(
                f"the array's grid ({len(array.grid_v)} x {len(array.grid_u)}) is not the pad's "
                f"({len(finger.grid_v)} x {len(finger.grid_u)}); build it on finger.grid_u, finger.grid_v"
            )
        self.finger = finger
        self.array = finger.attach(array)
        self.ft = finger.attach(
            ft if ft is not None else ForceTorqueSensor(_PERFECT_FT, np.random.default_rng(0))
        )
        self.max_force = float(finger.config.force_limit_n)
        self.pose_error = pose_error or PoseErrorConfig(repeatability_mm=0.0, repeatability_deg=0.0)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.force_log: list[tuple[float, float]] = []
        self.time_offset = 0.0

    @property
    def robot_time(self) -> float:
        """Robot time used so far (all simulated physics, across resets), s."""
        return self.time_offset + self.finger.time

    def sense(self, frames: int = 1) -> TouchReading:
        """Hold the pose for ``frames`` frame periods; read the mean frame and the wrist force.

        Averaging the frames of a still touch divides the array's noise by sqrt(frames).

        Raises:
            InputError: If ``frames`` < 1.
        """
        if frames < 1:
            raise InputError(f"frames={frames}: a touch is sensed over at least one frame")
        patterns = []
        for _ in range(frames):
            self.finger.move(self.finger.command(), duration_s=1.0 / FRAME_RATE_HZ)
            pen = self.finger.penetration_field()
            patterns.append(self.array.frame(pen, time_s=self.robot_time))
            f_ft = self.force()
            f_ef = self.array.total_force(pen)
            f_true = self.finger.normal_force()
            if f_true > 0.5:  # the contact loop's own check: the physics' force, not the sensor's
                self.force_log.append((f_true, f_ef))
        return TouchReading(np.mean(patterns, axis=0), f_ft, f_ef, self.finger.encoders())

    def start(self, radius: float, theta: float, alpha: float, force: float, frames: int = 1) -> TouchReading:
        """Touch the cone point of local ``radius`` (m) with offsets from the standard pose.

        The finger is lifted off any earlier press and held clear for the arm's ``transfer_s``
        (the array scanning the unloaded pad), pressed, and held still for ``dwell_s`` before the
        reading.

        Args:
            radius: Local cone radius, m.
            theta: Offset of theta from the standard pose, rad.
            alpha: Offset of alpha from the standard pose (the generatrix slope), rad.
            force: Pressing force, N.
            frames: Frames averaged into the returned reading (see :meth:`sense`).

        Raises:
            InputError: For a force outside (0, max_force] or a radius not in the scene.
        """
        if not 0 < force <= self.max_force:
            raise InputError(
                f"pressing force {force} N is outside the sensor's range (0, {self.max_force}] N"
            )
        pose = self.finger.standard_pose(radius)
        pose[4] += theta
        pose[5] += alpha
        pe = self.pose_error
        if pe.repeatability_mm > 0 or pe.repeatability_deg > 0:  # the arm places the finger imprecisely
            pose[:3] += self.rng.normal(0.0, pe.repeatability_mm * 1e-3 / 3.0, size=3)
            pose[4:6] += self.rng.normal(0.0, math.radians(pe.repeatability_deg) / 3.0, size=2)
        if not self.array.rested:  # the load of the last press, borne until the lift
            self.array.scan(self.finger.penetration_field(), self.robot_time)
        self.time_offset += self.finger.time
        self.finger.reset(pose)
        if pe.transfer_s > 0:  # the arm's travel, the pad in the air
            self.finger.move(self.finger.command(), duration_s=pe.transfer_s)
        self.ft.tare(self.robot_time)  # lifted clear of the cone: nothing touches the finger
        self.press(force)
        if pe.dwell_s > 0:  # hold still while the polymer creeps, the scanner running
            self.finger.move(self.finger.command(), duration_s=pe.dwell_s)
            self.array.scan(self.finger.penetration_field(), self.robot_time)
        return self.sense(frames)

    def press(self, force: float) -> float:
        """Lower the wrist until the F/T sensor reads ``force`` (N), within what its noise allows.

        The array is scanned at each force reading, so the polymer's state follows the rising load.

        Returns:
            The last reading, N.
        """
        tol = self.ft.tolerance

        def read() -> float:  # the scanner runs on while the force loop presses
            self.array.scan(self.finger.penetration_field(), self.robot_time)
            return self.force()

        return self.finger.press(force, tol=max(0.05, tol), read_force=read, touch_n=max(0.05, 2 * tol))

    def force(self) -> float:
        """The wrist F/T sensor's reading of the normal force now, N (noise, resolution, drift)."""
        return self.ft.read(self.finger.normal_force(), self.robot_time)

    def micro_move(self, delta: np.ndarray, frames: int = 1) -> TouchReading:
        """Move by ``delta`` = (d_alpha, d_theta, d_z) (rad, rad, m) and sense ``frames`` frames."""
        cmd = self.finger.command()
        for k, joint in enumerate(MICRO_MOVEMENT_JOINTS):
            cmd[joint] += float(delta[k])
        self.finger.move(cmd)
        return self.sense(frames)

    def close(self) -> None:
        """Close the finger (and the array attached to it)."""
        self.finger.close()
