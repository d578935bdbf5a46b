"""The typed records the tool-use protocol's steps return (made by :mod:`.protocol`, read by :mod:`.metrics`).

Fields marked *graded* were filled by :mod:`.grading` from the simulator's truth; nothing in the
protocol reads them back.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bodyschema.behaviour.hit_judge import Judged
from bodyschema.behaviour.reaching import Decision
from bodyschema.models.posture_jacobian import PostureJacobian

__all__ = [
    "HandReach",
    "HandLearning",
    "Swinging",
    "DelayTrial",
    "CrossedTrial",
    "ControllerLearning",
    "TestReach",
]


@dataclass
class HandReach:
    """One bare-hand reach: the memory's streams, whether it stored them, and its grade."""

    phi_deg: float
    t: np.ndarray
    d: np.ndarray
    phi: np.ndarray
    touch: np.ndarray
    stored: bool
    touched: bool  # graded: the fingertip touched the target


@dataclass
class HandLearning:
    """Step 1's record: the reaches planned and those executed."""

    planned: int
    reaches: list[HandReach] = field(default_factory=list)


@dataclass
class Swinging:
    """Step 2's record: where the swing was set up, when it started, and every judged hit."""

    target: np.ndarray
    centre: np.ndarray
    start_s: float
    times: list[float]
    judged: list[Judged]
    at_tip: list[bool] = field(default_factory=list)  # graded: each judged hit's contact was at the tip

    @property
    def incorporated(self) -> bool:
        """Whether a hit was attributed to the stick's tip: the stick joins the body schema."""
        return any(dec.source == "stick_tip" for _, dec, _ in self.judged)


@dataclass
class DelayTrial:
    """One injected delay: each judged hit's decision (stick tip or not) and grade (tip or shaft)."""

    delay_s: float
    to_tip: list[bool]
    at_tip: list[bool]  # graded: the physical contact was at the stick's tip
    by_direction: list[bool] = field(default_factory=list)  # the GNN's direction alone rejected it
    details: list[Any] = field(default_factory=list)  # each hit's CandidateScore of the stick tip (or None)


@dataclass
class CrossedTrial:
    """The swing with the switch wires crossed: each judged hit's decision, and whether the GNN's
    recalled direction alone rejected it (the distance tests accepted it)."""

    to_tip: list[bool]
    by_direction: list[bool]


@dataclass
class ControllerLearning:
    """Step 3's record: the learned J_c, the learning errors per episode, the first episode's paths.

    ``jc`` is the constant perceptron's (the paper's); ``model`` the posture-dependent ``J_c(theta)``
    learned from the same pairs for a tool other than the straight stick (``None`` for it), which the
    robot then reaches with; ``errors`` are those of the one it reaches with.
    """

    jc: np.ndarray
    errors: list[np.ndarray]
    hand: np.ndarray
    tip: np.ndarray
    model: PostureJacobian | None = None


@dataclass
class TestReach:
    """One test target: the robot's decision, the executed reach and its grade."""

    target: np.ndarray
    zone: str  # the true zone (the experimenter's)
    seen: bool  # the camera saw the target
    decision: Decision
    choice: str  # "hand", "stick" or "none"
    record: dict[str, Any] | None
    success: bool  # graded: the chosen effector touched the target (any part of the stick)
    tip_touched: bool = False  # graded: the stick's last centimetre touched the target
    stick_contacts: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # graded, (N, 2) m
    contact_at_tip: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))  # graded, (N,)
    margin_m: float = float("nan")  # graded: distance to the nearest zone boundary, m
