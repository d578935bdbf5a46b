"""Planar two-link kinematics of the hand and of a stick held in it (paper section 4.3).

The arm moves in the horizontal plane of the body frame (x along the torso, y forward).  Joint 1
(shoulder) turns the proximal link of length ``l1`` about the body origin; joint 2 (elbow) turns the
distal link of length ``l2`` relative to the proximal one.  Angles are in radians, counter-clockwise
positive, ``theta[..., 0]`` measured from the x axis, ``theta[..., 1]`` from the proximal link.

What the paper says:
    Eq. (9) is the Jacobian of a point at distance ``l2`` along the distal link::

        J(theta) = [[-l1 s1 - l2 s12, -l2 s12],
                    [ l1 c1 + l2 c12,  l2 c12]]

    Eqs. (10)-(12) specialise it to the hand (``J_h``, distance ``l2``) and to the tip of a held
    stick (``J_s``, "the only difference between hand and stick is their length"), related by
    ``J_s = J_h J_c``.

What we add:
    For a stick collinear with the distal link and extending it by ``stick`` metres, the tip is the
    point at ``l2 + stick`` and ``J_c = J_h^-1 J_s = [[1, 0], [k - 1, k]]`` with
    ``k = (l2 + stick) / l2``, the same for every posture (:func:`theoretical_jc`).  This is why a
    linear perceptron can learn it.

    An angled stick (tip offset ``stick`` at angle ``angle`` from the distal link's axis) has a
    posture-dependent ``J_c``: it depends on the elbow angle.  :func:`theoretical_jc` refuses it
    with a :class:`~bodyschema.errors.ConfigError`; :func:`jc_at` handles it and returns the
    ``J_c(theta)`` of every posture, so callers can measure how far from constant it is.

Inverse kinematics (:func:`inverse`) returns both elbow solutions, selected by the sign of the
elbow angle, and NaN where a point is out of reach.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from bodyschema.errors import ConfigError, InputError

__all__ = [
    "forward",
    "jacobian",
    "tool_point",
    "tool_jacobian",
    "theoretical_jc",
    "jc_at",
    "inverse",
    "reachable",
]

FloatArray = NDArray[np.float64]


def _theta(theta: ArrayLike) -> FloatArray:
    th = np.asarray(theta, dtype=float)
    if th.shape[-1:] != (2,):
        raise InputError(f"theta has shape {th.shape}; expected (2,) or (N, 2) joint angles [rad]")
    return th


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not np.isfinite(value) or value <= 0:
        raise ConfigError(f"{name}={value}: a link or stick length must be > 0 m")
    return value


def forward(theta: ArrayLike, l1: float, l2: float) -> FloatArray:
    """Position of the point at distance ``l2`` along the distal link.

    Args:
        theta: Joint angles [rad], shape (2,) or (..., 2).
        l1: Proximal link length [m].
        l2: Distance of the point along the distal link [m] (``l2`` for the hand,
            ``l2 + stick`` for the tip of a collinear stick).

    Returns:
        Positions [m] in the body frame, shape (..., 2).
    """
    th = _theta(theta)
    l1, l2 = _positive("l1", l1), _positive("l2", l2)
    a1 = th[..., 0]
    a12 = a1 + th[..., 1]
    return np.stack([l1 * np.cos(a1) + l2 * np.cos(a12), l1 * np.sin(a1) + l2 * np.sin(a12)], axis=-1)


def jacobian(theta: ArrayLike, l1: float, l2: float) -> FloatArray:
    """Jacobian eq. (9) of the point at distance ``l2`` along the distal link.

    Args:
        theta: Joint angles [rad], shape (2,) or (..., 2).
        l1: Proximal link length [m].
        l2: Distance of the point along the distal link [m].

    Returns:
        ``d r / d theta`` [m/rad], shape (..., 2, 2); ``J[..., i, j] = d r_i / d theta_j``.
    """
    th = _theta(theta)
    l1, l2 = _positive("l1", l1), _positive("l2", l2)
    a1 = th[..., 0]
    a12 = a1 + th[..., 1]
    s1, c1, s12, c12 = np.sin(a1), np.cos(a1), np.sin(a12), np.cos(a12)
    row0 = np.stack([-l1 * s1 - l2 * s12, -l2 * s12], axis=-1)
    row1 = np.stack([l1 * c1 + l2 * c12, l2 * c12], axis=-1)
    return np.stack([row0, row1], axis=-2)


def _offset(l2: float, stick: float, angle: float) -> tuple[float, float]:
    """Tip offset in the distal link's frame (along the link, across it) [m]."""
    return l2 + stick * np.cos(angle), stick * np.sin(angle)


