"""Motor maps that can rewire: every feature map may drive every motor unit.

The paper's architecture (Fig. 5) wires each feature map to one output unit: F^x -> u_alpha,
F^y -> u_theta, F^p -> u_z.  That wiring is knowledge of the sensor's mounting: after the array is
remounted rotated by 90 degrees, a rotation along alpha shifts the contact along the array's y
and theta along its x, and the fixed pathways cannot relearn it (F^x no longer follows alpha at all).

Here every output unit o sums every map m through its own weights (3 x 3 x N)::

    U_o = (1 / A) sum_m sum_k w_k^{o m} U_k^m                       (eq. 5 over all maps)
    w_k^{o m} += epsilon [S(delta q_o) - U_o] U_k^m                 (eq. 6, the same delta rule)

so the delta rule itself discovers which feature follows which movement: a map whose feature is
unrelated to a movement's sign averages to no weight, one that follows it grows.

Error-modulated plasticity (ours; ``plasticity_gain``): each output's learning rate rises with its
own running squared error against the error the intact maps made at the end of development,

    epsilon_o = epsilon * clip(E_o / E_o^0, 1, plasticity_gain)

so a coordination that suddenly predicts its movements badly (a damage) learns faster, and one
back to its usual error learns at the paper's epsilon.  It is the learning rate of a learner that
tracks a changing world (it rises with the surprise, as the adaptive step sizes of Sutton 1992,
IDBD, and the learning rates of Behrens et al. 2007, Nat. Neurosci. 10:1214, do); both errors
are the robot's own (its answers against its encoders).  ``plasticity_gain=1`` is eq. (6) at a
fixed epsilon.
:meth:`RewiringCoordination.connectivity` is the learned wiring, the sign-structured part of the
weights of each (output, map) pair, shape (3, 3).  Pure NumPy.
"""

from __future__ import annotations

import numpy as np

from bodyschema.errors import ConfigError
from bodyschema.models.feature_maps import (
    ERROR_WINDOW,
    CoordinationConfig,
    CutaneoMotorCoordination,
    GaussianFeatureMap,
    direction_scores,
)

__all__ = ["RewiringCoordination"]


