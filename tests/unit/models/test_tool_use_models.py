"""Property tests of the tool-use models on synthetic streams (no MuJoCo).

Kinematics (eqs. 9-12), the gating network (eqs. 1-2), the nonmonotone network (eqs. 4-7), the
visuo-tactile memory with rationalization (section 5) and the J_c perceptron (eqs. 13-16).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bodyschema.errors import ConfigError, InputError
from bodyschema.models import kinematics as K
from bodyschema.models.coding import GaussianCode
from bodyschema.models.gating_network import GatingNetwork
from bodyschema.models.jacobian_learner import (
    JacobianLearner,
    babbling_pairs,
    batch_jc,
    relative_error,
)
from bodyschema.models.nonmonotone_network import NNNConfig, NonmonotoneNetwork, nonmonotone
from bodyschema.models.rationalization import recall_correlation
from bodyschema.models.visuotactile_memory import (
    MemoryConfig,
    VisuotactileMemory,
    integrate_touch,
    latch,
)

DT = 0.05  # s, camera / control period of the synthetic streams
DIRECTIONS = ((60.0, (1, 0)), (90.0, (1, 0)), (240.0, (0, 1)), (270.0, (0, 1)))  # deg, switches A, B


# --------------------------------------------------------------------------------------------------
# synthetic streams
# --------------------------------------------------------------------------------------------------
def approach(duration, t_contact, d0, d_contact, after="flat", shape=1.5, rng=None, noise=0.001):
    """Distance of a point approaching the target, reaching ``d_contact`` at ``t_contact``.

    After contact the point stays pressed (``"flat"``) or bounces away at 0.15 m/s (``"rebound"``).
    """
    t = np.arange(0.0, duration, DT)
    s = np.clip(t / t_contact, 0.0, 1.0)
    d = d_contact + (d0 - d_contact) * (1.0 - s) ** shape
    if after == "rebound":
        d = np.where(t > t_contact, d_contact + 0.15 * (t - t_contact), d)
    if rng is not None:
        d = d + rng.normal(0.0, noise, len(t))
    return t, d


def touch_at(t, t_on, switches, duration=None):
    """Switch stream closing ``switches`` at ``t_on`` (for ``duration`` s, or to the end)."""
    s = np.zeros((len(t), 2))
    on = t >= t_on - 1e-9
    if duration is not None:
        on &= t < t_on + duration
    s[on] = switches
    return s


def learned_memory(seed=1, config=None):
    """A memory that learned four bare-hand reaching episodes (60, 90, 240, 270 deg, Fig. 11)."""
    rng = np.random.default_rng(seed)
    mem = VisuotactileMemory(config)
    episodes = []
    for deg, sw in DIRECTIONS:
        t, d = approach(3.6, 2.0, rng.uniform(0.08, 0.15), 0.03, rng=rng)
        phi = np.deg2rad(deg) + rng.normal(0.0, 0.05, len(t))
        touch = touch_at(t, 2.0, sw)
        mem.learn_episode(t, d, phi, touch)
        episodes.append((t, d, phi, touch))
    return mem, episodes


@pytest.fixture(scope="module")
def memory():
    return learned_memory()


# --------------------------------------------------------------------------------------------------
# kinematics
# --------------------------------------------------------------------------------------------------
postures = st.tuples(
    st.floats(-np.pi, np.pi),
    st.one_of(st.floats(0.1, np.pi - 0.1), st.floats(-np.pi + 0.1, -0.1)),
)
lengths = st.floats(0.05, 0.3)


@settings(max_examples=60, deadline=None)
@given(theta=postures, l1=lengths, l2=lengths, stick=st.floats(0.01, 0.4))
def test_js_equals_jh_jc_for_every_posture(theta, l1, l2, stick):
    """Eq. (12): J_s(theta) = J_h(theta) J_c with the constant J_c = [[1, 0], [k-1, k]]."""
    th = np.array(theta)
    js = K.jacobian(th, l1, l2 + stick)
    jh = K.jacobian(th, l1, l2)
    np.testing.assert_allclose(js, jh @ K.theoretical_jc(l2, stick), atol=1e-12)
    np.testing.assert_allclose(K.tool_jacobian(th, l1, l2, stick), js, atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(theta=postures, l1=lengths, l2=lengths)
def test_jacobian_is_derivative_of_forward(theta, l1, l2):
    """Eq. (9) is the derivative of the forward kinematics (central differences)."""
    th = np.array(theta)
    eps = 1e-6
    num = np.stack(
        [(K.forward(th + eps * e, l1, l2) - K.forward(th - eps * e, l1, l2)) / (2 * eps) for e in np.eye(2)],
        axis=-1,
    )
    np.testing.assert_allclose(K.jacobian(th, l1, l2), num, atol=1e-8)


@settings(max_examples=40, deadline=None)
@given(theta=postures, l1=lengths, l2=lengths)
def test_inverse_kinematics_round_trip(theta, l1, l2):
    """Both elbow solutions of inverse() put the point where forward() says; the sign picks theta2."""
    r = K.forward(np.array(theta), l1, l2)
    for elbow in (1, -1):
        th = K.inverse(r, l1, l2, elbow)
        np.testing.assert_allclose(K.forward(th, l1, l2), r, atol=1e-9)
        assert elbow * th[1] >= -1e-9
    assert np.all(np.isnan(K.inverse(np.array([l1 + l2 + 0.01, 0.0]), l1, l2)))


def test_angled_stick_is_refused_or_handled():
    """An angled stick has a posture-dependent J_c: theoretical_jc refuses it, jc_at computes it."""
    with pytest.raises(ConfigError, match="collinear"):
        K.theoretical_jc(0.1, 0.1, angle=0.3)
    with pytest.raises(ConfigError):
        K.theoretical_jc(0.1, 0.0)
    th = np.array([[0.3, 0.5], [0.3, 1.5]])
    jc = K.jc_at(th, 0.1, 0.1, 0.1, angle=0.3)
    assert np.abs(jc[0] - jc[1]).max() > 0.05
    np.testing.assert_allclose(
        K.jc_at(th, 0.1, 0.1, 0.1), np.broadcast_to(K.theoretical_jc(0.1, 0.1), (2, 2, 2)), atol=1e-12
    )


# --------------------------------------------------------------------------------------------------
# nonmonotone network
# --------------------------------------------------------------------------------------------------
def test_f_has_the_nonmonotone_shape():
    """Eq. (6) with Table 1 (kappa = -1): odd, ~sgn(x) for |x| < h, zero at h, turned back beyond."""
    x = np.linspace(-2, 2, 4001)
    f = nonmonotone(x)
    np.testing.assert_allclose(f, -nonmonotone(-x), atol=1e-12)
    assert nonmonotone(0.0) == 0.0
    inside = (x > 0) & (x < 0.5)
    beyond = x > 0.5
    assert np.all(f[inside] > 0) and np.all(f[beyond] < 0)
    assert f[inside].max() > 0.95
    assert abs(nonmonotone(0.5)) < 1e-12
    assert nonmonotone(1.0) < -0.9 and nonmonotone(-1.0) > 0.9
    pos = x > 0
    assert np.argmax(f[pos]) < np.argmin(f[pos])  # rises, then falls through zero: nonmonotone
    # the printed formula, where it does not overflow
    c, cp, h, k = 50.0, 10.0, 0.5, -1.0
    xs = np.linspace(-1.5, 1.5, 301)
    printed = ((1 - np.exp(-c * xs)) * (1 + k * np.exp(cp * (np.abs(xs) - h)))) / (
        (1 + np.exp(-c * xs)) * (1 + np.exp(cp * (np.abs(xs) - h)))
    )
    np.testing.assert_allclose(nonmonotone(xs), printed, atol=1e-12)


def _design_sequence(n_steps=100):
    """DESIGN.md's synthetic sequence: 20 neurons a moving bump of d, 20 a ramp of p, +-1 coded."""
    s = np.linspace(0.0, 1.0, n_steps)
    code = GaussianCode(0.0, 1.0, 20, width=4.0)
    return np.hstack([code.encode(1.0 - s), code.encode(s)])


