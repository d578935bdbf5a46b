"""Tactile features of the cutaneo-motor paper, eqs. (1)-(2), on synthetic patterns."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bodyschema.errors import InputError
from bodyschema.perception.tactile_features import (
    ArrayFeatures,
    feature_change,
    pattern_distance,
    pattern_features,
)
from bodyschema.sensors.tactile_array import ArtsLayout

X = np.arange(16) * 1.5e-3  # a uniform synthetic layout, m
Y = np.arange(16) * 2.0e-3


def blob(ci: float, cj: float, amp: float = 1.0, width: float = 1.5) -> np.ndarray:
    i, j = np.meshgrid(np.arange(16), np.arange(16), indexing="ij")
    return amp * np.exp(-((i - ci) ** 2 + (j - cj) ** 2) / (2 * width**2))


@given(di=st.integers(-3, 3), dj=st.integers(-3, 3))
@settings(max_examples=25, deadline=None)
def test_shifted_blob_shifts_centroid_by_the_same_amount(di: int, dj: int) -> None:
    """Shifting a blob by (di, dj) sites moves the centroid by exactly (di dx, dj dy)."""
    a = pattern_features(blob(7.0, 7.5, width=1.0), X, Y)
    b = pattern_features(blob(7.0 + di, 7.5 + dj, width=1.0), X, Y)
    ch = feature_change(a, b)
    assert ch is not None
    assert ch.dx == pytest.approx(di * 1.5e-3, abs=2e-6)
    assert ch.dy == pytest.approx(dj * 2.0e-3, abs=2e-6)
    assert ch.dp == pytest.approx(0.0, abs=1e-4)


@given(scale=st.floats(0.1, 10.0))
@settings(max_examples=25, deadline=None)
def test_scaled_pattern_changes_intensity_by_log_scale(scale: float) -> None:
    """Scaling a pattern by s gives p = log s (eq. 2) and leaves the centroid in place."""
    a = pattern_features(blob(6.0, 9.0), X, Y)
    ch = feature_change(a, pattern_features(scale * blob(6.0, 9.0), X, Y))
    assert ch is not None
    assert ch.dp == pytest.approx(math.log(scale), abs=1e-9)
    assert abs(ch.dx) < 1e-12 and abs(ch.dy) < 1e-12


def test_intensity_of_t_plus_1_sums_t_plus_1() -> None:
    """Eq. (1) misprint: p_{t+1} must sum T_{t+1}, so a doubled pattern gives p = log 2, not 0."""
    ch = feature_change(pattern_features(blob(8, 8), X, Y), pattern_features(2 * blob(8, 8), X, Y))
    assert ch is not None and ch.dp == pytest.approx(math.log(2.0))


def test_no_contact_is_a_defined_result_not_nan() -> None:
    """An all-zero pattern (or one below the noise floor) has no features: None, never NaN."""
    assert pattern_features(np.zeros((16, 16)), X, Y) is None
    assert pattern_features(np.full((16, 16), 0.01), X, Y, floor=0.02) is None
    assert feature_change(None, pattern_features(blob(8, 8), X, Y)) is None


@pytest.mark.parametrize(
    "bad",
    [np.full((16, 16), np.nan), -np.ones((16, 16)), np.ones((15, 16))],
    ids=["nan", "negative", "shape"],
)
def test_bad_patterns_raise_input_error(bad: np.ndarray) -> None:
    """A NaN, negative or misshapen pattern is refused with an InputError."""
    with pytest.raises(InputError):
        pattern_features(bad, X, Y)


def test_area_weights_make_intensity_independent_of_site_density() -> None:
    """With cell-area weights, the same pressure seen on dense or sparse sites has the same intensity."""
    lay = ArtsLayout()
    xs, ys = lay.grid()
    areas = lay.cell_areas()
    w = areas / areas.mean()

    def pressure_at(cx: float) -> np.ndarray:  # a broad pressure bump sampled at the sites
        return np.exp(-((xs - cx) ** 2 + ys**2) / (2 * 0.004**2))

    centre = pattern_features(pressure_at(0.0), lay.x, lay.y, weights=w)
    side = pattern_features(pressure_at(0.006), lay.x, lay.y, weights=w)
    plain_c = pattern_features(pressure_at(0.0), lay.x, lay.y)
    plain_s = pattern_features(pressure_at(0.006), lay.x, lay.y)
    assert centre is not None and side is not None and plain_c is not None and plain_s is not None
    assert abs(math.log(side.intensity / centre.intensity)) < 0.05
    assert abs(math.log(plain_s.intensity / plain_c.intensity)) > 0.2
    assert side.xc == pytest.approx(0.006, abs=3e-4)


def test_array_features_are_eq1_with_the_arrays_layout_floor_and_weights() -> None:
    """ArrayFeatures(layout, floor) gives pattern_features with the nominal site positions, the
    floor and cell-area weights; without weights, the plain sums."""
    lay = ArtsLayout()
    pat = blob(5.0, 9.0) + 0.01
    areas = lay.cell_areas()
    expected = pattern_features(pat, lay.x, lay.y, floor=0.02, weights=areas / areas.mean())
    assert ArrayFeatures(lay, floor=0.02)(pat) == expected
    assert ArrayFeatures(lay, floor=0.02, area_weighted=False)(pat) == pattern_features(
        pat, lay.x, lay.y, 0.02
    )
    assert ArrayFeatures(lay, floor=0.02)(np.full((16, 16), 0.015)) is None


def test_pattern_distance_is_a_metric_on_patterns() -> None:
    """Zero for a pattern and itself, symmetric, and the Euclidean norm of the difference."""
    a, b = blob(5.0, 5.0), blob(9.0, 6.0)
    assert pattern_distance(a, a) == 0.0
    assert pattern_distance(a, b) == pattern_distance(b, a) == pytest.approx(np.sqrt(((a - b) ** 2).sum()))
