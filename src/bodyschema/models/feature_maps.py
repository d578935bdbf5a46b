"""Feature maps, motor maps and the cutaneo-motor coordination of paper 001, eqs. (3)-(6).

Three pathways (paper Fig. 5): the centroid shift across the finger x^c drives the feature map F^x and
through the motor map M^alpha the output unit u_alpha; the shift along the finger y^c drives F^y and
u_theta; the log intensity ratio p drives F^p and u_z.

* Eq. (3): unit k of a map has a Gaussian tuning ``U_k = A exp(-(f - f_k)^2 / (2 sigma^2))``.
* Eq. (4) (with the index the print dropped): ``f_k = k (f_sup - f_inf) / N + f_inf``, k = 1..N.
* Eq. (5): ``U_out = (1 / A_out) sum_k w_k U_k``; ``A_out`` normalises by the summed activation of a
  map whose input sits mid-range, ``sqrt(2 pi) sigma / spacing``.  The direction is the sign of
  ``U_out`` when ``|U_out| > tau``, otherwise "undetermined" (0).
* Eq. (6): error correction ``w_k += epsilon (S(delta q) - U_out) U_k`` with the encoder's sign S.

Features enter in each map's own units (``unit``): sigma = 1 and A = 1 as in the paper then mean one
unit of the feature.  A feature beyond the sensitivity range is clipped to the border unit's centre,
so a large change still drives the map's edge instead of silencing it.  Pure NumPy.

:class:`CoordinationConfig` holds the parameters of all three pathways (the paper's N, sigma, A,
tau, epsilon and our sensitivity ranges) with their one default; :meth:`CutaneoMotorCoordination.
from_config` builds the maps from it.  :func:`direction_scores` is Table I's tally.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bodyschema.config import Config, param
from bodyschema.errors import ConfigError, InputError

__all__ = [
    "GaussianFeatureMap",
    "MotorMap",
    "CutaneoMotorCoordination",
    "CoordinationConfig",
    "DOFS",
    "ERROR_WINDOW",
    "direction_scores",
    "direction_scores_where",
    "uncertain_over_wrong",
]

DOFS: tuple[str, ...] = ("alpha", "theta", "z")  # output units, fed by F^x, F^y, F^p
# movements the running error of a coordination averages over (an exponential mean): short against
# the 4000 of training, long against a single movement's error (its precision was not measured)
ERROR_WINDOW = 200


class CoordinationConfig(Config):
    """Feature and motor maps, eqs. (3)-(6): the paper's N, sigma, A, epsilon and our ranges."""

    n_units: int = param(
        100,
        ge=2,
        le=10000,
        symbol="N_x=N_y=N_p",
        paper=100,
        doc="units per feature map; at most 10 000 (100x the paper's; the maps are evaluated per movement)",
    )
    sigma: float = param(
        1.0,
        gt=0,
        le=50.0,
        symbol="sigma",
        paper=1.0,
        doc="tuning width, map units; at most 50 (wider than that every unit answers every change)",
    )
    amplitude: float = param(
        1.0, gt=0, le=100.0, symbol="A", paper=1.0, doc="tuning amplitude (paper 1; at most 100)"
    )
    centroid_unit_mm: float = param(
        0.05,
        unit="mm",
        ge=0.001,
        le=5.0,
        doc="one map unit of x^c, y^c; paper silent (it gives ranges, not units): 0.05 mm, about twice "
        "the centroid's noise floor on the ARTS array with its faults (0.02-0.03 mm), so a unit is "
        "the smallest shift the sensor resolves and the micro-movements' shifts (up to ~0.9 mm) span "
        "+-18 units; 1 um-5 mm: from far below the array's resolution to a sixth of its extent",
    )
    centroid_range: float = param(
        50.0,
        ge=1.0,
        le=10000.0,
        doc="x_sup = -x_inf, y_sup = -y_inf in map units (+-2.5 mm at 0.05 mm); at least one unit",
    )
    intensity_unit: float = param(
        0.03, ge=1e-4, le=1.0, doc="one map unit of p = log(p_t+1/p_t); 1e-4 to 1 (a factor e per unit)"
    )
    intensity_range: float = param(
        50.0, ge=1.0, le=10000.0, doc="p_sup = -p_inf in map units (+-1.5); at least one unit"
    )
    tau: float = param(
        0.5,
        gt=0,
        lt=1.0,
        symbol="tau",
        doc="output threshold; paper gives no value; below 1, the teacher's magnitude (at 1 or more "
        "every answer is undetermined)",
    )
    init_scale: float = param(
        0.5, ge=0, le=2.0, doc="initial weights uniform in [-s, s] (Fig. 6 left); at most twice the target"
    )
    epsilon: float = param(
        0.05,
        gt=0,
        le=1,
        symbol="epsilon",
        paper=0.05,
        doc="learning rate, eq. (6); at most 1 (the normalised delta rule overshoots beyond)",
    )

    def maps(self) -> tuple[GaussianFeatureMap, GaussianFeatureMap, GaussianFeatureMap]:
        """The feature maps F^x, F^y (centroid shifts, m) and F^p (log intensity ratio)."""
        cu = self.centroid_unit_mm * 1e-3
        c, p = self.centroid_range, self.intensity_range
        return (
            GaussianFeatureMap(self.n_units, -c, c, self.sigma, self.amplitude, cu),
            GaussianFeatureMap(self.n_units, -c, c, self.sigma, self.amplitude, cu),
            GaussianFeatureMap(self.n_units, -p, p, self.sigma, self.amplitude, self.intensity_unit),
        )


