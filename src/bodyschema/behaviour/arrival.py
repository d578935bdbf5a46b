"""How a held tool arrives at a target: end first, or shaft first (tool-use paper, sec. 5, beyond it).

A tool touches with its working end only if nothing of it is further forward along the arrival:
moving along ``u``, every point ``p`` of the tool must lie behind the end, ``u . (end - p) >= 0``
(then the end is the first to meet a round target the path aims at).  For a tool whose parts run
from the hand to the end (a straight stick, a rake's shaft, a bent stick's two halves), the line
from the hand to the end lies inside that cone of directions, as central as the robot can know it:
for a bent stick of two equal halves turned by ``b``, arrivals within ``90 deg - b / 2`` either
side of it keep its end in front (45 deg: +-67.5 deg).

The robot reads the line from what it knows, never from the tool's geometry: the elbow column of
the tool's learned Jacobian ``J_s = J_h J_c`` is the elbow-to-end vector turned by 90 deg, the
elbow column of its own ``J_h`` the elbow-to-hand vector; their difference is the hand-to-end
vector turned by 90 deg (:func:`end_line`).  Without the hand (``hand=None``) the elbow-to-end line
is used (the rule before tools of other shapes; for a straight stick both lines coincide).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bodyschema.behaviour.effectors import Effector

__all__ = ["end_line", "arrival_direction", "end_first"]


def end_line(tool: Effector, theta: np.ndarray, hand: Effector | None = None) -> np.ndarray:
    """The line along which ``tool``'s end leads, at posture ``theta`` (rad, (2,)): shape (2,), m.

    The hand-to-end vector from the two Jacobians' elbow columns, or the elbow-to-end vector when
    ``hand`` is None (module docstring).
    """
    col = tool.jacobian(theta)[:, 1]
    if hand is not None:
        col = col - hand.jacobian(theta)[:, 1]
    return np.array([col[1], -col[0]])


def arrival_direction(predicted: np.ndarray, back_m: float = 0.02) -> np.ndarray:
    """Direction of the last ``back_m`` m of a predicted path (shape (M, 2), m): shape (2,), m (not unit)."""
    back = np.linalg.norm(predicted - predicted[-1], axis=1)
    far = np.flatnonzero(back >= back_m)
    before = predicted[far[-1]] if len(far) else predicted[0]
    return predicted[-1] - before


def end_first(plan: Any, effector: Effector, hand: Effector | None = None) -> float:
    """How squarely a plan arrives end-first: the cosine between the direction of its last 2 cm and
    :func:`end_line` at the final posture (1: straight along the line; <= 0: the shaft leads).

    ``plan`` is a :class:`~bodyschema.behaviour.reaching.PathPlan` (its ``predicted`` and ``theta``)."""
    arrive = arrival_direction(plan.predicted)
    line = end_line(effector, plan.theta[-1], hand)
    denom = float(np.linalg.norm(arrive) * np.linalg.norm(line))
    return float(arrive @ line) / denom if denom > 0 else -1.0
