"""The ARTS space-variant piezoresistive tactile array (paper 001, Fig. 8).

16 x 16 sensing sites (the crossings of two sets of conductive strips) over 2.92 x 3.07 cm, dense in a
central "tactile fovea" and sparser towards the periphery; 50 Hz frames; usable from about 0.1 to
20 N.  The array turns a penetration-depth field of the pad into a frame in four stages:

1. **Elastic foundation** (Winkler): the elastomer pressure at each pad point is proportional to the
   local penetration, ``p = k_w * delta`` (Pa), with foundation modulus ``k_w`` (Pa/m).  Its integral
   over the pad is the normal force the pad carries (:meth:`TactileArray.total_force`), which the
   experiment compares with the wrist force/torque sensor.
2. **Site sampling**: each site reads the pressure under it spread by the elastomer (a Gaussian of
   ``spread`` m), at the site's position on the pad (the mounting may be rotated).
3. **Piezoresistive response**: ``r = 1 - exp(-p / p_sat)`` (saturation), zero below the threshold
   pressure ``p_min``, times a fixed per-site gain (mismatch between sites), zero at dead sites, plus
   Gaussian noise, clipped to [0, 1] and quantised by an ``adc_bits`` converter.
4. **Pre-filter**: the paper's Gaussian filter against sensor noise (``prefilter_sigma`` sites).

Frames are indexed ``frame[i, j]`` with ``i`` along the finger's lateral axis x_f and ``j`` along its
major axis y_f, as the paper's eq. (1) sums ``i T(i, j)`` for x and ``j T(i, j)`` for y.

Layout: :mod:`bodyschema.sensors.arts_layout`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy import ndimage, sparse

from bodyschema.config import Config, param
from bodyschema.errors import ConfigError, InputError
from bodyschema.sensors import check_finite
from bodyschema.sensors.arts_faults import Creep, apply_crosstalk
from bodyschema.sensors.arts_layout import N_SITES, ArtsLayout, gap_profile

__all__ = [
    "ArtsLayout",
    "TactileArrayConfig",
    "TactileArray",
    "gap_profile",
    "fit_modulus",
    "FRAME_RATE_HZ",
]

FRAME_RATE_HZ = 50.0


class TactileArrayConfig(Config):
    """The ARTS array (paper Fig. 8) and its electronics: the one place their parameters and defaults live.

    The paper gives the layout and the force range; the electronics' values are ours (each field says
    why).  :class:`TactileArray` converts the units (kPa, mm) to SI once, at construction.

    Two moduli, on purpose: the elastomer's *true* Winkler modulus belongs to the pad of the body it is
    mounted on (``embodiments.fingertip_pad.PadConfig.modulus``, 2.5e8 Pa/m); ``nominal_modulus`` is
    what the array's read-out assumes before it is calibrated against a force sensor (a datasheet
    value, 20 % below the pad's), so that calibrating against the wrist force/torque sensor has an
    error to find and a run without calibration shows the cost of skipping it.
    """

    noise_std: float = param(
        0.005,
        unit="full scale",
        ge=0,
        lt=0.5,
        doc="additive Gaussian noise per site; paper silent: 0.5 % of full scale, a good FSR array",
    )
    dead_taxel_fraction: float = param(
        0.0, unit="", ge=0, lt=1, doc="fraction of sites reading zero before any damage"
    )
    gain_std: float = param(0.05, unit="", ge=0, lt=0.5, doc="per-site gain mismatch; paper silent: 5 %")
    saturation_kpa: float = param(
        200.0,
        unit="kPa",
        ge=10.0,
        le=5000.0,
        doc="pressure scale of the piezoresistive saturation 1 - exp(-p/p_sat); 10 kPa-5 MPa brackets "
        "FSR polymers (20 N over the array's 9 cm^2 is 22 kPa mean, a cone's peak some 100 kPa)",
    )
    threshold_kpa: float = param(
        2.0,
        unit="kPa",
        ge=0,
        le=100.0,
        doc="pressure below which a site is silent (0.1 N range end); at most 100 kPa, beyond which "
        "a 20 N press lights no site",
    )
    spread_mm: float = param(
        1.3,
        unit="mm",
        ge=0,
        le=5.0,
        doc="pressure spread by the elastomer cover (Gaussian s.d.): a cover of thickness t spreads a point "
        "load as Boussinesq's (1 + (r/t)^2)^-5/2 (s.d. about 0.43 t); E/t = 0.75 MPa / 3 mm gives "
        "t = 3 mm and 1.3 mm (was 0.6); at most 5 mm",
    )
    prefilter_sigma: float = param(
        0.7,
        unit="sites",
        ge=0,
        le=4.0,
        doc="the paper's Gaussian pre-filter; width not given: 0.7 sites; at most 4 (a quarter of the "
        "array: wider blurs every contact over the whole array)",
    )
    adc_bits: int = param(10, unit="bit", ge=4, le=16, doc="converter resolution; paper silent")
    nominal_modulus: float = param(
        2.0e8,
        unit="Pa/m",
        ge=1.0e7,
        le=1.0e10,
        doc="Winkler modulus the read-out assumes before calibration: a datasheet value, deliberately "
        "20 % below the pad's true one (finger.pad.modulus, 2.5e8) so that the calibration against "
        "the F/T sensor has an error to find; bounded like the pad's modulus (1e7-1e10)",
    )
    crosstalk: float = param(
        0.02,
        unit="",
        ge=0,
        le=1.0,
        doc="fraction of the passive strip grid's sneak paths the scan leaves (sensors.arts_faults); "
        "ours: 0.02, a grid scanned with the unread lines grounded keeps a few percent (paper silent); "
        "0 = ideal isolation, 1 = no mitigation",
    )
    hysteresis: float = param(
        0.1,
        unit="",
        ge=0,
        lt=1.0,
        doc="weight of the polymer's lagging state in a reading (hysteresis and creep, "
        "sensors.arts_faults.Creep); ours: 0.1, as Interlink's FSR data sheets give about +10 % "
        "hysteresis (the ARTS polymer is Interlink's); 0 = none",
    )
    creep_tau_s: float = param(
        1.0,
        unit="s",
        ge=0.02,
        le=100.0,
        doc="time constant of the polymer's creep; ours: 1 s (an FSR settles within seconds); from "
        "one frame period to 100 s",
    )
    floor: float = param(
        0.02,
        unit="full scale",
        ge=0,
        lt=0.5,
        doc="noise floor: readings up to it are noise and are subtracted before features (4 x noise_std); "
        "below half of full scale, or a firm press would read as noise",
    )


class TactileArray:
    """A 16 x 16 ARTS array attached to a pad grid.

    Besides its configuration the array has a state that calibration and damage change:
    ``modulus`` (the Winkler modulus it assumes, Pa/m; starts at ``config.nominal_modulus``),
    ``dead_fraction``, ``mount_rotation_deg`` (rotation on the pad about its normal) and ``gain_drift``
    (common multiplicative drift of all gains; 0.2 = +20 %).

    Args:
        grid_u: Pad grid coordinates across the finger, shape (nu,), m.
        grid_v: Pad grid coordinates along the finger, shape (nv,), m.
        config: Physics and electronics.
        rng: Generator for the sensor's fixed imperfections (gains, dead sites) and its noise.
        layout: Site layout.
    """

    def __init__(
        self,
        grid_u: np.ndarray,
        grid_v: np.ndarray,
        config: TactileArrayConfig,
        rng: np.random.Generator,
        layout: ArtsLayout | None = None,
    ) -> None:
        self.grid_u = np.asarray(grid_u, dtype=float)
        self.grid_v = np.asarray(grid_v, dtype=float)
        self.layout = layout or ArtsLayout()
        self.rng = rng
        self.config = config
        self.pitch = float(self.grid_u[1] - self.grid_u[0])
        self.cell_area = self.pitch * float(self.grid_v[1] - self.grid_v[0])
        self.frames_read = 0
        # the electronics in SI units
        self.spread = config.spread_mm * 1e-3
        self.p_sat = config.saturation_kpa * 1e3
        self.p_min = config.threshold_kpa * 1e3
        self._gain_base = 1.0 + config.gain_std * rng.standard_normal((N_SITES, N_SITES))
        self._dead_order = rng.permutation(N_SITES * N_SITES)
        self.modulus = float(config.nominal_modulus)
        self.dead_fraction = float(config.dead_taxel_fraction)
        self.mount_rotation_deg = 0.0
        self.gain_drift = 0.0
        self._creep = Creep(config.hysteresis, config.creep_tau_s, (N_SITES, N_SITES))
        self._last_time: float | None = None
        self._configure()

    # ------------------------------------------------------------------ set-up
    def _configure(self) -> None:
        xs, ys = self.layout.grid()
        a = math.radians(self.mount_rotation_deg)
        ca, sa = math.cos(a), math.sin(a)
        # physical positions of the sites on the pad (the robot keeps believing the nominal layout)
        self.site_u = ca * xs - sa * ys
        self.site_v = sa * xs + ca * ys
        self._weights = self._sampling_matrix(self.site_u.ravel(), self.site_v.ravel(), self.spread)
        self.gain = self._gain_base * (1.0 + self.gain_drift)
        n_dead = int(round(self.dead_fraction * N_SITES * N_SITES))
        dead = np.zeros(N_SITES * N_SITES, dtype=bool)
        dead[self._dead_order[:n_dead]] = True
        self.dead = dead.reshape(N_SITES, N_SITES)
        # the paper's Gaussian pre-filter, separable: scipy's filter (zero outside the array)
        # applied to the unit vectors gives the matrix K with filtered = K @ frame @ K.T
        eye = np.eye(N_SITES)
        sigma = max(self.config.prefilter_sigma, 1e-6)
        self._prefilter = ndimage.gaussian_filter1d(eye, sigma, axis=0, mode="constant")

    def _sampling_matrix(self, su: np.ndarray, sv: np.ndarray, spread: float) -> sparse.csr_matrix:
        """Sparse (256, nv * nu) weights: Gaussian spread of the pressure sampled at the sites."""
        nu, nv = len(self.grid_u), len(self.grid_v)
        sig = max(spread, 0.5 * self.pitch)
        rows, cols, vals = [], [], []
        for k, (u0, v0) in enumerate(zip(su, sv, strict=True)):
            iu = np.flatnonzero(np.abs(self.grid_u - u0) <= 3 * sig)
            iv = np.flatnonzero(np.abs(self.grid_v - v0) <= 3 * sig)
            if iu.size == 0 or iv.size == 0:
                raise ConfigError(
                    f"tactile site {k} at ({u0 * 1e3:.1f}, {v0 * 1e3:.1f}) mm lies off the pad grid"
                )
            wu = np.exp(-0.5 * ((self.grid_u[iu] - u0) / sig) ** 2)
            wv = np.exp(-0.5 * ((self.grid_v[iv] - v0) / sig) ** 2)
            w = np.outer(wv, wu)
            w /= w.sum()
            jj, ii = np.meshgrid(iv, iu, indexing="ij")
            rows.append(np.full(w.size, k))
            cols.append((jj * nu + ii).ravel())
            vals.append(w.ravel())
        return sparse.csr_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
            shape=(N_SITES * N_SITES, nu * nv),
        )

    def calibrate(self, foundation_modulus: float) -> None:
        """Set the foundation modulus found by calibrating against a force sensor, Pa/m.

        Raises:
            ConfigError: For a modulus that is not positive.
        """
        if not foundation_modulus > 0:
            raise ConfigError(f"foundation modulus {foundation_modulus} Pa/m: expected a positive value")
        self.modulus = float(foundation_modulus)
        self._configure()

    def damage(
        self,
        dead_fraction: float | None = None,
        mount_rotation_deg: float | None = None,
        gain_drift: float | None = None,
    ) -> None:
        """Age or damage the sensor in place (dead sites, a rotated mounting, a gain drift).

        Dead sites are taken in a fixed random order, so a larger fraction keeps the earlier ones dead.

        Raises:
            ConfigError: For a dead fraction outside [0, 1) or a drift of -100 % or less.
        """
        if dead_fraction is not None and not 0 <= dead_fraction < 1:
            raise ConfigError(f"dead_fraction={dead_fraction}: expected 0 <= fraction < 1")
        if gain_drift is not None and not gain_drift > -1:
            raise ConfigError(f"gain_drift={gain_drift}: expected a drift above -1 (-100 %)")
        if dead_fraction is not None:
            self.dead_fraction = float(dead_fraction)
        if mount_rotation_deg is not None:
            self.mount_rotation_deg = float(mount_rotation_deg)
        if gain_drift is not None:
            self.gain_drift = float(gain_drift)
        self._configure()

    def another(self, rng: np.random.Generator, **changes: Any) -> TactileArray:
        """Another array of the same make and calibration, with ``changes`` to its configuration.

        It has its own gains, dead sites and noise (from ``rng``), this array's layout and modulus, and
        no damage.  E.g. ``array.another(rng, noise_std=0.04)``: a noisier array of the same calibration.

        Raises:
            ConfigError: For an unknown field or a bad value in ``changes``.
        """
        other = TactileArray(self.grid_u, self.grid_v, self.config.replace(**changes), rng, self.layout)
        other.calibrate(self.modulus)
        return other

    @property
    def rested(self) -> bool:
        """Whether the polymer has no load history (a new array, or one just :meth:`reset_state`)."""
        return self._last_time is None

    def reset_state(self) -> None:
        """Forget the polymer's load history (a fresh episode: the array rested long)."""
        self._creep.state[:] = 0.0
        self._last_time = None

    def close(self) -> None:
        """Nothing to release (the array holds no renderer or file); lets a body attach it."""

    # ------------------------------------------------------------------ physics
    def pressure(self, penetration: np.ndarray) -> np.ndarray:
        """Elastic-foundation pressure of a penetration field, same shape, Pa."""
        pen = self._check(penetration)
        return self.modulus * np.maximum(pen, 0.0)

    def total_force(self, penetration: np.ndarray) -> float:
        """Normal force carried by the pad, N: the pressure integrated over the grid cells."""
        return float(self.pressure(penetration).sum() * self.cell_area)

    def overlap_volume(self, penetration: np.ndarray) -> float:
        """Integral of the penetration over the pad grid, m^3 (the force is modulus x volume)."""
        return float(np.asarray(penetration, dtype=float).sum() * self.cell_area)

    def site_pressure(self, penetration: np.ndarray) -> np.ndarray:
        """Pressure under each site, shape (16, 16), Pa (before the electronics)."""
        p = self.pressure(penetration).ravel()
        return (self._weights @ p).reshape(N_SITES, N_SITES)

    def _check(self, penetration: np.ndarray) -> np.ndarray:
        pen = np.asarray(penetration, dtype=float)
        if pen.shape != (len(self.grid_v), len(self.grid_u)):
            raise InputError(
                f"penetration field has shape {pen.shape}; expected "
                f"{(len(self.grid_v), len(self.grid_u))} (pad grid nv x nu)"
            )
        check_finite("tactile_array", self.frames_read, pen)
        return pen

    # ------------------------------------------------------------------ frames
    def frame(
        self, penetration: np.ndarray, *, prefilter: bool = True, time_s: float | None = None
    ) -> np.ndarray:
        """One 50 Hz frame, shape (16, 16), in [0, 1] of full scale (see the module docstring)."""
        return self.frames(penetration, 1, prefilter=prefilter, time_s=time_s)[0]

    def expected_frame(self, penetration: np.ndarray) -> np.ndarray:
        """The frame the array would read without noise and quantisation, shape (16, 16).

        The same gains, dead sites, saturation, crosstalk and pre-filter as :meth:`frame` (no creep:
        the static response); the mean of many
        frames of a still press tends to it (up to the converter's rounding).  For grading a change
        against what the sensor could have resolved; no noise is drawn and no frame is counted.
        """
        r = np.clip(self._static(penetration), 0.0, 1.0)
        if self.config.prefilter_sigma > 0:
            r = self._prefilter @ r @ self._prefilter.T
        return r

    def still_pattern(self, penetration: np.ndarray, n: int) -> np.ndarray:
        """The mean of ``n`` frames of a still press, shape (16, 16) (noise / sqrt(n))."""
        return self.frames(penetration, n).mean(axis=0)

    def frames(
        self, penetration: np.ndarray, n: int, *, prefilter: bool = True, time_s: float | None = None
    ) -> np.ndarray:
        """``n`` successive frames of a still penetration field, shape (n, 16, 16).

        The same as ``n`` calls of :meth:`frame` on that field (each frame has its own noise); the
        deterministic part is computed once.  ``time_s``: robot time of the first frame (s) of a live
        reading, which the polymer's hysteresis and creep act on; ``None`` (a recorded field sensed
        again, a synthetic field): the static response, without creep.
        """
        if n < 1:
            raise InputError(f"n={n}: read at least one frame")
        cfg = self.config
        r = self._static(penetration)
        out = np.broadcast_to(r, (n, N_SITES, N_SITES))
        if cfg.hysteresis > 0 and time_s is not None:  # a live reading: the polymer remembers its load
            out = np.stack([self._creep.read(r, self._elapsed(time_s, k)) for k in range(n)])
        if cfg.noise_std > 0:
            out = out + cfg.noise_std * self.rng.standard_normal(out.shape)
            out = np.where(self.dead, 0.0, out)
        levels = 2**cfg.adc_bits - 1
        out = np.round(np.clip(out, 0.0, 1.0) * levels) / levels
        if prefilter and cfg.prefilter_sigma > 0:
            out = self._prefilter @ out @ self._prefilter.T
        self.frames_read += n
        return out

    def _static(self, penetration: np.ndarray) -> np.ndarray:
        """The sites' static response (saturation, gains, dead sites, the grid's crosstalk), (16, 16)."""
        p = self.site_pressure(penetration)
        r = np.where(p >= self.p_min, 1.0 - np.exp(-p / self.p_sat), 0.0) * self.gain
        r = np.where(self.dead, 0.0, r)
        if self.config.crosstalk > 0:  # a dead crossing conducts nothing; then the sneak paths
            r = np.where(self.dead, 0.0, apply_crosstalk(r, self.config.crosstalk))  # a dead channel reads 0
        return r

    def _elapsed(self, time_s: float, k: int) -> float:
        """Seconds the polymer held its load before frame ``k`` of a read starting at ``time_s``."""
        period = 1.0 / FRAME_RATE_HZ
        last, self._last_time = self._last_time, time_s + k * period
        return period if last is None or k > 0 else time_s - last

    def scan(self, penetration: np.ndarray, time_s: float) -> None:
        """The scanner's pass at ``time_s`` (s) that nobody keeps: the polymer feels the load.

        The array is scanned at 50 Hz whether or not a frame is used; between the frames a body
        reads, e.g. while the arm lifts the finger clear and presses it again, the polymer's state
        follows the load it bears (relaxing towards 0 unloaded).  No noise is drawn, no frame counted.
        """
        if self.config.hysteresis > 0:
            self._creep.read(self._static(penetration), self._elapsed(time_s, 0))


def fit_modulus(overlap_volumes: np.ndarray, forces: np.ndarray) -> float:
    """Least-squares Winkler modulus from presses measured by a reference force sensor, Pa/m.

    The model is the elastic foundation's ``F = k_w * V`` (a line through the origin), with ``V`` the
    overlap volume of each press (:meth:`TactileArray.overlap_volume`, m^3) and ``F`` the reference
    force, N; ``k_w = (V . F) / (V . V)``.

    Raises:
        InputError: For arrays of different lengths or without a press of positive volume.
    """
    v = np.asarray(overlap_volumes, dtype=float)
    f = np.asarray(forces, dtype=float)
    if v.shape != f.shape or v.ndim != 1:
        raise InputError(f"calibration: {v.shape} volumes against {f.shape} forces; expected equal 1-D")
    if not float(v @ v) > 0:
        raise InputError("calibration: no press had contact (all overlap volumes are zero)")
    return float(v @ f / (v @ v))
