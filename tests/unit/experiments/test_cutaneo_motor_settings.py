"""Cutaneo-motor settings: bounds, checks across keys, the estimate, and step failures named."""

from __future__ import annotations

import math

import pytest

from bodyschema.errors import ConfigError, InputError, ProtocolError
from bodyschema.experiments.cutaneo_motor.budget import estimate
from bodyschema.experiments.cutaneo_motor.config import CutaneoMotorConfig
from bodyschema.experiments.cutaneo_motor.failures import step_failures


def _cfg(**sections: dict) -> CutaneoMotorConfig:
    return CutaneoMotorConfig.model_validate(sections)


@pytest.mark.parametrize(
    "sections",
    [
        {"movement": {"angle_min_deg": 3.0, "angle_max_deg": 2.0}},
        {"movement": {"z_min_mm": 0.4, "z_max_mm": 0.3}},
        {"movement": {"force_low_n": 5.0}},
        {"curvature": {"r_min_mm": 20.0, "r_max_mm": 21.0}},
        {"servo": {"start_force_min_n": 19.0, "start_force_max_n": 18.0}},
        {"finger": {"force_limit_n": 10.0}},
        {"finger": {"pad": {"solimp": [0.96, 0.95, 0.005, 0.5, 1.0]}}},
    ],
)
def test_related_settings_are_checked_together(sections: dict) -> None:
    with pytest.raises(ValueError):
        _cfg(**sections)


@pytest.mark.parametrize(
    "sections",
    [
        {"training": {"iterations": 10**12}},
        {"maps": {"n_units": 10**12}},
        {"finger": {"settle_s": math.inf}},
        {"robustness": {"noise_levels": [1e12]}},
        {"robustness": {"noise_levels": [0.01] * 21}},
        {"classifier": {"hidden": []}},
        {"damage": {"remount_deg": 1e9}},
    ],
)
def test_absurd_values_are_refused(sections: dict) -> None:
    with pytest.raises(ValueError):
        _cfg(**sections)


def test_estimate_grows_with_the_work_and_bounds_the_measured_runs() -> None:
    base = estimate(CutaneoMotorConfig())
    longer = estimate(_cfg(training={"iterations": 40000}))
    assert longer.robot_time_s > base.robot_time_s + 36000 * 0.08
    assert longer.memory_bytes > base.memory_bytes
    # measured: the paper preset (step 7 on, the arm's 1 s transfer and 1 s hold at every press) took
    # 14587 s of robot time on seed 0; an upper estimate, within 2x
    assert 14587 <= base.robot_time_s <= 2 * 14587
    assert "training.iterations" in base.drivers


def test_a_step_failing_on_a_setting_names_the_step_and_its_settings() -> None:
    with pytest.raises(ProtocolError) as err:
        with step_failures("calibration"):
            raise InputError("no press had contact (all overlap volumes are zero)")
    line = str(err.value)
    assert line.startswith("calibration: no press had contact")
    assert "finger.pad.modulus" in line and "\n" not in line


def test_a_config_error_inside_a_step_stays_a_config_error() -> None:
    with pytest.raises(ConfigError):
        with step_failures("re-adaptation"):
            raise ConfigError("gain_drift=-2: expected a drift above -1 (-100 %)")