@pytest.fixture(scope="module")
def design_net():
    r = _design_sequence()
    net = NonmonotoneNetwork(40, NNNConfig())
    net.learn(r)
    return net, r


def test_nnn_recalls_d_half_from_p_half(design_net):
    """Cueing only the p half of the stored sequence recalls the d half, >= 90% sign agreement (sgn(u))."""
    net, r = design_net
    mask = np.arange(40) >= 20
    u = net.recall(r, mask)
    agree = np.mean(np.sign(u[:, :20]) == r[:, :20])
    assert agree >= 0.90, agree


def test_nnn_recalls_from_corrupted_cue(design_net):
    """With 20% of the cue bits flipped, the recalled d half still agrees >= 85% with the stored one."""
    net, r = design_net
    rng = np.random.default_rng(0)
    cue = r.copy()
    flip = rng.random(cue[:, 20:].shape) < 0.2
    cue[:, 20:][flip] *= -1
    u = net.recall(cue, np.arange(40) >= 20)
    assert np.mean(np.sign(u[:, :20]) == r[:, :20]) >= 0.85


def test_an_untrained_nnn_recalls_nothing():
    """Without learning (W = 0) the d half is not recalled: the agreement comes from the stored weights."""
    r = _design_sequence()
    net = NonmonotoneNetwork(40)
    u = net.recall(r, np.arange(40) >= 20)
    active = r[:, :20] > 0
    assert np.mean(np.sign(u[:, :20])[active] > 0) < 0.05