def direction_scores(estimate: np.ndarray, teacher: np.ndarray) -> dict[str, np.ndarray]:
    """Table I's tally: fractions correct / uncertain / wrong per degree of freedom.

    Args:
        estimate: Estimated directions, +1, -1 or 0 (undetermined), shape (B, 3).
        teacher: True signs (the encoders'), shape (B, 3).

    Returns:
        ``{"correct", "uncertain", "wrong"}`` each of shape (3,) in DOFS order.
    """
    d = np.asarray(estimate, dtype=float)
    s = np.asarray(teacher, dtype=float)
    return {
        "correct": np.mean(d == s, axis=0),
        "uncertain": np.mean(d == 0, axis=0),
        "wrong": np.mean((d != 0) & (d != s), axis=0),
    }


def direction_scores_where(
    estimate: np.ndarray, teacher: np.ndarray, mask: np.ndarray
) -> dict[str, np.ndarray]:
    """Table I's tally per degree of freedom over the movements ``mask`` selects in that column.

    Args:
        estimate: Estimated directions, +1, -1 or 0, shape (B, 3).
        teacher: True signs, shape (B, 3).
        mask: Which movements count for each degree of freedom, bool, shape (B, 3).

    Returns:
        ``{"correct", "uncertain", "wrong", "count"}`` each of shape (3,); a column with no movement
        selected has NaN rates and count 0.
    """
    d = np.asarray(estimate, dtype=float)
    s = np.asarray(teacher, dtype=float)
    m = np.asarray(mask, dtype=bool)
    n = m.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = {
            "correct": np.sum((d == s) & m, axis=0) / n,
            "uncertain": np.sum((d == 0) & m, axis=0) / n,
            "wrong": np.sum((d != 0) & (d != s) & m, axis=0) / n,
        }
    out["count"] = n.astype(float)
    return out


