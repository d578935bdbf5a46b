"""Time profiles of movements: the one interpolation helper every behaviour uses.

A movement from ``a`` to ``b`` over a normalised time ``tau`` in [0, 1] passes through
``a + s(tau) (b - a)``. :func:`min_jerk` is the minimum-jerk profile (Flash & Hogan 1985),
``s = tau^3 (10 - 15 tau + 6 tau^2)``: zero velocity and acceleration at both ends, a bell-shaped
speed; :func:`interpolate` applies it between two postures or points.
"""

from __future__ import annotations

from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["min_jerk", "interpolate"]


@overload
def min_jerk(tau: float) -> float: ...


@overload
def min_jerk(tau: np.ndarray) -> np.ndarray: ...


def min_jerk(tau: Any) -> Any:
    """The minimum-jerk profile ``s(tau) = tau^3 (10 - 15 tau + 6 tau^2)``, tau in [0, 1].

    Args:
        tau: Normalised time, a float or an array of any shape (not clipped).

    Returns:
        ``s(tau)``, of the same type and shape as ``tau``.
    """
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


def interpolate(start: ArrayLike, end: ArrayLike, tau: ArrayLike) -> np.ndarray:
    """Minimum-jerk interpolation from ``start`` to ``end``.

    Args:
        start: Start point, shape (D,).
        end: End point, shape (D,).
        tau: Normalised times, shape (T,) (or a scalar), in [0, 1].

    Returns:
        The points, shape (T, D) (or (D,) for a scalar ``tau``).
    """
    a = np.asarray(start, dtype=float)
    b = np.asarray(end, dtype=float)
    t = np.asarray(tau, dtype=float)
    s = min_jerk(t)
    if t.ndim == 0:
        return a + float(s) * (b - a)
    return a[None, :] + s[:, None] * (b - a)[None, :]