def _trained_agreement(rule, n_steps, corrupt=0.0):
    r = _design_sequence(n_steps)
    net = NonmonotoneNetwork(40, NNNConfig(rule=rule))
    net.learn(r)
    cue = r.copy()
    if corrupt:
        flip = np.random.default_rng(0).random(cue[:, 20:].shape) < corrupt
        cue[:, 20:][flip] *= -1
    u = net.recall(cue, np.arange(40) >= 20)
    return float(np.mean(np.sign(u[:, :20]) == r[:, :20]))


def test_printed_hebbian_and_error_correcting_rules_compared_trained_the_same_way():
    """Both rules trained identically (Table 1, alpha = 2, 10 epochs) on DESIGN.md's sequence; the
    all-silent guess scores 0.58.  The printed Hebbian rule stores the 100-step sequence (~0.94) but
    not a 200-step one (~0.58, chance) and degrades with a 20% corrupted cue (~0.74); the
    error-correcting rule holds 200 and 400 steps (>= 0.92) and the corrupted cue (~0.92)."""
    assert _trained_agreement("hebbian", 100) >= 0.90
    assert _trained_agreement("error_correcting", 100) >= 0.97
    assert _trained_agreement("hebbian", 200) <= 0.70
    assert _trained_agreement("error_correcting", 200) >= 0.90
    assert _trained_agreement("hebbian", 100, corrupt=0.2) <= 0.80
    assert _trained_agreement("error_correcting", 100, corrupt=0.2) >= 0.88


# --------------------------------------------------------------------------------------------------
# gating network
# --------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def gnn():
    g = GatingNetwork()
    rng = np.random.default_rng(0)
    for _ in range(3):
        for deg, sw in ((60.0, (1, 0)), (240.0, (0, 1))):
            phi = np.deg2rad(deg) + rng.normal(0, 0.03, 30)
            g.learn(phi, touch_at(np.arange(30) * DT, 0.5, sw))
    return g


def _angle_err_deg(a, b):
    return np.rad2deg(np.abs((a - b + np.pi) % (2 * np.pi) - np.pi))


def test_gnn_recalls_direction_from_touch_and_touch_from_direction(gnn):
    """Switch A recalls the direction it was learned with (60 deg), B 240 deg; and back."""
    phi_hat, _ = gnn.recall_direction(np.array([[1, 0], [0, 1], [0, 0]]))
    assert _angle_err_deg(phi_hat[0], np.deg2rad(60)) < 20
    assert _angle_err_deg(phi_hat[1], np.deg2rad(240)) < 20
    assert np.isnan(phi_hat[2])
    touch, _ = gnn.recall_touch(np.deg2rad([60.0, 240.0, 150.0]))
    np.testing.assert_array_equal(touch, [[1, 0], [0, 1], [0, 0]])


