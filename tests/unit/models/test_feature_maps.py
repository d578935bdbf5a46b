"""Feature maps and motor maps, eqs. (3)-(6), and the curvature classifier, on synthetic data."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.errors import ConfigError, InputError
from bodyschema.models.curvature_classifier import (
    CurvatureClassifier,
    CurvatureClassifierConfig,
    class_edges,
    class_prototypes,
    radius_class,
)
from bodyschema.models.feature_maps import (
    CoordinationConfig,
    CutaneoMotorCoordination,
    GaussianFeatureMap,
    MotorMap,
    direction_scores,
)


def test_unit_centres_follow_corrected_eq4() -> None:
    """x_k = k (x_sup - x_inf) / N + x_inf for k = 1..N (the index the print dropped)."""
    m = GaussianFeatureMap(100, -50.0, 50.0, 1.0, 1.0)
    assert m.centres[0] == pytest.approx(-49.0)
    assert m.centres[-1] == pytest.approx(50.0)
    assert np.allclose(np.diff(m.centres), 1.0)


def test_most_active_unit_is_closest_to_the_feature() -> None:
    """Eq. (3): the peak of the map's activation is the unit whose centre is nearest the input."""
    m = GaussianFeatureMap(100, -50.0, 50.0, 1.0, 1.0, unit=1e-4)
    act = m.activation(0.00123)  # 12.3 units
    assert int(np.argmax(act)) == int(np.argmin(np.abs(m.centres - 12.3)))
    assert act.max() == pytest.approx(np.exp(-(0.3**2) / 2), rel=1e-9)


def test_features_beyond_range_drive_the_border_unit() -> None:
    """A feature past x_sup activates the last unit fully instead of silencing the map."""
    m = GaussianFeatureMap(100, -50.0, 50.0, 1.0, 1.0)
    assert int(np.argmax(m.activation(500.0))) == 99
    assert m.activation(500.0).max() == pytest.approx(1.0)


def test_nan_feature_is_refused() -> None:
    """A NaN feature (a pattern without contact) raises InputError instead of spreading NaN."""
    with pytest.raises(InputError):
        GaussianFeatureMap(100, -50.0, 50.0, 1.0, 1.0).activation(np.nan)


def test_bad_map_parameters_raise_config_error() -> None:
    """A map with x_sup <= x_inf or a non-positive sigma is refused."""
    with pytest.raises(ConfigError):
        GaussianFeatureMap(100, 1.0, -1.0, 1.0, 1.0)
    with pytest.raises(ConfigError):
        GaussianFeatureMap(100, -1.0, 1.0, sigma=0.0, amplitude=1.0)


def test_motor_map_trained_on_synthetic_shifts_becomes_sign_structured() -> None:
    """Fig. 6: after error-correction learning on shift = -k * movement, weights take the shift's sign."""
    rng = np.random.default_rng(0)
    fmap = GaussianFeatureMap(100, -50.0, 50.0, 1.0, 1.0, unit=1e-4)
    mm = MotorMap(fmap, rng.uniform(-0.5, 0.5, 100), tau=0.5)
    before = mm.weights.copy()
    for _ in range(3000):
        move = rng.choice([-1.0, 1.0]) * rng.uniform(0.2, 1.0)
        shift = -0.0015 * move + 2e-5 * rng.standard_normal()  # m; the sign is inverted, as theta's
        mm.learn(shift, np.sign(move), epsilon=0.05)
    c = fmap.centres
    covered = (np.abs(c) > 5) & (np.abs(c) < 14)  # units the shifts reached
    assert np.all(np.sign(mm.weights[covered]) == -np.sign(c[covered]))
    assert np.mean(np.sign(before[covered]) == -np.sign(c[covered])) < 0.8
    probe = np.array([-0.001, -0.0008, 0.0008, 0.001])
    assert np.array_equal(mm.direction(probe), np.array([1.0, 1.0, -1.0, -1.0]))


def test_coordination_learns_three_independent_pathways() -> None:
    """Each output unit learns from its own map: correct > 95 % and wrong < 1 % on fresh samples."""
    rng = np.random.default_rng(1)
    coord = CutaneoMotorCoordination.from_config(CoordinationConfig(), rng)
    gain = np.array([4e-4, -3e-4, -0.5])  # feature per unit movement (alpha, theta, z)

    def sample(n: int) -> tuple[np.ndarray, np.ndarray]:
        mv = rng.choice([-1.0, 1.0], size=(n, 3)) * rng.uniform(0.3, 1.0, size=(n, 3))
        return mv * gain + rng.normal(0, [1e-5, 1e-5, 0.005], size=(n, 3)), np.sign(mv)

    for c, s in zip(*sample(3000), strict=True):
        coord.learn(c, s)
    score = coord.score(*sample(1000))
    assert np.all(score["correct"] > 0.95)
    assert np.all(score["wrong"] < 0.01)


