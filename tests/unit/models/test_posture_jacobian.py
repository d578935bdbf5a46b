"""Tests of the posture-dependent J_c (radial-basis network) against the paper's constant perceptron."""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.linear_model import Ridge

from bodyschema.embodiments.planar_arm_tools import tool_end_offset
from bodyschema.errors import InputError
from bodyschema.models import kinematics as K
from bodyschema.models.jacobian_learner import JacobianLearner, babbling_pairs, batch_jc
from bodyschema.models.posture_jacobian import PostureJacobian, PostureJacobianConfig

L1 = L2 = 0.1
LIMITS = np.radians([[-30.0, 210.0], [0.0, 150.0]])
LO, HI = np.array([0.3, 0.7]), np.array([1.2, 1.6])  # babbling centres, rad


def _tool(shape: str) -> tuple[float, float]:
    """The tool's end as an equivalent angled stick (distance from the hand, angle off the forearm)."""
    along, across = tool_end_offset(shape, 0.12, 45.0)
    return float(np.hypot(along, across)), float(np.arctan2(across, along))


def _pairs(shape: str, n_episodes: int = 50, noise: float = 0.0005, seed: int = 0):
    """Synthetic babbling at 2 Hz for 25 s per episode, tip seen with ``noise`` m: (theta, x, dtheta)."""
    rng = np.random.default_rng(seed)
    stick, angle = _tool(shape)
    t = np.arange(0.0, 25.0, 0.5)
    for _ in range(n_episodes):
        c = rng.uniform(LO, HI)
        th = np.stack(
            [c[j] + 0.3 * np.sin(2 * np.pi * t / (5 + 2 * j) + rng.uniform(0, 2 * np.pi)) for j in (0, 1)], 1
        )
        rs = K.tool_point(th, L1, L2, stick, angle) + rng.normal(0.0, noise, th.shape)
        x, d = babbling_pairs(th, rs, L1, L2)
        yield 0.5 * (th[1:] + th[:-1]), x, d


def _errors(jc_fn, shape: str, seed: int = 7) -> np.ndarray:
    """Relative Frobenius error of ``jc_fn`` against J_h^-1 J_s at 200 held-out babbled postures."""
    test = np.random.default_rng(seed).uniform(LO, HI, (200, 2))
    stick, angle = _tool(shape)
    true = K.jc_at(test, L1, L2, stick, angle)
    return np.linalg.norm(jc_fn(test) - true, axis=(1, 2)) / np.linalg.norm(true, axis=(1, 2))


@pytest.fixture(scope="module")
def bent_learners():
    """The posture model and the constant perceptron, trained on the same bent-tool babbling."""
    model, perceptron = PostureJacobian(LIMITS, L1, L2), JacobianLearner()
    for th, x, d in _pairs("bent"):
        model.update(th, x, d)
        perceptron.update(x, d)
    return model, perceptron


def test_posture_model_recovers_a_bent_tools_jc(bent_learners):
    """J_c(theta) learned from noisy babbling is within 5 % of J_h^-1 J_s at every held-out posture."""
    model, _ = bent_learners
    err = _errors(model.jc, "bent")
    assert err.mean() <= 0.02 and err.max() <= 0.05


def test_constant_perceptron_cannot_represent_a_bent_tool(bent_learners):
    """The paper's constant J_c errs by the bend's spread (measured ~9 % mean, > 20 % at the extremes)."""
    _, perceptron = bent_learners
    err = _errors(lambda th: np.broadcast_to(perceptron.jc, (len(th), 2, 2)), "bent")
    assert err.mean() > 0.05 and err.max() > 0.15


def test_posture_model_learning_error_falls(bent_learners):
    """The error of each episode's pairs before the model saw them falls (Fig. 13's curve)."""
    model, _ = bent_learners
    err = np.asarray(model.errors)
    assert np.median(err[-200:]) < 0.3 * np.median(err[:40])


def test_posture_model_recovers_the_straight_sticks_constant_jc():
    """On a straight stick the posture model is [[1, 0], [k - 1, k]] everywhere it babbled (within 3 %)."""
    model = PostureJacobian(LIMITS, L1, L2)
    for th, x, d in _pairs("straight"):
        model.update(th, x, d)
    assert _errors(model.jc, "straight").max() <= 0.03
    np.testing.assert_allclose(model.jc0, K.theoretical_jc(L2, 0.12), atol=0.03)


def test_far_from_every_babbled_posture_the_model_falls_back_on_eq14():
    """Where no basis near it was trained, J_c(theta) is the constant J_0 of eq. (14)."""
    model = PostureJacobian(LIMITS, L1, L2, PostureJacobianConfig(length_scale_rad=0.3))
    th, x, d = (np.concatenate(a) for a in zip(*_pairs("bent", n_episodes=10), strict=True))
    model.add(th, x, d)
    np.testing.assert_allclose(model.jc(np.radians([200.0, 140.0])), model.jc0, atol=1e-3)
    assert np.abs(model.jc(np.array([0.8, 1.1])) - model.jc0).max() > 0.05


def test_posture_model_rejects_bad_input():
    """Mismatched shapes, non-finite values and inverted limits are input errors."""
    model = PostureJacobian(LIMITS, L1, L2)
    with pytest.raises(InputError):
        model.add(np.zeros((3, 2)), np.zeros((3, 2)), np.zeros((4, 2)))
    with pytest.raises(InputError):
        model.add(np.full((3, 2), np.nan), np.zeros((3, 2)), np.zeros((3, 2)))
    with pytest.raises(InputError):
        PostureJacobian(LIMITS[:, ::-1], L1, L2)


def test_online_sums_equal_scikit_learns_ridge_on_all_pairs():
    """Episode by episode: eq. (14)'s J_0 and the weights of one Ridge (no intercept) fit to all pairs."""
    online = PostureJacobian(LIMITS, L1, L2)
    parts = list(_pairs("bent", n_episodes=6))
    for th, x, d in parts:
        online.add(th, x, d)
    th, x, d = (np.concatenate(a) for a in zip(*parts, strict=True))
    np.testing.assert_allclose(online.jc0, batch_jc(x, d), atol=1e-9)
    feats = online._features(th, d)
    residual = np.einsum("nij,nj->ni", K.jacobian(th, L1, L2), x - d @ online.jc0.T)  # dr_s - J_h J_0 dtheta
    ridge = Ridge(alpha=online.config.alpha, fit_intercept=False).fit(feats, residual)
    np.testing.assert_allclose(online._c, ridge.coef_.reshape(2, -1, 2).transpose(1, 0, 2), atol=1e-6)