def test_gnn_recalls_stored_pattern_from_corrupted_cue(gnn):
    """A stored 12-neuron pattern with 2 bits (~20%) flipped settles back to it.

    Flips that switch on a neuron of the *other* stored pattern are excluded: the network has no
    inhibition, so such a neuron completes its own pattern (documented in the module).
    """
    rng = np.random.default_rng(1)
    stored = gnn.clamp(gnn.inputs(np.deg2rad([60.0, 240.0]), np.array([[1.0, 0.0], [0.0, 1.0]])))
    ok = total = 0
    for k in range(2):
        other = stored[1 - k] > 0
        for _ in range(100):
            y = stored[k].copy()
            idx = rng.choice(12, 2, replace=False)
            if np.any(other[idx] & (y[idx] == 0)):
                continue
            y[idx] = 1 - y[idx]
            out = gnn.settle(y[None], np.zeros(12, bool))[0]
            ok += np.array_equal(out, stored[k])
            total += 1
    assert total > 50 and ok / total >= 0.9, (ok, total)


# --------------------------------------------------------------------------------------------------
# visuo-tactile memory
# --------------------------------------------------------------------------------------------------
def test_eq3_integrates_touch_into_a_ramp():
    """p[t] = sum_{t'<t} y dt: zero up to the onset, then slope 1 per closed switch."""
    t = np.arange(0, 2, DT)
    y = latch(touch_at(t, 1.0, (1, 1), duration=0.1))  # a brief hit becomes a step
    p = integrate_touch(t, y)
    assert np.all(p[t <= 1.0 + 1e-9] == 0)
    np.testing.assert_allclose(np.diff(p[t > 1.0]), 2 * DT)


def test_memory_recalls_the_learned_approach_from_touch(memory):
    """Touch alone recalls the hand's approach (Fig. 12): r >= 0.9 with the learned episodes' d."""
    mem, episodes = memory
    for t, d, _, touch in episodes:
        rec = mem.recall(t, touch)
        assert rec.window.sum() >= 20
        assert recall_correlation(rec.d_hat, np.where(rec.window, d, np.nan)) >= 0.9
        assert np.nanmax(rec.d_hat[rec.window]) < 0.16  # metres, within the learned range
    rec = mem.recall(episodes[0][0], episodes[0][3])
    assert _angle_err_deg(np.nanmean(rec.phi_hat), np.deg2rad(75)) < 25  # A: 60 and 90 deg


@pytest.mark.parametrize("after", ["flat", "rebound"])
def test_rationalization_accepts_a_consistent_stick_hit(memory, after):
    """A touch at the moment the stick tip reaches the target is attributed to the tip, not the hand."""
    mem, _ = memory
    rng = np.random.default_rng(2)
    for shape in (0.8, 1.0, 2.0):
        t, d_tip = approach(5.0, 2.2, 0.3, 0.02, after=after, shape=shape, rng=rng)
        phi = np.full(len(t), np.deg2rad(90.0))
        dec = mem.rationalize(
            t,
            touch_at(t, 2.2, (1, 0), duration=0.2),
            {"hand": (d_tip + 0.15, phi), "stick_tip": (d_tip, phi)},
        )
        assert dec.source == "stick_tip", dec.details
        assert dec.consistent and dec.scores["stick_tip"] >= dec.threshold
        assert not dec.details["hand"].consistent


