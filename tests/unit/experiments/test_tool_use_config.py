"""The tool-use settings: related keys checked together, and the cost estimated from the settings."""

from __future__ import annotations

import pytest

from bodyschema.config import apply_overrides
from bodyschema.errors import ConfigError
from bodyschema.experiments.tool_use.config import ToolUseConfig
from bodyschema.experiments.tool_use.estimate import estimate, robot_time_s
from bodyschema.runs import build_config


@pytest.mark.parametrize(
    ("override", "names"),
    [
        ("protocol.window_before_s=1.0", ("protocol.window_before_s", "memory.delay_s")),
        ("protocol.hold_s=1.0", ("protocol.hold_s", "memory.delay_s")),
        ("protocol.hand_target_rho=[0.2,0.1]", ("protocol.hand_target_rho",)),
        ("protocol.test_view_lo=[0.3,0.0]", ("protocol.test_view_lo",)),
        ("memory.nnn.tau=0.04", ("memory.nnn", "tau")),
        ("memory.rationalization.lag_tol_s=2.0", ("lag_tol_s", "max_lag_s")),
        ("memory.d_range=[0.1,0.05]", ("memory.d_range",)),
        ("jacobian.period_s=0.02", ("jacobian.period_s", "timing.control_period_s")),
        ("protocol.approach_deg=[" + ",".join(["10"] * 13) + "]", ("protocol.approach_deg",)),
        ("arm.kp=1e12", ("arm.kp",)),
    ],
)
def test_inconsistent_or_out_of_range_settings_are_refused_naming_the_keys(
    override: str, names: tuple[str, ...]
) -> None:
    with pytest.raises(ConfigError) as err:
        apply_overrides(ToolUseConfig(), [override])
    msg = str(err.value)
    assert "\n" not in msg
    for name in names:
        assert name in msg, msg


def test_the_defaults_and_the_quick_preset_are_consistent() -> None:
    assert build_config("tool-use", (), True) is not None and build_config("tool-use", (), False) is not None


def test_estimate_bounds_the_measured_runs_and_grows_with_its_drivers() -> None:
    """Measured on this machine (seed 0, with the bent stick and the rake studied): quick 854 s, paper
    preset 4431 s of robot time."""
    quick, full = estimate(build_config("tool-use", (), True)), estimate(build_config("tool-use", (), False))
    assert 854 <= quick.robot_time_s < full.robot_time_s and 4431 <= full.robot_time_s < 3 * 4431
    assert 183e6 <= quick.memory_bytes <= full.memory_bytes < 1e9
    longer = estimate(build_config("tool-use", ("protocol.swing_max_s=3600",), False))
    # the headline's swing and each of the two studied tools' swings (study.shapes)
    assert longer.robot_time_s - full.robot_time_s == pytest.approx(3 * (3600 - 120))
    assert longer.memory_bytes > full.memory_bytes
    assert "protocol.swing_max_s" in longer.drivers
    phases = robot_time_s(build_config("tool-use", ("protocol.jacobian_episodes=100",), False))
    assert phases["controller"] == pytest.approx(100 * (1.0 + 25.0))
