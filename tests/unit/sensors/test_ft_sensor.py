"""The wrist F/T sensor's faults: noise, resolution, bias drift, and taring."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.sensors.ft_sensor import ForceTorqueConfig, ForceTorqueSensor


def _sensor(**kw: float) -> ForceTorqueSensor:
    return ForceTorqueSensor(ForceTorqueConfig(**kw), np.random.default_rng(0))


def test_a_perfect_sensor_reports_the_force() -> None:
    s = _sensor(noise_std_n=0.0, resolution_n=0.0, bias_drift_n_per_sqrt_s=0.0)
    assert s.read(12.345, 1.0) == 12.345
    assert s.tolerance == 0.0


def test_noise_and_resolution() -> None:
    s = _sensor(noise_std_n=0.05, resolution_n=0.1, bias_drift_n_per_sqrt_s=0.0)
    r = np.array([s.read(13.0, 0.0) for _ in range(4000)])
    assert np.allclose(r / 0.1, np.round(r / 0.1))  # on the converter's grid
    assert r.mean() == pytest.approx(13.0, abs=0.01)
    assert 0.05 < r.std() < 0.08  # noise plus the quantisation's 0.029 N
    assert s.tolerance == pytest.approx(0.1)


def test_bias_drifts_as_a_random_walk_and_taring_removes_it() -> None:
    drifts = []
    for seed in range(200):
        s = ForceTorqueSensor(
            ForceTorqueConfig(noise_std_n=0.0, resolution_n=0.0, bias_drift_n_per_sqrt_s=0.01),
            np.random.default_rng(seed),
        )
        drifts.append(s.read(0.0, 100.0))
    assert np.std(drifts) == pytest.approx(0.1, rel=0.2)  # 0.01 N/sqrt(s) over 100 s
    s = _sensor(noise_std_n=0.0, resolution_n=0.0, bias_drift_n_per_sqrt_s=0.01)
    far = s.read(5.0, 400.0)
    s.tare(400.0)
    assert s.read(5.0, 400.0) == pytest.approx(5.0)
    assert far != pytest.approx(5.0, abs=1e-6)