@pytest.mark.parametrize("delay", [0.5, 1.0, 1.5, 2.0])
@pytest.mark.parametrize("after", ["flat", "rebound"])
def test_rationalization_rejects_a_touch_whose_timing_disagrees(memory, delay, after):
    """The same visual stream with the touch 0.5-2 s late is attributed to no candidate."""
    mem, _ = memory
    rng = np.random.default_rng(3)
    for shape in (0.8, 1.0, 2.0):
        t, d_tip = approach(6.0, 2.2, 0.3, 0.02, after=after, shape=shape, rng=rng)
        phi = np.full(len(t), np.deg2rad(90.0))
        dec = mem.rationalize(t, touch_at(t, 2.2 + delay, (1, 0), duration=0.2), {"stick_tip": (d_tip, phi)})
        assert dec.source is None, (shape, dec.details)
        assert not dec.consistent


def test_rationalization_rejects_a_touch_while_the_point_is_far(memory):
    """A touch while the candidate moves far from the target (a decoy touch) is rejected."""
    mem, _ = memory
    t = np.arange(0.0, 5.0, DT)
    phi = np.full(len(t), np.deg2rad(90.0))
    far = 0.2 + 0.05 * np.sin(2 * np.pi * t / 3.0)  # swinging 15-25 cm away
    approach_elsewhere = np.maximum(0.12, 0.3 - 0.1 * t)  # approaches but stops 12 cm short
    for d in (far, approach_elsewhere):
        dec = mem.rationalize(t, touch_at(t, 2.2, (0, 1)), {"stick_tip": (d, phi)})
        assert dec.source is None, dec.details


def test_memory_rejects_bad_input(memory):
    """Touch outside {0, 1}, mismatched shapes and recall before learning raise InputError."""
    mem, episodes = memory
    t, d, phi, touch = episodes[0]
    with pytest.raises(InputError):
        mem.recall(t, touch * 0.5)
    with pytest.raises(InputError):
        mem.learn_episode(t, d[:-1], phi, touch)
    with pytest.raises(InputError):
        VisuotactileMemory().recall(t, touch)
    with pytest.raises(InputError):
        mem.rationalize(t, touch, {"tip": (d,)})


def test_memory_same_input_same_decision():
    """Deterministic: two memories fed the same episodes decide identically with identical scores."""
    a, _ = learned_memory(seed=5, config=MemoryConfig())
    b, _ = learned_memory(seed=5, config=MemoryConfig())
    t, d = approach(5.0, 2.2, 0.3, 0.02)
    phi = np.full(len(t), 1.0)
    touch = touch_at(t, 2.2, (1, 0))
    da = a.rationalize(t, touch, {"tip": (d, phi)})
    db = b.rationalize(t, touch, {"tip": (d, phi)})
    assert da.source == db.source and da.scores == db.scores


# --------------------------------------------------------------------------------------------------
# Jacobian learner
# --------------------------------------------------------------------------------------------------
def _babble(rng, l1, l2, stick, n_episodes=50, noise=0.0005):
    """Joint babbling streams sampled every 500 ms for 25 s (Fig. 13), tip seen with noise [m]."""
    t = np.arange(0.0, 25.0, 0.5)
    for _ in range(n_episodes):
        th0 = rng.uniform([0.3, 0.7], [1.2, 1.6])
        th = np.stack(
            [
                th0[0] + 0.3 * np.sin(2 * np.pi * t / 5 + rng.uniform(0, 2 * np.pi)),
                th0[1] + 0.3 * np.sin(2 * np.pi * t / 7 + rng.uniform(0, 2 * np.pi)),
            ],
            axis=1,
        )
        yield th, K.forward(th, l1, l2 + stick) + rng.normal(0.0, noise, th.shape)


@pytest.mark.parametrize("stick", [0.06, 0.1, 0.15])
def test_perceptron_recovers_known_jc_from_noisy_babbling(stick):
    """The delta-rule perceptron learns J_c^-1; its J_c is within 3% of theory for each stick length."""
    l1, l2 = 0.1, 0.1
    rng = np.random.default_rng(0)
    learner = JacobianLearner()
    xs, ds = [], []
    for th, rs in _babble(rng, l1, l2, stick):
        x, d = babbling_pairs(th, rs, l1, l2)
        learner.update(x, d)
        xs.append(x)
        ds.append(d)
    jc = K.theoretical_jc(l2, stick)
    assert relative_error(learner.jc, jc) <= 0.03
    assert relative_error(batch_jc(np.concatenate(xs), np.concatenate(ds)), jc) <= 0.03
    err = np.asarray(learner.errors)
    assert np.median(err[-200:]) < 0.5 * np.median(err[:10])  # the learning error falls (Fig. 13)


