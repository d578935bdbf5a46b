"""Touch primitives: a rig's readings felt through eq. (1)."""

from __future__ import annotations

import numpy as np

from bodyschema.behaviour.touch import Toucher
from bodyschema.embodiments.fingertip import Fingertip
from bodyschema.embodiments.touch_rig import TouchRig
from bodyschema.perception.tactile_features import pattern_features
from bodyschema.sensors.tactile_array import TactileArray, TactileArrayConfig


def test_a_touch_is_the_reading_with_its_features() -> None:
    """Toucher.start is TouchRig.start plus eq. (1) on the frame, with the array's floor and the
    sites' cell-area weights; a micro-movement is felt the same way; no contact has no features."""
    finger = Fingertip()
    cfg = TactileArrayConfig(floor=0.03)
    array = TactileArray(finger.grid_u, finger.grid_v, cfg, np.random.default_rng(0))
    toucher = Toucher(TouchRig(finger, array))
    t = toucher.start(0.02, 0.0, 0.0, 12.0)
    areas = array.layout.cell_areas()
    expected = pattern_features(t.pattern, array.layout.x, array.layout.y, 0.03, weights=areas / areas.mean())
    assert t.features == expected and t.features is not None
    m = toucher.micro_move(np.array([0.0, 0.02, 0.0]))
    assert m.features is not None and m.features.yc != t.features.yc
    assert toucher.max_force == finger.config.force_limit_n
    finger.reset()
    assert toucher.sense().features is None
