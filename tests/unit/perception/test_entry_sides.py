"""Near and far points from where the other's arm enters the image (features.sides=entry)."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.perception.action_features import entry_points, features, near_side, normalise, vision_code

SHAPE = (120, 160)


def _corner_arm() -> np.ndarray:
    """An arm mask entering over the top-left corner: down the left border to y = 44 and along the
    top border to x = 40 (slightly more of the left border, as a person standing at the table's
    left corner is seen by the robot's camera), reaching to the workspace centre."""
    m = np.zeros(SHAPE, bool)
    m[0:45, 0:12] = True  # the arm coming in over the left border
    m[0:12, 0:41] = True  # and over the top border
    for s in np.linspace(0.0, 1.0, 60):  # the forearm to the target
        x, y = int(10 + s * 70), int(20 + s * 38)
        m[max(0, y - 4) : y + 4, max(0, x - 4) : x + 4] = True
    return m


def test_a_corner_entry_gives_a_near_point_towards_the_corner():
    m = _corner_arm()
    assert near_side(m) == "left"  # the border covered most: a few pixels decide it
    near, far = entry_points(m)
    assert np.linalg.norm(near) == pytest.approx(1.0) and np.allclose(far, -near)
    assert near[0] < -0.5 and near[1] < -0.5  # towards the top-left corner, not the left midpoint


def test_a_pull_towards_a_corner_standing_person_codes_as_a_take():
    """A take that pulls the object from the centre up and left towards the person at the corner (as
    measured on development seed 1, standing left: from (85, 61) to (70, 43) px at 160x120) codes as
    Table III's take (final 1 0 1) with the entry's near point, and final target-near 1 with the left
    border's midpoint (what near_side gives for this arm)."""
    n = 30
    t = np.arange(n) * 0.1
    start, end = np.array([85.0, 61.0]), np.array([70.0, 43.0])
    xt_px = np.array([start + (end - start) * min(1.0, max(0.0, (i - 10) / 10)) for i in range(n)])
    rest = np.array([30.0, 38.0])
    xe_px = np.array(
        [rest + (start - rest) * i / 10 if i < 10 else xt_px[i] if i < 20 else rest for i in range(n)]
    )
    xt, xe = normalise(xt_px, SHAPE), normalise(xe_px, SHAPE)
    entry = features(t, xt, xe, "left", 1.0, entry_points(_corner_arm()))
    border = features(t, xt, xe, "left", 1.0)
    assert vision_code(entry, effector_scale="reach")[1].tolist() == [1, 0, 1]
    assert vision_code(border, effector_scale="reach")[1].tolist() == [1, 1, 1]


def test_an_arm_that_never_touches_the_border_gives_no_points():
    m = np.zeros(SHAPE, bool)
    m[50:60, 60:90] = True
    assert entry_points(m) is None