def test_batch_jc_is_exact_without_noise():
    """Eq. (14) J_c = Theta' Theta^+ is exact for noise-free pairs x = J_c dtheta."""
    rng = np.random.default_rng(1)
    jc = K.theoretical_jc(0.1, 0.12)
    dth = rng.normal(size=(30, 2))
    np.testing.assert_allclose(batch_jc(dth @ jc.T, dth), jc, atol=1e-12)


def test_gnn_rejects_a_hit_whose_approach_direction_disagrees(memory):
    """The GNN in the loop: switch A was learned with approaches from 60 and 90 deg.  A stick hit whose
    distance profile and timing are right is accepted from 90 deg and rejected from 270 deg (the other
    side of the palm) by the recalled direction alone; without the direction test d alone accepts it."""
    mem, _ = memory
    rng = np.random.default_rng(2)
    t, d_tip = approach(5.0, 2.2, 0.3, 0.02, rng=rng)
    touch = touch_at(t, 2.2, (1, 0), duration=0.2)
    right = mem.rationalize(t, touch, {"stick_tip": (d_tip, np.full(len(t), np.deg2rad(90.0)))})
    assert right.source == "stick_tip" and not right.rejected_by_direction("stick_tip")
    wrong = mem.rationalize(t, touch, {"stick_tip": (d_tip, np.full(len(t), np.deg2rad(270.0)))})
    assert wrong.source is None and wrong.rejected_by_direction("stick_tip"), wrong.details
    assert wrong.details["stick_tip"].phi_error_deg > 90
    blind = VisuotactileMemory(
        mem.config.model_copy(
            update={"rationalization": mem.config.rationalization.model_copy(update={"phi_tol_deg": None})}
        )
    )
    for ep in memory[1]:
        blind.learn_episode(*ep)
    assert blind.rationalize(t, touch, {"stick_tip": (d_tip, np.full(len(t), np.deg2rad(270.0)))}).source == (
        "stick_tip"
    )


def test_the_timing_tests_zero_is_the_recalls_lag_on_its_own_touches():
    """own_lag is the best lag the hit judge would measure on the robot's own touches (about zero on
    the memory's own on-time episodes), and the timing test is centred on the memory's lag_zero_s: a
    0.5 s-late hit's lag is accepted only within lag_tol_s of the zero, an on-time hit's likewise."""
    from bodyschema.behaviour.hit_judge import own_lag

    mem, episodes = learned_memory()
    tol = mem.config.rationalization.lag_tol_s
    assert abs(own_lag(mem, episodes, DT, 3.0, 1.5)) <= 0.1
    t, d_tip = approach(5.0, 2.2, 0.3, 0.02, shape=1.0, rng=np.random.default_rng(4))
    phi = np.full(len(t), np.deg2rad(90.0))

    def hit(t_on, zero):
        mem.lag_zero_s = zero
        try:
            return mem.rationalize(t, touch_at(t, t_on, (1, 0), duration=0.2), {"stick_tip": (d_tip, phi)})
        finally:
            mem.lag_zero_s = 0.0

    for t_on in (2.2, 2.7):  # on time, 0.5 s late
        lag = own_lag(mem, [(t, d_tip, phi, touch_at(t, t_on, (1, 0), duration=0.2))], DT, 3.0, 1.5)
        assert lag == pytest.approx(hit(t_on, 0.0).details["stick_tip"].lag_s, abs=1e-9)
        assert hit(t_on, lag).details["stick_tip"].consistent  # centred on its own lag
        assert not hit(t_on, lag + tol + 0.1).details["stick_tip"].consistent
        assert not hit(t_on, lag - tol - 0.1).details["stick_tip"].consistent
    assert hit(2.2, 0.0).source == "stick_tip" and hit(2.7, 0.0).source is None