class RewiringCoordination:
    """Three outputs (alpha, theta, z), each fed by all three feature maps (x^c, y^c, p).

    Args:
        maps: Feature maps for (x^c, y^c, p); all with the same number of units.
        rng: Generator of the random initial weights.
        init_scale: Half range of the uniform random initial weights.
        tau: Output threshold.
        epsilon: Learning rate of eq. (6).
        plasticity_gain: Largest factor the running error may raise ``epsilon`` by (module
            docstring); 1: a fixed learning rate.
    """

    def __init__(
        self,
        maps: tuple[GaussianFeatureMap, GaussianFeatureMap, GaussianFeatureMap],
        rng: np.random.Generator,
        *,
        init_scale: float,
        tau: float,
        epsilon: float,
        plasticity_gain: float = 1.0,
    ) -> None:
        if not 0 < epsilon <= 1:
            raise ConfigError(f"epsilon={epsilon}: expected 0 < epsilon <= 1 (paper 0.05)")
        if not 1 <= plasticity_gain <= 100:
            raise ConfigError(f"plasticity_gain={plasticity_gain}: expected 1 <= gain <= 100")
        self.plasticity_gain = float(plasticity_gain)
        # running squared error per output and the level it is compared with (module docstring)
        self.error_ms = np.ones(3)
        self.error_baseline = np.ones(3)
        n = {m.n_units for m in maps}
        if len(n) != 1:
            raise ConfigError(f"rewiring maps need equal unit counts; got {sorted(n)}")
        self.maps = maps
        self.tau, self.epsilon = float(tau), float(epsilon)
        self.w = rng.uniform(-init_scale, init_scale, (3, 3, maps[0].n_units))
        # eq. (5)'s A: the summed activation of one map with its input mid-range (as MotorMap's)
        m0 = maps[0]
        self.norm = float(np.sqrt(2.0 * np.pi) * m0.sigma * m0.amplitude / m0.spacing)

    @classmethod
    def from_config(cls, config: CoordinationConfig, rng: np.random.Generator) -> RewiringCoordination:
        """The rewiring maps of ``config`` with random initial weights."""
        return cls(config.maps(), rng, init_scale=config.init_scale, tau=config.tau, epsilon=config.epsilon)

    @classmethod
    def from_pathways(
        cls, coord: CutaneoMotorCoordination, plasticity_gain: float = 1.0
    ) -> RewiringCoordination:
        """The paper's learned pathways, now free to rewire: F^x -> alpha, F^y -> theta and F^p -> z
        keep their learned weights, every other connection starts at zero; the running error the
        pathways had at the end of their learning is the baseline of the plasticity."""
        maps = tuple(m.fmap for m in coord.motor)
        out = cls(
            maps,  # type: ignore[arg-type]
            np.random.default_rng(0),
            init_scale=0.0,
            tau=coord.motor[0].tau,
            epsilon=coord.epsilon,
            plasticity_gain=plasticity_gain,
        )
        for k, m in enumerate(coord.motor):
            out.w[k, k] = m.weights
        out.error_baseline = np.maximum(coord.error_ms, 1e-6)
        out.error_ms = out.error_baseline.copy()
        return out

    def plasticity(self) -> np.ndarray:
        """The factor on each output's learning rate now, shape (3,)."""
        return np.clip(self.error_ms / self.error_baseline, 1.0, self.plasticity_gain)

    def _activations(self, change: np.ndarray) -> np.ndarray:
        c = np.asarray(change, dtype=float)
        return np.stack([m.activation(c[..., k]) for k, m in enumerate(self.maps)], axis=-2)  # (..., 3, N)

    def outputs(self, change: np.ndarray) -> np.ndarray:
        """Output units (u_alpha, u_theta, u_z) for changes (dx, dy, dp), shape (..., 3)."""
        act = self._activations(change)
        return np.einsum("...mk,omk->...o", act, self.w) / self.norm

    def directions(self, change: np.ndarray) -> np.ndarray:
        """+1, -1 or 0 (undetermined) per output."""
        u = self.outputs(change)
        return np.where(np.abs(u) > self.tau, np.sign(u), 0.0)

    def learn(self, change: np.ndarray, teacher: np.ndarray) -> np.ndarray:
        """One delta-rule step on every connection, at each output's rate after its running error
        (module docstring); returns the outputs before it, shape (3,)."""
        act = self._activations(change)  # (3, N)
        u = np.einsum("mk,omk->o", act, self.w) / self.norm
        err = np.asarray(teacher, dtype=float) - u
        self.error_ms += (err**2 - self.error_ms) / ERROR_WINDOW
        rate = self.epsilon * self.plasticity()
        self.w += (rate * err)[:, None, None] * act[None, :, :]
        return u

    def score(self, change: np.ndarray, teacher: np.ndarray) -> dict[str, np.ndarray]:
        """Fractions correct / uncertain / wrong per degree of freedom on a batch (Table I)."""
        return direction_scores(self.directions(change), teacher)

    def connectivity(self) -> np.ndarray:
        """How strongly each map drives each output, shape (3, 3): rows alpha, theta, z; columns
        F^x, F^y, F^p.

        The sign-structured part of the weights (paper Fig. 6: a learned motor map follows the sign
        of the feature change it codes): ``|mean_k w_k^{om} sign(f_k)|`` over the units of map m,
        with ``f_k`` the units' centres.  Random initial weights give about 0; a learned pathway
        gives the share of the map's units its changes reach.
        """
        signs = np.stack([np.sign(m.centres) for m in self.maps])  # (3 maps, N)
        return np.abs(np.mean(self.w * signs[None, :, :], axis=-1))