def uncertain_over_wrong(
    estimate: np.ndarray, teacher: np.ndarray, magnitude: np.ndarray, fraction: float = 0.2
) -> dict[str, np.ndarray]:
    """The paper's claim in numbers: on the smallest changes, undetermined answers against wrong ones.

    Per degree of freedom, the movements whose change ``magnitude`` is in the smallest ``fraction``
    (the smallest fifth by default) are tallied; the ratio is (uncertain + 1/2) / (wrong + 1/2), the
    Haldane-corrected ratio of the counts, finite when there is no wrong answer and above 1 exactly
    when the undetermined answers outnumber the wrong ones.

    Args:
        estimate: Estimated directions, shape (B, 3).
        teacher: True signs, shape (B, 3).
        magnitude: Size of each change per degree of freedom, shape (B, 3); NaN never counts.
        fraction: Share of the smallest changes, in (0, 1].

    Returns:
        ``{"ratio", "uncertain", "wrong", "count"}`` each of shape (3,) (counts as floats).

    Raises:
        InputError: For a fraction outside (0, 1].
    """
    if not 0 < fraction <= 1:
        raise InputError(f"fraction={fraction}: expected 0 < fraction <= 1")
    d = np.asarray(estimate, dtype=float)
    s = np.asarray(teacher, dtype=float)
    mag = np.asarray(magnitude, dtype=float)
    ratio, unc, wrong, count = (np.zeros(d.shape[1]) for _ in range(4))
    for k in range(d.shape[1]):
        ok = np.isfinite(mag[:, k])
        if not np.any(ok):
            ratio[k] = np.nan
            continue
        small = ok & (mag[:, k] <= np.quantile(mag[ok, k], fraction))
        unc[k] = np.sum(small & (d[:, k] == 0))
        wrong[k] = np.sum(small & (d[:, k] != 0) & (d[:, k] != s[:, k]))
        count[k] = np.sum(small)
        ratio[k] = (unc[k] + 0.5) / (wrong[k] + 0.5)
    return {"ratio": ratio, "uncertain": unc, "wrong": wrong, "count": count}


@dataclass
class GaussianFeatureMap:
    """A 1-D map of N Gaussian units, eqs. (3)-(4).

    Args:
        n_units: N.
        f_inf: Lower end of the sensitivity range, in map units.
        f_sup: Upper end of the sensitivity range, in map units.
        sigma: Tuning width, map units.
        amplitude: A.
        unit: Size of one map unit in the feature's own SI unit (e.g. 1e-4 m for 0.1 mm).
    """

    n_units: int
    f_inf: float
    f_sup: float
    sigma: float
    amplitude: float
    unit: float = 1.0

    def __post_init__(self) -> None:
        if self.n_units < 2 or not self.f_sup > self.f_inf or self.sigma <= 0 or self.unit <= 0:
            raise ConfigError(
                f"feature map needs n_units >= 2, f_sup > f_inf, sigma > 0, unit > 0; got "
                f"n={self.n_units}, range=({self.f_inf}, {self.f_sup}), sigma={self.sigma}, unit={self.unit}"
            )
        k = np.arange(1, self.n_units + 1)
        self.centres = k * (self.f_sup - self.f_inf) / self.n_units + self.f_inf

    @property
    def spacing(self) -> float:
        """Distance between adjacent unit centres, map units."""
        return (self.f_sup - self.f_inf) / self.n_units

    def activation(self, feature: float | np.ndarray) -> np.ndarray:
        """Unit activations for a feature value (SI units), shape (N,) or (B, N) for a batch."""
        f = np.asarray(feature, dtype=float) / self.unit
        if not np.all(np.isfinite(f)):
            raise InputError("feature value is NaN or inf; a pattern without contact has no features")
        # a feature beyond the sensitivity range excites the border units (the map saturates)
        f = np.clip(f, self.centres[0], self.centres[-1])
        d = f[..., None] - self.centres
        return self.amplitude * np.exp(-(d**2) / (2.0 * self.sigma**2))


@dataclass
class MotorMap:
    """Weights linking a feature map to one output unit, eqs. (5)-(6).

    Args:
        fmap: The feature map.
        weights: Initial weights, shape (N,).
        tau: Threshold on |U_out| below which the direction is undetermined.
    """

    fmap: GaussianFeatureMap
    weights: np.ndarray
    tau: float

    def __post_init__(self) -> None:
        self.weights = np.asarray(self.weights, dtype=float).copy()
        if self.weights.shape != (self.fmap.n_units,):
            raise ConfigError(f"motor map weights shape {self.weights.shape} != ({self.fmap.n_units},)")
        self.norm = float(np.sqrt(2.0 * np.pi) * self.fmap.sigma * self.fmap.amplitude / self.fmap.spacing)

    def output(self, feature: float | np.ndarray) -> np.ndarray:
        """U_out of eq. (5) for one feature value or a batch, shape () or (B,)."""
        return self.fmap.activation(feature) @ self.weights / self.norm

    def direction(self, feature: float | np.ndarray) -> np.ndarray:
        """+1, -1, or 0 (undetermined) per eq. (5) and the threshold tau."""
        u = self.output(feature)
        return np.where(np.abs(u) > self.tau, np.sign(u), 0.0)

    def learn(self, feature: float, teacher: float, epsilon: float) -> float:
        """One error-correction step, eq. (6); returns the output before the step."""
        act = self.fmap.activation(feature)
        u = float(act @ self.weights / self.norm)
        self.weights += epsilon * (float(teacher) - u) * act
        return u


