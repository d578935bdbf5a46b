"""What the reaching controller knows about an effector: its Jacobian, and its forward map if known.

The tool-use robot reaches with its hand or with the tip of a held stick (paper section 4.3).  For
the hand it knows the kinematics a priori: ``J_h`` (eq. 9) and the forward map.  For the stick it
knows only what it learned: ``J_s(theta) = J_h(theta) J_c`` (eq. 12) with the learned ``J_c``
(:class:`~bodyschema.models.jacobian_learner.JacobianLearner`), and no forward map, so the
internal simulation (:mod:`~bodyschema.behaviour.reaching`) integrates the tip's position from
where it is seen.

Example:
    >>> import numpy as np
    >>> hand = hand_effector(0.1, 0.1)
    >>> hand.forward(np.array([0.0, np.pi / 2])).round(3).tolist()
    [0.1, 0.1]
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from bodyschema.errors import InputError
from bodyschema.models import kinematics

__all__ = ["Effector", "JacobianFn", "hand_effector", "tool_effector"]

JacobianFn = Callable[[np.ndarray], np.ndarray]
"""``theta (2,) rad -> (2, 2)``: a Jacobian (or ``J_c``) as a function of the posture."""


@dataclass(frozen=True)
class Effector:
    """What the controller knows about one effector.

    Attributes:
        name: ``"hand"`` or ``"stick_tip"`` (the marker that is tracked).
        jacobian: ``theta (2,) rad -> d r / d theta (2, 2) m/rad``.
        forward: ``theta (2,) -> r (2,) m`` when the robot knows it (the hand), else ``None``.
    """

    name: str
    jacobian: JacobianFn
    forward: Callable[[np.ndarray], np.ndarray] | None = None


def _hand_jacobian(th: np.ndarray, l1: float, l2: float) -> np.ndarray:
    """Eq. (9) for one posture (scalar fast path of :func:`kinematics.jacobian`)."""
    a1 = float(th[0])
    a12 = a1 + float(th[1])
    s1, c1, s12, c12 = math.sin(a1), math.cos(a1), math.sin(a12), math.cos(a12)
    return np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])


def _hand_forward(th: np.ndarray, l1: float, l2: float) -> np.ndarray:
    """The hand point for one posture (scalar fast path of :func:`kinematics.forward`)."""
    a1 = float(th[0])
    a12 = a1 + float(th[1])
    return np.array([l1 * math.cos(a1) + l2 * math.cos(a12), l1 * math.sin(a1) + l2 * math.sin(a12)])


def hand_effector(l1: float, l2: float) -> Effector:
    """The hand with its a-priori kinematics (eq. 9): ``J_h`` and the forward map.

    Equal to :func:`bodyschema.models.kinematics.jacobian` / ``forward`` (a test checks it), written
    for one posture at a time because the internal simulation calls it thousands of times.

    Args:
        l1: Upper-arm length, m.
        l2: Forearm length to the hand point, m.
    """
    kinematics.jacobian(np.zeros(2), l1, l2)  # validates the lengths
    return Effector(
        name="hand",
        jacobian=lambda th: _hand_jacobian(th, l1, l2),
        forward=lambda th: _hand_forward(th, l1, l2),
    )


def tool_effector(l1: float, l2: float, jc: np.ndarray | JacobianFn) -> Effector:
    """The stick tip driven through a (learned) ``J_c``: ``J_s(theta) = J_h(theta) J_c`` (eq. 12).

    Args:
        l1: Upper-arm length, m.
        l2: Forearm length (shoulder of the hand point), m.
        jc: ``J_c`` as a (2, 2) matrix, or a callable ``theta -> (2, 2)`` (e.g. a learned model).

    Returns:
        An effector without a forward model (the tip is predicted by integrating ``J_s``).

    Raises:
        InputError: If ``jc`` is a matrix that is not a finite (2, 2) array.
    """
    if callable(jc):
        jc_fn: JacobianFn = jc
    else:
        mat = np.asarray(jc, dtype=float)
        if mat.shape != (2, 2) or not np.all(np.isfinite(mat)):
            raise InputError(f"J_c has shape {mat.shape}; expected a finite (2, 2) matrix")
        jc_fn = lambda th: mat  # noqa: E731
    kinematics.jacobian(np.zeros(2), l1, l2)  # validates the lengths
    return Effector(name="stick_tip", jacobian=lambda th: _hand_jacobian(th, l1, l2) @ jc_fn(th))
