"""Tests of the experimenter's decoy push into the stick's shaft (the timing control's pokes)."""

from __future__ import annotations

import numpy as np

from bodyschema.behaviour.poking import PokeConfig, poke_path

DT = 0.05


def _axis_coords(path, tip, hand):
    """(distance back from the tip along the stick, signed distance across it) of each point."""
    u = (tip - hand) / np.linalg.norm(tip - hand)
    n = np.array([-u[1], u[0]])
    rel = path - tip
    return -(rel @ u), rel @ n


def test_poke_lands_on_the_shaft_away_from_the_tip():
    """Every push lands between tip_gap_m and shaft_fraction * length back from the tip, moves
    straight across the stick from start_m outside contact to depth_m inside, from either side."""
    cfg = PokeConfig()
    tip, hand, length, contact = np.array([0.05, 0.28]), np.array([0.0, 0.17]), 0.12, 0.022
    rng = np.random.default_rng(0)
    sides = set()
    for _ in range(50):
        path = poke_path(tip, hand, rng, cfg, stick_length=length, contact_m=contact, control_dt=DT)
        assert path.shape == (round(cfg.duration_s / DT), 2)
        back, across = _axis_coords(path, tip, hand)
        assert np.ptp(back) < 1e-12  # straight across the stick
        assert cfg.tip_gap_m - 1e-12 <= back[0] <= cfg.shaft_fraction * length + 1e-12
        gap = np.abs(across)
        assert np.isclose(gap[0], contact + cfg.start_m) and np.isclose(gap[-1], contact - cfg.depth_m)
        assert np.all(np.diff(gap) < 0)  # approaching, then pressing into the stick
        sides.add(float(np.sign(across[0])))
    assert sides == {-1.0, 1.0}


def test_poke_draws_are_reproducible():
    """The same generator state gives the same push."""
    args = (np.array([0.0, 0.3]), np.array([0.0, 0.18]))
    kw = {"stick_length": 0.12, "contact_m": 0.022, "control_dt": DT}
    a = poke_path(*args, np.random.default_rng(4), PokeConfig(), **kw)
    b = poke_path(*args, np.random.default_rng(4), PokeConfig(), **kw)
    assert np.array_equal(a, b)
