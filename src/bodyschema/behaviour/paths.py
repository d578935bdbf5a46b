"""Reach paths and the postures they start from (tool-use paper, section 5 and Fig. 6).

"To generate the reaching movements, we use quadratic Bezier curves describing the path connecting
hand and target. The hand reaches the target by approaching it from four different directions
(phi[t_c] = 60, 90, 240, 270 deg)."  :func:`bezier_path` is that curve: from the effector's seen
position ``P0`` to the target ``P2``, with its end tangent along the approach direction ``phi``
(the control point is ``P1 = P2 - c (cos phi, sin phi)``, ``c = control_fraction * |P2 - P0|``).

The other functions place a reach: :func:`approach_start` is a start point from which a curve
arrives along ``phi`` without grazing the target, :func:`start_posture` the joint angles that put a
point along the forearm there (within the joint limits), :func:`find_start` a start whose arm
stays clear of the target.  They use the hand's a-priori kinematics; with ``l_eff = l2 + stick``
they serve the experimenter, who knows the stick (the robot itself never needs its length).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from bodyschema.errors import InputError
from bodyschema.models import kinematics

__all__ = [
    "PAPER_PHIS_DEG",
    "bezier_path",
    "path_length",
    "approach_start",
    "start_posture",
    "arm_clearance",
    "find_start",
]

PAPER_PHIS_DEG: tuple[float, ...] = (60.0, 90.0, 240.0, 270.0)
"""The paper's four approach directions phi[t_c], deg."""


def bezier_path(
    start: ArrayLike,
    target: ArrayLike,
    phi_deg: float,
    *,
    n: int,
    control_fraction: float,
    min_control_m: float,
) -> np.ndarray:
    """Quadratic Bezier curve from ``start`` to ``target`` arriving along direction ``phi``.

    Args:
        start: P0, shape (2,), m.
        target: P2, shape (2,), m.
        phi_deg: Approach direction at arrival, deg.
        n: Number of segments (the curve has ``n + 1`` points).
        control_fraction: ``|P2 - P1| / |P2 - P0|``.
        min_control_m: Smallest ``|P2 - P1|``, m: keeps the last few centimetres of the curve
            (where the effector meets the target's surface) close to the direction ``phi``.

    Returns:
        Points ``B(s)`` for ``s = 0, 1/n, ..., 1``, shape (n + 1, 2), m.

    Raises:
        InputError: If ``start`` or ``target`` is not a finite (x, y).
    """
    p0 = np.asarray(start, dtype=float)
    p2 = np.asarray(target, dtype=float)
    if p0.shape != (2,) or p2.shape != (2,) or not np.all(np.isfinite(np.r_[p0, p2])):
        raise InputError(f"start {start!r} / target {target!r}: expected finite (x, y) in m")
    u = np.array([np.cos(np.radians(phi_deg)), np.sin(np.radians(phi_deg))])
    p1 = p2 - max(control_fraction * np.linalg.norm(p2 - p0), min_control_m) * u
    s = np.linspace(0.0, 1.0, n + 1)[:, None]
    return (1 - s) ** 2 * p0 + 2 * (1 - s) * s * p1 + s**2 * p2


def path_length(path: np.ndarray) -> float:
    """Length of a polyline, shape (N, 2), m."""
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))


def approach_start(target_xy: ArrayLike, phi_deg: float, distance: float, offset_deg: float) -> np.ndarray:
    """A start point from which a Bezier reach arrives along ``phi`` without grazing the target.

    The point lies ``distance`` from the target on the side the approach comes from, turned by
    ``offset_deg`` so that the curve bends (a quadratic Bezier from a point exactly behind the
    target is a straight line).

    Args:
        target_xy: Target, shape (2,), m.
        phi_deg: Approach direction, deg.
        distance: Start-target distance, m.
        offset_deg: Turn of the start point about the target, deg.

    Returns:
        The start point, shape (2,), m.
    """
    a = np.radians(phi_deg + 180.0 + offset_deg)
    return np.asarray(target_xy, dtype=float) + distance * np.array([np.cos(a), np.sin(a)])


def start_posture(
    l1: float,
    l2: float,
    start_xy: ArrayLike,
    limits: np.ndarray,
) -> np.ndarray | None:
    """Joint angles putting the point at ``l2`` along the forearm at ``start_xy``, within limits.

    Args:
        l1: Upper-arm length, m.
        l2: Distance of the point along the forearm, m (``l2 + stick`` for the stick's tip).
        start_xy: The point's wanted position, shape (2,), m.
        limits: Joint limits, shape (2, 2), rad.

    Returns:
        ``theta``, shape (2,), rad, or ``None`` if the point is out of reach or outside the limits.
    """
    lim = np.asarray(limits, dtype=float)
    for elbow in (1, -1):
        th = kinematics.inverse(np.asarray(start_xy, dtype=float), l1, l2, elbow=elbow)
        if not np.all(np.isfinite(th)):
            return None
        for cand in (th, th + np.array([2 * np.pi, 0.0]), th - np.array([2 * np.pi, 0.0])):
            if np.all(cand >= lim[:, 0]) and np.all(cand <= lim[:, 1]):
                return cand
    return None


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def arm_clearance(theta: ArrayLike, l1: float, l_eff: float, point: ArrayLike) -> float:
    """Distance from ``point`` to the arm's centre lines (upper arm, and forearm out to ``l_eff``), m.

    Args:
        theta: Joint angles, shape (2,), rad.
        l1: Upper-arm length, m.
        l_eff: Length along the forearm to the effector (``l2``, or ``l2 + stick``), m.
        point: A table point, shape (2,), m.
    """
    th = np.asarray(theta, dtype=float)
    p = np.asarray(point, dtype=float)
    elbow = l1 * np.array([np.cos(th[0]), np.sin(th[0])])
    tip = elbow + l_eff * np.array([np.cos(th[0] + th[1]), np.sin(th[0] + th[1])])
    return min(_segment_distance(p, np.zeros(2), elbow), _segment_distance(p, elbow, tip))


def find_start(
    l1: float,
    l_eff: float,
    target_xy: ArrayLike,
    phi_deg: float,
    limits: np.ndarray,
    *,
    distance: float = 0.06,
    clearance: float = 0.04,
    offsets_deg: Sequence[float] = (25.0, -25.0, 45.0, -45.0, 0.0),
) -> tuple[np.ndarray, np.ndarray] | None:
    """A start point and posture for a reach along ``phi`` with the arm clear of the target.

    Tries :func:`approach_start` with each offset in turn and keeps the first whose posture is
    within the joint limits and whose links (out to the effector) pass at least ``clearance`` from
    the target's centre.

    Args:
        l1: Upper-arm length, m.
        l_eff: Distance of the effector along the forearm, m.
        target_xy: Target, shape (2,), m.
        phi_deg: Approach direction, deg.
        limits: Joint limits, shape (2, 2), rad.
        distance: Start-target distance, m.
        clearance: Smallest distance of the arm's links from the target's centre, m.
        offsets_deg: Turns of the start point about the target tried in order, deg.

    Returns:
        ``(start_xy (2,) m, theta (2,) rad)``, or ``None`` if no offset works.
    """
    for off in offsets_deg:
        start = approach_start(target_xy, phi_deg, distance, off)
        th = start_posture(l1, l_eff, start, limits)
        if th is not None and arm_clearance(th, l1, l_eff, target_xy) >= clearance:
            return start, th
    return None
