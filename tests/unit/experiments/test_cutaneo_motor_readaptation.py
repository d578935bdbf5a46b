"""Re-adaptation per damage: counted against each curve's own rate before the damage."""

from __future__ import annotations

import numpy as np

from bodyschema.experiments.cutaneo_motor.damage import readaptation_movements


def _curve(correct: list[list[float]], before: list[float]) -> dict[str, np.ndarray]:
    c = np.array(correct)
    return {"iteration": 100 * np.arange(len(c)), "errors": 1.0 - c, "correct_before": np.array(before)}


def test_recovery_is_the_first_point_where_every_dof_is_back() -> None:
    """On synthetic curves: the first evaluation at which every degree of freedom reaches 95 % of its
    own rate before; a curve that never gets there is None; a higher rate before asks for more."""
    rising = [[0.0, 0.0, 0.8], [0.80, 0.85, 0.8], [0.90, 0.86, 0.8], [0.95, 0.90, 0.85]]
    curves = {
        "easy": _curve(rising, [0.9, 0.9, 0.84]),
        "hard": _curve(rising, [0.99, 0.9, 0.84]),
        "never": _curve(rising, [1.0, 1.0, 1.0]),
    }
    moves = readaptation_movements(curves, 0.95)
    assert moves == {"easy": 200, "hard": 300, "never": None}