def test_epsilon_out_of_range_is_refused() -> None:
    """epsilon must lie in (0, 1]."""
    with pytest.raises(ConfigError):
        maps = CoordinationConfig().maps()
        CutaneoMotorCoordination(maps, np.random.default_rng(0), init_scale=0.5, tau=0.5, epsilon=0.0)


def test_radius_classes_cover_10_to_30_mm_in_ten() -> None:
    """Ten classes of 2 mm over 10-30 mm; a radius outside the range is an InputError."""
    e = class_edges(0.010, 0.030, 10)
    assert len(e) == 11 and e[0] == pytest.approx(0.010) and e[-1] == pytest.approx(0.030)
    assert radius_class(np.array([0.0101, 0.0199, 0.0201, 0.03]), e).tolist() == [0, 4, 5, 9]
    with pytest.raises(InputError):
        radius_class(0.035, e)


def test_classifier_is_256_8_5_10_and_learns_separable_patterns() -> None:
    """The network has layers 256-8-5-10 and classifies well-separated synthetic classes."""
    rng = np.random.default_rng(0)
    protos = rng.uniform(0, 1, size=(10, 256))
    labels = np.repeat(np.arange(10), 20)
    x = protos[labels] + 0.05 * rng.standard_normal((200, 256))
    clf = CurvatureClassifier(seed=0).fit(x, labels)
    assert [c.shape[0] for c in clf.net.coefs_] + [clf.net.coefs_[-1].shape[1]] == [256, 8, 5, 10]
    xt = protos[labels] + 0.05 * rng.standard_normal((200, 256))
    assert clf.accuracy(xt, labels) > 0.9
    with pytest.raises(InputError):
        CurvatureClassifier().predict(x)


def test_classifier_retries_an_initialisation_that_stalls_at_zero_weights() -> None:
    """With a strong L2 penalty L-BFGS can stop at the all-zero point (chance loss, ln 10); the
    classifier then tries the next initial weights and keeps the one that learned."""
    rng = np.random.default_rng(0)
    protos = rng.uniform(0, 1, size=(10, 256))
    labels = np.repeat(np.arange(10), 20)
    x = protos[labels] + 0.05 * rng.standard_normal((200, 256))
    stalled = CurvatureClassifier(CurvatureClassifierConfig(l2=10.0, restarts=1), seed=3).fit(x, labels)
    assert stalled.net.loss_ == pytest.approx(np.log(10), rel=0.01) and stalled.attempts == 1
    retried = CurvatureClassifier(CurvatureClassifierConfig(l2=10.0, restarts=3), seed=3).fit(x, labels)
    assert retried.attempts == 2 and retried.net.loss_ < 0.9 * np.log(10)
    assert retried.accuracy(x, labels) > 0.9


def test_prototype_of_a_class_is_its_member_nearest_the_class_mean() -> None:
    """One prototype per class, each a training member of that class, the one nearest its mean."""
    rng = np.random.default_rng(2)
    centres = rng.uniform(0, 1, size=(3, 16, 16))
    labels = np.repeat(np.arange(3), 7)
    pats = centres[labels] + 0.1 * rng.standard_normal((21, 16, 16))
    protos = class_prototypes(pats, labels, 3)
    for k in range(3):
        members = pats[labels == k]
        dist = np.linalg.norm((members - members.mean(axis=0)).reshape(len(members), -1), axis=1)
        assert np.array_equal(protos[k], members[np.argmin(dist)])
    with pytest.raises(InputError):
        class_prototypes(pats, labels, 4)


def test_direction_scores_partition_every_answer() -> None:
    """Table I: correct + uncertain + wrong = 1 per degree of freedom; an undetermined answer is
    uncertain, never wrong."""
    est = np.array([[1, 0, -1], [1, 1, 0], [-1, 1, 1], [0, -1, 1]], dtype=float)
    teacher = np.array([[1, 1, 1], [1, -1, -1], [1, 1, 1], [1, -1, 1]], dtype=float)
    sc = direction_scores(est, teacher)
    assert np.allclose(sc["correct"] + sc["uncertain"] + sc["wrong"], 1.0)
    assert sc["correct"].tolist() == [0.5, 0.5, 0.5]
    assert sc["uncertain"].tolist() == [0.25, 0.25, 0.25]
