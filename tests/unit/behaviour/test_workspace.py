"""Test targets over the whole table, and their distance to the nearest zone boundary."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.workspace import boundary_distance, reach_zone, sample_uniform
from bodyschema.errors import ConfigError

LIMITS = np.radians([[-30.0, 210.0], [0.0, 150.0]])


def _zone(p: np.ndarray) -> str:
    return reach_zone(p, 0.1, 0.1, 0.12, LIMITS)


@pytest.mark.parametrize("rho", [0.15, 0.195, 0.203, 0.25, 0.3, 0.33])
def test_boundary_distance_finds_the_reach_circles(rho: float) -> None:
    """For the radial zones the nearest boundary is the nearest reach circle: |rho - 0.2| or |rho - 0.32|
    (outside the elbow's inner limit), to the search step."""
    p = rho * np.array([np.cos(1.8), np.sin(1.8)])
    expected = min(abs(rho - 0.2), abs(rho - 0.32), 0.05)
    assert boundary_distance(p, _zone) == pytest.approx(expected, abs=0.0011)


def test_uniform_targets_cover_the_table_and_respect_keep() -> None:
    rng = np.random.default_rng(0)
    pts = sample_uniform(400, (-0.28, 0.0), (0.28, 0.33), rng, keep=lambda p: p[0] > -0.1)
    assert pts.shape == (400, 2) and np.all(pts[:, 0] > -0.1) and np.all(pts[:, 1] <= 0.33)
    zones = [_zone(p) for p in pts]
    assert {"hand", "stick", "none"} <= set(zones)  # every zone is asked, near its boundaries too
    near = [boundary_distance(p, _zone) < 0.005 for p in pts[:100]]
    assert sum(near) >= 3
    with pytest.raises(ConfigError):
        sample_uniform(3, (0, 0), (1, 1), rng, keep=lambda p: False, max_tries=50)
