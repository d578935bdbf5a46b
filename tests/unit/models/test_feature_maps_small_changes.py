"""Table I from zero: changes down to zero size, resolvable changes, the smallest fifth."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.circular_reaction import CircularReactionConfig, sample_micro_movement
from bodyschema.errors import InputError
from bodyschema.models.feature_maps import (
    CoordinationConfig,
    CutaneoMotorCoordination,
    direction_scores,
    direction_scores_where,
    uncertain_over_wrong,
)

GAIN = np.array([4e-4, -3e-4, -0.5])  # feature per unit movement (alpha, theta, z)
NOISE = np.array([1e-5, 1e-5, 0.005])


def _trained(rng: np.random.Generator) -> CutaneoMotorCoordination:
    coord = CutaneoMotorCoordination.from_config(CoordinationConfig(), rng)
    for _ in range(4000):
        mv = rng.choice([-1.0, 1.0], size=3) * rng.uniform(0.0, 1.0, size=3)
        coord.learn(mv * GAIN + rng.normal(0, NOISE), np.sign(mv))
    return coord


def test_zero_size_changes_answer_uncertain() -> None:
    """A change of zero size (noise only) gets an undetermined answer, not a wrong one."""
    rng = np.random.default_rng(3)
    coord = _trained(rng)
    zero = rng.normal(0, NOISE, size=(500, 3))
    teacher = rng.choice([-1.0, 1.0], size=(500, 3))  # the encoders' sign of a vanishing movement
    sc = direction_scores(coord.directions(zero), teacher)
    assert np.all(sc["uncertain"] > 0.9)
    assert np.all(sc["wrong"] < 0.05)


def test_table1_from_zero_has_the_papers_shape() -> None:
    """Movements drawn from zero: all changes score below the resolvable ones; uncertain > wrong small."""
    rng = np.random.default_rng(4)
    coord = _trained(rng)
    mv = rng.choice([-1.0, 1.0], size=(3000, 3)) * rng.uniform(0.0, 1.0, size=(3000, 3))
    change = mv * GAIN + rng.normal(0, NOISE, size=(3000, 3))
    est, teacher = coord.directions(change), np.sign(mv)
    every = direction_scores(est, teacher)
    size = np.abs(mv * GAIN)
    resolvable = direction_scores_where(est, teacher, size >= 2 * NOISE)
    assert np.all(resolvable["correct"] > every["correct"])
    assert np.all(every["uncertain"] > 0.01)  # there are changes too small to tell
    small = uncertain_over_wrong(est, teacher, size)
    assert np.all(small["ratio"] > 1)
    assert np.all(small["count"] == pytest.approx(600, abs=2))


def test_masked_tally_counts_only_the_selected_movements() -> None:
    est = np.array([[1, 0, -1], [1, 1, 1], [-1, 0, 0]], dtype=float)
    teacher = np.array([[1, 1, 1], [1, 1, 1], [1, 1, 1]], dtype=float)
    mask = np.array([[True, True, False], [False, True, True], [True, False, False]])
    sc = direction_scores_where(est, teacher, mask)
    assert sc["correct"].tolist() == [0.5, 0.5, 1.0]
    assert sc["uncertain"].tolist() == [0.0, 0.5, 0.0]
    assert sc["wrong"].tolist() == [0.5, 0.0, 0.0]
    assert np.isnan(direction_scores_where(est, teacher, np.zeros((3, 3), bool))["correct"]).all()


def test_uncertain_over_wrong_is_finite_without_wrong_answers_and_below_one_with_many() -> None:
    mag = np.tile(np.arange(10.0)[:, None], (1, 3))
    teacher = np.ones((10, 3))
    est = np.ones((10, 3))
    est[:2, 0] = 0  # the two smallest alpha changes undetermined
    est[:2, 1] = -1  # the two smallest theta changes wrong
    r = uncertain_over_wrong(est, teacher, mag)["ratio"]
    assert r[0] == pytest.approx(2.5 / 0.5) and r[1] == pytest.approx(0.5 / 2.5) and r[2] == 1.0
    with pytest.raises(InputError):
        uncertain_over_wrong(est, teacher, mag, fraction=0.0)


def test_micro_movements_start_from_zero_by_default() -> None:
    cfg = CircularReactionConfig()
    assert cfg.angle_min_deg == 0 and cfg.z_min_mm == 0
    mags = np.abs([sample_micro_movement(np.random.default_rng(k), cfg) for k in range(2000)])
    a_max, z_max = cfg.angle_range[1], cfg.z_range[1]
    assert np.quantile(mags[:, 0], 0.02) < 0.05 * a_max  # the smallest changes reach zero
    assert np.quantile(mags[:, 2], 0.02) < 0.05 * z_max