def tool_point(theta: ArrayLike, l1: float, l2: float, stick: float, angle: float = 0.0) -> FloatArray:
    """Position of the tip of a stick held at the hand.

    Args:
        theta: Joint angles [rad], shape (2,) or (..., 2).
        l1: Proximal link length [m].
        l2: Distal link length (shoulder of the hand point) [m].
        stick: Distance from the hand to the stick tip [m], > 0.
        angle: Angle of the stick from the distal link's axis [rad]; 0 is collinear.

    Returns:
        Tip positions [m], shape (..., 2).
    """
    th = _theta(theta)
    l1, l2, stick = _positive("l1", l1), _positive("l2", l2), _positive("stick", stick)
    ax, ay = _offset(l2, stick, float(angle))
    a1 = th[..., 0]
    a12 = a1 + th[..., 1]
    c12, s12 = np.cos(a12), np.sin(a12)
    return np.stack([l1 * np.cos(a1) + ax * c12 - ay * s12, l1 * np.sin(a1) + ax * s12 + ay * c12], axis=-1)


def tool_jacobian(theta: ArrayLike, l1: float, l2: float, stick: float, angle: float = 0.0) -> FloatArray:
    """Jacobian ``J_s`` of the stick tip (eq. 11), for a collinear or an angled stick.

    Args:
        theta: Joint angles [rad], shape (2,) or (..., 2).
        l1: Proximal link length [m].
        l2: Distal link length [m].
        stick: Hand-to-tip distance [m], > 0.
        angle: Stick angle from the distal link's axis [rad].

    Returns:
        ``d r_s / d theta`` [m/rad], shape (..., 2, 2).
    """
    th = _theta(theta)
    l1, l2, stick = _positive("l1", l1), _positive("l2", l2), _positive("stick", stick)
    ax, ay = _offset(l2, stick, float(angle))
    a1 = th[..., 0]
    a12 = a1 + th[..., 1]
    c12, s12 = np.cos(a12), np.sin(a12)
    # d/d(a12) of R(a12) @ (ax, ay)
    dx = -ax * s12 - ay * c12
    dy = ax * c12 - ay * s12
    row0 = np.stack([-l1 * np.sin(a1) + dx, dx], axis=-1)
    row1 = np.stack([l1 * np.cos(a1) + dy, dy], axis=-1)
    return np.stack([row0, row1], axis=-2)


def theoretical_jc(l2: float, stick: float, angle: float = 0.0) -> FloatArray:
    """The constant ``J_c = J_h^-1 J_s`` of a stick collinear with the distal link.

    ``J_c = [[1, 0], [k - 1, k]]`` with ``k = (l2 + stick) / l2``, independent of posture and of
    ``l1``.

    Args:
        l2: Distal link length (hand distance along the distal link) [m].
        stick: Stick length beyond the hand [m], > 0.
        angle: Stick angle from the distal link's axis [rad]. Only 0 is accepted.

    Returns:
        ``J_c``, shape (2, 2), dimensionless.

    Raises:
        ConfigError: For a non-positive length, or for an angled stick, whose ``J_c`` depends on
            the elbow angle (use :func:`jc_at` for it).
    """
    l2, stick = _positive("l2", l2), _positive("stick", stick)
    if abs(float(angle)) > 1e-9:
        raise ConfigError(
            f"stick angle={float(angle):.4g} rad: J_c is constant only for a stick collinear with "
            "the distal link (angle 0); use jc_at(theta, ...) for the posture-dependent J_c"
        )
    k = (l2 + stick) / l2
    return np.array([[1.0, 0.0], [k - 1.0, k]])


