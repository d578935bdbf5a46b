"""Motor maps that can rewire: a 90 degree remount on synthetic patterns is relearned."""

from __future__ import annotations

import numpy as np

from bodyschema.models.feature_maps import CoordinationConfig, CutaneoMotorCoordination
from bodyschema.models.rewiring import RewiringCoordination

GAIN = np.array([4e-4, -3e-4, -0.5])  # feature per unit movement: x^c <- alpha, y^c <- theta, p <- z
NOISE = np.array([1e-5, 1e-5, 0.005])


def _sample(rng: np.random.Generator, n: int, remount_90: bool) -> tuple[np.ndarray, np.ndarray]:
    mv = rng.choice([-1.0, 1.0], size=(n, 3)) * rng.uniform(0.3, 1.0, size=(n, 3))
    change = mv * GAIN
    if remount_90:  # the array turned by 90 deg on the pad: its x reads the old -y, its y the old x
        change = np.stack([-change[:, 1], change[:, 0], change[:, 2]], axis=1)
    return change + rng.normal(0, NOISE, size=(n, 3)), np.sign(mv)


def _train(
    model: RewiringCoordination | CutaneoMotorCoordination, rng: np.random.Generator, n: int, rot: bool
):
    for c, s in zip(*_sample(rng, n, rot), strict=True):
        model.learn(c, s)


def test_rewiring_maps_relearn_a_90_degree_remount_the_fixed_pathways_cannot() -> None:
    rng = np.random.default_rng(0)
    cfg = CoordinationConfig()
    rewire = RewiringCoordination.from_config(cfg, rng)
    fixed = CutaneoMotorCoordination.from_config(cfg, rng)
    for model in (rewire, fixed):
        _train(model, rng, 3000, rot=False)
    before = rewire.connectivity()
    assert before[0, 0] > 2 * before[0, 1] and before[1, 1] > 2 * before[1, 0]  # F^x->alpha, F^y->theta
    assert np.all(rewire.score(*_sample(rng, 500, False))["correct"] > 0.95)
    for model in (rewire, fixed):
        _train(model, rng, 3000, rot=True)
    after = rewire.connectivity()
    assert after[0, 1] > 2 * after[0, 0] and after[1, 0] > 2 * after[1, 1]  # now F^y->alpha, F^x->theta
    test = _sample(rng, 500, True)
    assert np.all(rewire.score(*test)["correct"][:2] > 0.9)
    assert np.all(fixed.score(*test)["correct"][:2] < 0.6)  # the paper's wiring cannot follow


def test_connectivity_has_one_row_per_output_and_one_column_per_map() -> None:
    m = RewiringCoordination.from_config(CoordinationConfig(n_units=20), np.random.default_rng(1))
    assert m.connectivity().shape == (3, 3)
    assert m.outputs(np.zeros((5, 3))).shape == (5, 3)


def _sample_180(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    change, sign = _sample(rng, n, remount_90=False)
    change[:, :2] *= -1.0  # the array turned by 180 deg: both centroid shifts change sign
    return change, sign


def _movements_to_recover(model: RewiringCoordination, seed: int, level: float) -> int:
    rng, test = np.random.default_rng(seed), _sample_180(np.random.default_rng(seed + 1), 500)
    for n in range(1, 61):
        for c, s in zip(*_sample_180(rng, 50), strict=True):
            model.learn(c, s)
        if np.all(model.score(*test)["correct"][:2] >= level):
            return 50 * n
    return 10**6


def test_error_modulated_plasticity_relearns_a_180_degree_remount_faster() -> None:
    rng = np.random.default_rng(3)
    learned = CutaneoMotorCoordination.from_config(CoordinationConfig(), rng)
    _train(learned, rng, 3000, rot=False)
    assert learned.error_ms[0] < 0.5  # the intact maps predict well: their running error is low
    fixed = RewiringCoordination.from_pathways(learned, plasticity_gain=1.0)
    plastic = RewiringCoordination.from_pathways(learned, plasticity_gain=4.0)
    n_fixed = _movements_to_recover(fixed, 7, 0.9)
    n_plastic = _movements_to_recover(plastic, 7, 0.9)
    assert n_plastic < 3000 and n_plastic * 1.5 <= n_fixed
    assert plastic.plasticity()[2] < 1.5  # z's sign did not change: no surprise, about the paper's rate
    for c, s in zip(*_sample_180(np.random.default_rng(8), 3000), strict=True):
        plastic.learn(c, s)
    assert np.all(plastic.plasticity() < 1.5)  # re-adapted: back to about the paper's rate


def test_plasticity_gain_one_is_the_fixed_rate_delta_rule_and_intact_maps_stay_near_it() -> None:
    rng = np.random.default_rng(4)
    learned = CutaneoMotorCoordination.from_config(CoordinationConfig(), rng)
    _train(learned, rng, 3000, rot=False)
    fixed = RewiringCoordination.from_pathways(learned, plasticity_gain=1.0)
    plastic = RewiringCoordination.from_pathways(learned, plasticity_gain=4.0)
    c, s = _sample(np.random.default_rng(5), 1, False)
    act = fixed._activations(c[0])
    expect = fixed.w + fixed.epsilon * (s[0] - fixed.outputs(c[0]))[:, None, None] * act[None]
    fixed.learn(c[0], s[0])
    np.testing.assert_allclose(fixed.w, expect)
    factors = []
    for c, s in zip(*_sample(np.random.default_rng(6), 1000, False), strict=True):
        plastic.learn(c, s)
        factors.append(plastic.plasticity())
    assert np.mean(factors) < 1.5  # no damage, no surprise: about the paper's fixed rate
