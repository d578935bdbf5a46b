"""The ARTS tactile array (paper Fig. 8): layout, elastic-foundation pressure and array effects."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bodyschema.errors import ConfigError, InputError, SensorError
from bodyschema.perception.tactile_features import pattern_features
from bodyschema.sensors.tactile_array import (
    ArtsLayout,
    TactileArray,
    TactileArrayConfig,
    fit_modulus,
    gap_profile,
)

GU = np.arange(-0.016, 0.016 + 1e-12, 0.0005)
GV = np.arange(-0.0165, 0.0165 + 1e-12, 0.0005)


def paraboloid_field(delta0: float, r1: float, r2: float, cu: float = 0.0, cv: float = 0.0) -> np.ndarray:
    """Penetration of a paraboloid gap u^2/2R1 + v^2/2R2 pressed delta0 deep, shape (nv, nu)."""
    uu, vv = np.meshgrid(GU, GV)
    return np.maximum(delta0 - (uu - cu) ** 2 / (2 * r1) - (vv - cv) ** 2 / (2 * r2), 0.0)


def array(**kw: float) -> TactileArray:
    return TactileArray(GU, GV, TactileArrayConfig(**kw), np.random.default_rng(0))


def test_layout_matches_the_paper() -> None:
    """16 x 16 sites over 2.92 x 3.07 cm; cell diagonal 1.8 mm in the fovea, 4.4 mm at the edge."""
    lay = ArtsLayout()
    for pos, extent in ((lay.x, 0.0292), (lay.y, 0.0307)):
        assert len(pos) == 16
        assert pos[-1] - pos[0] == pytest.approx(extent, abs=1e-9)
        gaps = np.diff(pos)
        assert gaps[7] * math.sqrt(2) == pytest.approx(0.0018, abs=1e-9)
        assert gaps[0] * math.sqrt(2) == pytest.approx(0.0044, abs=1e-9)
        assert np.all(np.diff(gaps[:8]) <= 1e-12) and np.all(np.diff(gaps[7:]) >= -1e-12)


def test_impossible_layout_is_refused() -> None:
    """Gaps of 1.8-4.4 mm cannot fit 15 into 29.2 mm: the layout says so instead of distorting."""
    with pytest.raises(ConfigError):
        gap_profile(0.0292, 0.0018, 0.0044)


def test_pressure_integral_is_the_elastic_foundation_force() -> None:
    """Winkler foundation pressed by a paraboloid: integral of p = k pi delta^2 sqrt(R1 R2)."""
    k = 2.0e8
    arr = array(nominal_modulus=k)
    pen = paraboloid_field(0.001, 0.025, 0.015)
    expected = k * math.pi * 0.001**2 * math.sqrt(0.025 * 0.015)
    assert arr.total_force(pen) == pytest.approx(expected, rel=0.01)


def test_frame_is_bounded_and_saturates() -> None:
    """Frames lie in [0, 1]; doubling a deep press raises the frame by less than double (saturation)."""
    arr = array(noise_std=0.0, gain_std=0.0, prefilter_sigma=0.0)
    f1 = arr.frame(paraboloid_field(0.001, 0.025, 0.02))
    f2 = arr.frame(paraboloid_field(0.002, 0.025, 0.02))
    assert f1.shape == (16, 16) and f1.min() >= 0 and f2.max() <= 1
    assert f2.max() < 2 * f1.max()


def test_no_contact_gives_a_zero_frame_and_no_features() -> None:
    """Without penetration the noiseless frame is zero and the features say 'no contact'."""
    arr = array(noise_std=0.0)
    fr = arr.frame(np.zeros((len(GV), len(GU))))
    assert np.all(fr == 0)
    assert pattern_features(fr, arr.layout.x, arr.layout.y) is None


def test_dead_sites_read_zero_and_grow_monotonically() -> None:
    """A dead fraction silences that share of sites; a larger fraction keeps the earlier ones dead."""
    arr = array(noise_std=0.0, prefilter_sigma=0.0)
    arr.damage(dead_fraction=0.1)
    dead10 = arr.dead.copy()
    assert dead10.sum() == round(0.1 * 256)
    fr = arr.frame(paraboloid_field(0.003, 0.05, 0.05))
    assert np.all(fr[dead10] == 0)
    arr.damage(dead_fraction=0.3)
    assert np.all(arr.dead[dead10])


def test_rotated_mounting_flips_the_centroid() -> None:
    """An array remounted by 180 degrees sees a contact at +x at -x (the robot keeps its old layout)."""
    arr = array(noise_std=0.0)
    pen = paraboloid_field(0.001, 0.025, 0.02, cu=0.004, cv=-0.003)
    a = pattern_features(arr.frame(pen), arr.layout.x, arr.layout.y)
    arr.damage(mount_rotation_deg=180.0)
    b = pattern_features(arr.frame(pen), arr.layout.x, arr.layout.y)
    assert a is not None and b is not None
    assert a.xc > 0.003 and b.xc < -0.003 and a.yc < -0.002 and b.yc > 0.002


def test_bad_fields_are_refused() -> None:
    """A field of the wrong shape is an InputError; a NaN in it is a SensorError naming the sensor."""
    arr = array()
    with pytest.raises(InputError):
        arr.frame(np.zeros((3, 3)))
    bad = np.zeros((len(GV), len(GU)))
    bad[5, 5] = np.nan
    with pytest.raises(SensorError, match="tactile_array"):
        arr.frame(bad)


def test_same_generator_same_frames() -> None:
    """Gains, dead sites and noise come only from the generator passed in."""
    pen = paraboloid_field(0.001, 0.025, 0.02)
    a = TactileArray(GU, GV, TactileArrayConfig(), np.random.default_rng(4)).frame(pen)
    b = TactileArray(GU, GV, TactileArrayConfig(), np.random.default_rng(4)).frame(pen)
    assert np.array_equal(a, b)


def test_calibration_fit_recovers_the_modulus_of_noisy_presses() -> None:
    """F = k V through the origin: the least-squares k of presses with 1 % force noise is within 1 %
    of the true one; mismatched or empty calibrations are refused."""
    rng = np.random.default_rng(5)
    k = 2.5e8
    volumes = rng.uniform(1e-8, 8e-8, 20)
    forces = k * volumes * (1 + 0.01 * rng.standard_normal(20))
    assert fit_modulus(volumes, forces) == pytest.approx(k, rel=0.01)
    with pytest.raises(InputError):
        fit_modulus(volumes[:3], forces)
    with pytest.raises(InputError):
        fit_modulus(np.zeros(3), np.ones(3))


def test_calibration_moves_the_pressure_integral_from_nominal_to_calibrated() -> None:
    """An array starts at its nominal modulus; overlap_volume x calibrated modulus is its force."""
    arr = array(noise_std=0.0)
    pen = paraboloid_field(0.001, 0.025, 0.015)
    assert arr.modulus == TactileArrayConfig().nominal_modulus
    nominal = arr.total_force(pen)
    arr.calibrate(2.5e8)
    assert arr.total_force(pen) == pytest.approx(nominal * 2.5e8 / arr.config.nominal_modulus)
    assert arr.total_force(pen) == pytest.approx(2.5e8 * arr.overlap_volume(pen))
    with pytest.raises(ConfigError):
        arr.calibrate(-1.0)


def test_another_array_keeps_the_calibration_but_not_the_gains() -> None:
    """another(rng, ...) is an array of the same make and calibration with its own imperfections:
    the same pressure integral, a different frame; the changed setting is applied and checked."""
    arr = array()
    arr.calibrate(2.4e8)
    pen = paraboloid_field(0.001, 0.025, 0.02)
    other = arr.another(np.random.default_rng(9), noise_std=0.04)
    assert other.modulus == arr.modulus and other.config.noise_std == 0.04
    assert other.total_force(pen) == arr.total_force(pen)
    assert not np.array_equal(other.gain, arr.gain)
    with pytest.raises(ConfigError, match="noise_std"):
        arr.another(np.random.default_rng(9), noise_std=0.9)


def test_expected_frame_is_the_mean_of_noisy_frames_and_reads_nothing() -> None:
    """The noise-free frame (for grading a change's size) is what many noisy frames average to."""
    arr = array(noise_std=0.02)
    pen = paraboloid_field(6e-4, 0.02, 0.05)
    expected = arr.expected_frame(pen)
    assert arr.frames_read == 0
    mean = arr.frames(pen, 400).mean(axis=0)
    assert np.max(np.abs(mean - expected)) < 0.01
    assert np.max(np.abs(arr.frame(pen) - expected)) > 0.01
