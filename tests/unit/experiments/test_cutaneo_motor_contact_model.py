"""The pad's contact against the thin-layer (Winkler) contact formulas (grading.contact_model_errors)."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.experiments.cutaneo_motor.grading import contact_model_errors, thin_layer_contact

GU = np.arange(-0.016, 0.016 + 1e-12, 0.0002)
GV = np.arange(-0.0165, 0.0165 + 1e-12, 0.0002)
K = 2.5e8  # Pa/m
PAD = (0.025, 0.060)


def _press(radius: float, delta: float) -> tuple[np.ndarray, float]:
    uu, vv = np.meshgrid(GU, GV)
    r_v = 1.0 / (1.0 / radius + 1.0 / PAD[1])
    pen = np.maximum(delta - uu**2 / (2 * PAD[0]) - vv**2 / (2 * r_v), 0.0)
    return pen, float(K * pen.sum() * 0.0002**2)


def test_the_formulas_invert_the_force_they_predict() -> None:
    a_u, a_v, p0 = thin_layer_contact(13.0, K, 0.025, 0.015)
    delta = p0 / K
    assert a_u == pytest.approx(np.sqrt(2 * 0.025 * delta)) and a_v == pytest.approx(
        np.sqrt(2 * 0.015 * delta)
    )
    assert np.pi * K * delta**2 * np.sqrt(0.025 * 0.015) == pytest.approx(13.0)


def test_a_winkler_press_matches_the_theory_and_a_wrong_radius_does_not() -> None:
    presses = {"fields": [], "radii": [], "forces": []}
    for radius in (0.011, 0.02, 0.029):
        pen, force = _press(radius, 8e-4)
        presses["fields"].append(pen)
        presses["radii"].append(radius)
        presses["forces"].append(force)
    good = contact_model_errors(presses, GU, GV, K, PAD)
    assert good["width"] < 0.02 and good["peak_pressure"] < 0.02
    presses["radii"] = [2 * r for r in presses["radii"]]  # the check can fail
    bad = contact_model_errors(presses, GU, GV, K, PAD)
    assert bad["width"] > 0.1