def jc_at(theta: ArrayLike, l1: float, l2: float, stick: float, angle: float = 0.0) -> FloatArray:
    """Posture-dependent ``J_c(theta) = J_h^-1(theta) J_s(theta)`` for any stick angle.

    For ``angle == 0`` it equals :func:`theoretical_jc` at every non-singular posture.

    Args:
        theta: Joint angles [rad], shape (2,) or (..., 2); singular postures (``sin theta2 = 0``)
            give non-finite entries.
        l1: Proximal link length [m].
        l2: Distal link length [m].
        stick: Hand-to-tip distance [m].
        angle: Stick angle from the distal link's axis [rad].

    Returns:
        ``J_c``, shape (..., 2, 2).
    """
    jh = jacobian(theta, l1, l2)
    js = tool_jacobian(theta, l1, l2, stick, angle)
    out = np.full(js.shape, np.nan)
    ok = np.abs(np.linalg.det(jh)) > 1e-12
    if np.any(ok):
        out[ok] = np.linalg.solve(jh[ok], js[ok])
    return out


def reachable(r: ArrayLike, l1: float, l2: float) -> NDArray[np.bool_]:
    """Whether points are inside the annulus ``|l1 - l2| <= |r| <= l1 + l2`` (joint limits ignored).

    Args:
        r: Points [m], shape (2,) or (..., 2).
        l1: Proximal link length [m].
        l2: Distance of the point along the distal link [m].

    Returns:
        Boolean array of shape (...).
    """
    p = np.asarray(r, dtype=float)
    l1, l2 = _positive("l1", l1), _positive("l2", l2)
    rho = np.hypot(p[..., 0], p[..., 1])
    eps = 1e-12
    return (rho <= l1 + l2 + eps) & (rho >= abs(l1 - l2) - eps)


def inverse(r: ArrayLike, l1: float, l2: float, elbow: int = 1) -> FloatArray:
    """Joint angles that put the point at distance ``l2`` along the distal link at ``r``.

    Args:
        r: Target points [m], shape (2,) or (..., 2).
        l1: Proximal link length [m].
        l2: Distance of the point along the distal link [m] (``l2 + stick`` for a collinear stick).
        elbow: ``+1`` for the solution with ``theta2 >= 0`` (elbow bent counter-clockwise),
            ``-1`` for ``theta2 <= 0``.

    Returns:
        Joint angles [rad], shape (..., 2), ``theta1`` in [-pi, pi), ``theta2`` in [-pi, pi];
        NaN where the point is out of reach.

    Raises:
        InputError: If ``elbow`` is not +1 or -1.
    """
    if elbow not in (1, -1):
        raise InputError(f"elbow={elbow!r}: expected +1 (theta2 >= 0) or -1 (theta2 <= 0)")
    p = np.asarray(r, dtype=float)
    if p.shape[-1:] != (2,):
        raise InputError(f"r has shape {p.shape}; expected (2,) or (N, 2) positions [m]")
    l1, l2 = _positive("l1", l1), _positive("l2", l2)
    x, y = p[..., 0], p[..., 1]
    c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    ok = (c2 >= -1.0 - 1e-12) & (c2 <= 1.0 + 1e-12)
    c2 = np.clip(c2, -1.0, 1.0)
    th2 = elbow * np.arccos(c2)
    th1 = np.arctan2(y, x) - np.arctan2(l2 * np.sin(th2), l1 + l2 * np.cos(th2))
    th1 = (th1 + np.pi) % (2.0 * np.pi) - np.pi
    out = np.stack([th1, th2], axis=-1)
    return np.where(ok[..., None], out, np.nan)