class CutaneoMotorCoordination:
    """The three pathways F^x -> u_alpha, F^y -> u_theta, F^p -> u_z.

    Args:
        maps: Feature maps for (x^c, y^c, p), in that order.
        rng: Generator for the random initial weights.
        init_scale: Half range of the uniform random initial weights.
        tau: Output threshold.
        epsilon: Learning rate of eq. (6).

    Build it with :meth:`from_config` for the defaults of :class:`CoordinationConfig`.
    """

    def __init__(
        self,
        maps: tuple[GaussianFeatureMap, GaussianFeatureMap, GaussianFeatureMap],
        rng: np.random.Generator,
        *,
        init_scale: float,
        tau: float,
        epsilon: float,
    ) -> None:
        if not 0 < epsilon <= 1:
            raise ConfigError(f"epsilon={epsilon}: expected 0 < epsilon <= 1 (paper 0.05)")
        self.epsilon = epsilon
        self.motor = tuple(
            MotorMap(fm, rng.uniform(-init_scale, init_scale, fm.n_units), tau=tau) for fm in maps
        )
        # the robot's own running estimate of how well its maps predict its movements: the mean
        # squared error of eq. (6) per output over about ERROR_WINDOW movements (it changes no
        # weight; re-adaptation compares its own error with it)
        self.error_ms = np.ones(3)

    @classmethod
    def from_config(cls, config: CoordinationConfig, rng: np.random.Generator) -> CutaneoMotorCoordination:
        """The three pathways of ``config``, with random initial weights from ``rng``."""
        return cls(config.maps(), rng, init_scale=config.init_scale, tau=config.tau, epsilon=config.epsilon)

    def weights(self) -> np.ndarray:
        """Motor-map weights, shape (3, N): rows alpha, theta, z."""
        return np.stack([m.weights for m in self.motor])

    def outputs(self, change: np.ndarray) -> np.ndarray:
        """Output units (u_alpha, u_theta, u_z) for feature changes (dx, dy, dp), shape (..., 3)."""
        c = np.asarray(change, dtype=float)
        return np.stack([m.output(c[..., k]) for k, m in enumerate(self.motor)], axis=-1)

    def directions(self, change: np.ndarray) -> np.ndarray:
        """Estimated movement directions (alpha, theta, z): +1, -1 or 0 (undetermined)."""
        c = np.asarray(change, dtype=float)
        return np.stack([m.direction(c[..., k]) for k, m in enumerate(self.motor)], axis=-1)

    def learn(self, change: np.ndarray, teacher: np.ndarray) -> np.ndarray:
        """Eq. (6) on all three pathways; ``teacher`` is S(delta alpha, delta theta, delta z)."""
        c = np.asarray(change, dtype=float)
        s = np.asarray(teacher, dtype=float)
        u = np.array([m.learn(float(c[k]), float(s[k]), self.epsilon) for k, m in enumerate(self.motor)])
        self.error_ms += ((s - u) ** 2 - self.error_ms) / ERROR_WINDOW
        return u

    def score(self, change: np.ndarray, teacher: np.ndarray) -> dict[str, np.ndarray]:
        """Fractions correct / uncertain / wrong per degree of freedom on a batch.

        Args:
            change: Feature changes, shape (B, 3).
            teacher: True signs, shape (B, 3).

        Returns:
            ``{"correct", "uncertain", "wrong"}`` each of shape (3,) in DOFS order.
        """
        return direction_scores(self.directions(change), teacher)
