"""The ARTS array's faults: the passive grid's ghosts and the polymer's hysteresis and creep."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.sensors.arts_faults import Creep, apply_crosstalk, grid_ghosts
from bodyschema.sensors.tactile_array import TactileArray, TactileArrayConfig

GU = np.arange(-0.016, 0.016 + 1e-12, 0.0005)
GV = np.arange(-0.0165, 0.0165 + 1e-12, 0.0005)


def test_three_pressed_corners_light_the_fourth_a_ghost_of_the_passive_grid() -> None:
    g = np.zeros((16, 16))
    g[3, 3] = g[3, 9] = g[10, 3] = 0.6
    ghost = grid_ghosts(g)
    assert ghost[10, 9] == pytest.approx(0.2)  # three 0.6 conductances in series
    assert np.count_nonzero(ghost > 1e-12) == 1


def test_two_isolated_points_make_no_ghost_and_mitigation_scales_it() -> None:
    two = np.zeros((16, 16))
    two[3, 3] = two[10, 9] = 0.6
    assert np.all(grid_ghosts(two) == 0)
    three = two.copy()
    three[3, 9] = 0.6
    weak, strong = apply_crosstalk(three, 0.02), apply_crosstalk(three, 0.2)
    assert weak[10, 3] > 0 and strong[10, 3] == pytest.approx(10 * weak[10, 3])
    assert np.allclose(apply_crosstalk(three, 0.0), three)


def test_a_two_point_press_through_the_array_ghosts_where_its_patches_share_rows_and_columns() -> None:
    uu, vv = np.meshgrid(GU, GV)
    pen = np.zeros_like(uu)
    for cu, cv in ((-0.006, -0.006), (0.006, 0.006)):
        pen = np.maximum(pen, 4e-4 - ((uu - cu) ** 2 + (vv - cv) ** 2) / (2 * 0.004))
    clean = TactileArray(
        GU, GV, TactileArrayConfig(noise_std=0.0, prefilter_sigma=0.0), np.random.default_rng(0)
    )
    ghosty = TactileArray(
        GU,
        GV,
        TactileArrayConfig(noise_std=0.0, prefilter_sigma=0.0, crosstalk=0.2),
        np.random.default_rng(0),
    )
    a, b = clean.frame(pen), ghosty.frame(pen)
    assert np.all(b >= a - 1e-12)
    lit = b > a + 1e-3
    assert np.any(lit) and np.all(a[lit] > 0)  # ghosts only add to crossings the patches share lines with


def test_hysteresis_gives_a_loading_unloading_loop() -> None:
    creep = Creep(0.1, 1.0, (1, 1))
    up = np.linspace(0.0, 0.8, 40)
    loading = [creep.read(np.full((1, 1), r), 0.08)[0, 0] for r in up]
    unloading = [creep.read(np.full((1, 1), r), 0.08)[0, 0] for r in up[::-1]][::-1]
    gap = np.array(unloading) - np.array(loading)
    assert np.all(gap[5:-5] > 0.005)  # reads lower while loading than while unloading
    still = [creep.read(np.full((1, 1), 0.5), 0.5)[0, 0] for _ in range(30)]
    assert still[-1] == pytest.approx(0.5, abs=1e-3) and still[0] < 0.5  # a still press creeps up


def test_faults_are_on_by_default_and_creep_acts_on_live_readings_only() -> None:
    cfg = TactileArrayConfig()
    assert cfg.crosstalk > 0 and cfg.hysteresis > 0 and cfg.spread_mm >= 1.0
    uu, vv = np.meshgrid(GU, GV)
    pen = np.maximum(5e-4 - (uu**2 + vv**2) / (2 * 0.02), 0.0)
    arr = TactileArray(GU, GV, TactileArrayConfig(noise_std=0.0), np.random.default_rng(0))
    static = arr.frame(pen)
    first = arr.frame(pen, time_s=0.0)  # loading from rest: the polymer lags
    later = arr.frames(pen, 200, time_s=0.1)[-1]  # held 4 s: it has crept to the static response
    assert first.sum() < 0.95 * static.sum()
    assert later.sum() == pytest.approx(static.sum(), rel=0.01)
