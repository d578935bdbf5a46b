"""Arm target states decoded through a visuo-motor context (synthetic, an affine hand-to-image map)."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.target_states import TargetStateDecoder
from bodyschema.errors import InputError
from bodyschema.models.visuomotor_context import VisuomotorContext

A = np.array([[-150.0, 20.0], [10.0, -300.0]])
B = np.array([80.0, 150.0])


def _image(m: np.ndarray) -> np.ndarray:
    return A @ m + B


@pytest.fixture(scope="module")
def context() -> VisuomotorContext:
    rng = np.random.default_rng(0)
    ctx = VisuomotorContext(k=8)
    for _ in range(80):
        m = np.array([rng.uniform(-1.0, 0.15), rng.uniform(0.13, 0.35)])
        ctx.add(m, _image(m))
    return ctx


def test_target_is_the_posture_whose_hand_appears_there(context):
    """TA: the decoded posture's hand appears at the seen target; holding, at the place point."""
    target_m = np.array([-0.4, 0.25])
    place = _image(np.array([-0.2, 0.2]))
    dec = TargetStateDecoder(context, _image(target_m), place)
    np.testing.assert_allclose(dec("TA", np.zeros(3), False), target_m, atol=1e-6)
    np.testing.assert_allclose(_image(dec("TA", np.zeros(3), True)), place, atol=1e-4)
    no_target = TargetStateDecoder(context, None, place)
    np.testing.assert_allclose(_image(no_target("TA", np.zeros(3), False)), place, atol=1e-4)


def test_near_and_far_are_the_reach_extremes_at_the_targets_heading(context):
    """NE / FA: the target's yaw, with the least / largest babbled reach (inside by the margin)."""
    target_m = np.array([-0.4, 0.25])
    dec = TargetStateDecoder(context, _image(target_m), _image(np.zeros(2)), margin=0.01)
    reaches = np.stack(context.motor)[:, 1]
    near, far = dec("NE", np.zeros(3), False), dec("FA", np.zeros(3), False)
    assert near[0] == pytest.approx(-0.4, abs=1e-6) and far[0] == pytest.approx(-0.4, abs=1e-6)
    assert near[1] == pytest.approx(reaches.min() + 0.01) and far[1] == pytest.approx(reaches.max() - 0.01)


def test_empty_context_cannot_decode():
    """Decoding before the arm has babbled is a clear error, not a guess."""
    dec = TargetStateDecoder(VisuomotorContext(), np.array([10.0, 10.0]), np.zeros(2))
    with pytest.raises(InputError):
        dec("TA", np.zeros(3), False)
