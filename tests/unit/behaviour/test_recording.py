"""Tests of the record loop, the minimum-jerk joint move between trials and joining records."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.profiles import min_jerk
from bodyschema.behaviour.recording import concat_records, move_joints, run_commands
from bodyschema.errors import SensorError


class _Arm:
    """Follows its command exactly; time advances by each move's duration."""

    def __init__(self) -> None:
        self.q, self.time = np.zeros(2), 0.0

    def move(self, cmd, duration_s):
        self.q, self.time = np.asarray(cmd, float), self.time + duration_s

    def joint_angles(self):
        return self.q.copy()

    measured_joint_angles = joint_angles

    def palm_switches(self):
        return np.array([self.q[0] > 0.5, False])

    def switch_forces(self):
        return np.zeros(2)


def test_move_joints_follows_the_minimum_jerk_profile():
    """A 1 s move at 50 ms is 20 commands along a + s(tau) (b - a), ending exactly at b."""
    arm = _Arm()
    rec = move_joints(arm, np.array([1.0, -0.5]), control_dt=0.05, duration_s=1.0)
    tau = np.arange(1, 21) / 20
    assert np.allclose(rec["theta_cmd"], min_jerk(tau)[:, None] * [1.0, -0.5])
    assert np.array_equal(rec["theta_cmd"][-1], [1.0, -0.5])
    assert np.isnan(rec["vision"]["hand"]).all()  # no tracker, no vision


def test_records_join_step_by_step_and_a_callback_stops():
    """Two records concatenate per step (vision too); on_step returning True stops the loop."""
    arm = _Arm()
    a = run_commands(arm, [np.full(2, 0.1 * k) for k in range(3)], control_dt=0.05)
    b = run_commands(
        arm,
        [np.full(2, 0.1 * k) for k in range(3, 10)],
        control_dt=0.05,
        on_step=lambda k, s, f: s["switches"].any(),
    )
    assert len(b["t"]) == 4  # 0.3 ... 0.6 rad: stopped at the first closed switch
    ab = concat_records(a, b | {"touch_index": 0})
    assert len(ab["t"]) == 7 and np.all(np.diff(ab["t"]) > 0)
    assert ab["vision"]["target"].shape == (7, 2) and "touch_index" not in ab


def test_non_finite_command_reading_is_a_sensor_error():
    """A NaN in the efference copy stops the record with a SensorError naming the sensor."""
    arm = _Arm()
    with pytest.raises(SensorError, match="theta_cmd"):
        run_commands(arm, [np.array([np.nan, 0.0])], control_dt=0.05)
