"""The visual signals of the tool-use memory: a seen point's distance to the target, its approach direction.

The spatio-temporal memory (paper section 4.2, Fig. 7) sees a visual point only through two
signals: ``d[t]``, the distance between the point (the hand, or the stick's tip) and the target,
and ``phi[t]``, the approach direction, "the angle between the line connecting [the point and the
target] and a horizontal line parallel to the torso" (Fig. 6).  Both come from the marker
positions the camera reports (:mod:`~bodyschema.perception.markers`), in the body frame (x parallel
to the torso, y forward); nothing here knows the simulator.

Example:
    >>> import numpy as np
    >>> float(approach_direction(np.array([0.0, 0.0]), np.array([0.0, 0.1])))
    90.0
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["approach_direction", "distance_and_direction", "nearest_on_bar"]


def approach_direction(effector_xy: ArrayLike, target_xy: ArrayLike) -> NDArray[np.float64]:
    """Approach direction phi (Fig. 6): angle of the line effector -> target from +x, in [0, 360) deg.

    Args:
        effector_xy: Effector positions, shape (2,) or (N, 2), m.
        target_xy: Target positions, same shape or (2,), m.

    Returns:
        phi in degrees, shape () or (N,); NaN where a position is NaN.
    """
    d = np.asarray(target_xy, dtype=float) - np.asarray(effector_xy, dtype=float)
    return np.asarray(np.degrees(np.arctan2(d[..., 1], d[..., 0])) % 360.0, dtype=np.float64)


def distance_and_direction(
    point: np.ndarray, target: np.ndarray
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The memory's visual signals of one seen point: ``d[t]`` and ``phi[t]``.

    Args:
        point: Seen positions of the point, shape (T, 2), m (NaN where unseen).
        target: Seen positions of the target, shape (T, 2), m.

    Returns:
        ``(d, phi)``: distance point -> target, shape (T,), m, and approach direction, shape (T,),
        rad in [0, 2 pi); NaN where either position is NaN.
    """
    d = np.linalg.norm(target - point, axis=1)
    phi = np.radians(approach_direction(point, target))
    return d, phi


def nearest_on_bar(centre: np.ndarray, half: np.ndarray, target: np.ndarray) -> NDArray[np.float64]:
    """The point of a seen bar nearest the target: the seen point of a tool whose end is a bar.

    A rake's head touches with any part of its crossbar; the camera sees the crossbar as a bar
    (:meth:`~bodyschema.perception.markers.MarkerTracker.bar`), and the point of it that approaches
    the target is the one nearest it.

    Args:
        centre: Seen centres of the bar, shape (T, 2), m (NaN where unseen).
        half: Vectors from the centre to one end, shape (T, 2), m (zero: a point).
        target: Seen positions of the target, shape (T, 2), m.

    Returns:
        The nearest points, shape (T, 2), m; NaN where the centre, half or target is NaN.
    """
    c, h, q = (np.asarray(a, dtype=float) for a in (centre, half, target))
    hh = np.sum(h * h, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(hh > 0, np.sum((q - c) * h, axis=1) / np.where(hh > 0, hh, 1.0), 0.0)
    s = np.clip(s, -1.0, 1.0)
    out = c + s[:, None] * h
    out[~np.all(np.isfinite(np.c_[c, h, q]), axis=1)] = np.nan
    return out
