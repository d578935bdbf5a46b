"""The demonstrator's style config and its independently moving hand during body discovery."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.demonstrator import DemonstratorStyle, IndependentMover
from bodyschema.config import apply_overrides
from bodyschema.errors import ConfigError

HOME = np.array([0.12, -0.40, 0.14])


def _track(seed: int, seconds: float = 60.0) -> np.ndarray:
    mover = IndependentMover(HOME, np.random.default_rng(seed))
    return np.array([mover.update(0.02 * k).copy() for k in range(1, int(seconds / 0.02) + 1)])


def test_mover_stays_near_home_and_sometimes_rests():
    """The hand wanders within its box round home, smoothly, and rests in some intervals."""
    tr = _track(0)
    assert np.all(tr - HOME >= [-0.07, -0.05, -0.04]) and np.all(tr - HOME <= [0.07, 0.07, 0.05])
    step = np.linalg.norm(np.diff(tr, axis=0), axis=1)
    # no jumps: a smoothstep's peak speed is 1.5 d / T, here d < 0.2 m (the box) and T >= 0.3 s
    assert step.max() < 1.5 * 0.2 / 0.3 * 0.02
    assert np.mean(step < 1e-12) > 0.1  # resting part of the time
    assert np.mean(step > 1e-4) > 0.3  # and moving for much of it


def test_mover_is_seeded():
    """Its rhythm is a function of its generator only."""
    np.testing.assert_array_equal(_track(5, 5.0), _track(5, 5.0))
    assert not np.array_equal(_track(5, 5.0), _track(6, 5.0))


def test_style_is_a_validated_config():
    """A non-positive speed or a negative jitter is a ConfigError naming the key."""
    assert DemonstratorStyle().speed_scale == 1.0
    with pytest.raises(ConfigError, match="speed_scale"):
        apply_overrides(DemonstratorStyle(), ["speed_scale=0"])
    with pytest.raises(ConfigError, match="path_jitter"):
        apply_overrides(DemonstratorStyle(), ["path_jitter=-0.1"])
