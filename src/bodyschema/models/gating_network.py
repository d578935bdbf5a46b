"""Gating neural network (GNN) of the tool-use paper: approach direction <-> palm switches.

What the paper says (section 4.2, Fig. 8):
    12 neurons: 2 "sensor" neurons fed by the touch switches A and B, and 10 neurons fed by 10
    Gaussian kernels of the approach direction ``phi[t]``.  Activation eq. (1)::

        y_i = sgn( sum_j w_ij y_j + z_i - mu )

    with a fixed threshold ``mu``; an "augmented Hebbian" rule eq. (2)::

        w*_ij = w_ij + y_i (y_j - y_i w_ij)

    The GNN makes a static, spatial (not temporal) association of touch and approach direction, and
    "learns at every time step"; after learning, a touch recalls the approach direction and a
    direction recalls the touch; the tactile neurons' outputs feed eq. (3).

What the paper leaves open, and what we choose:
    * Neuron outputs are read as 0/1 (``sgn`` as a step: +1 -> 1, -1 -> 0).  The paper says so for
      the tactile neurons ("the output of the tactile sensors is either 0 or 1", eq. 3); we use the
      same for the direction neurons.
    * Eq. (2) as printed has no learning rate.  With 0/1 outputs it is Grossberg's postsynaptically
      gated ("instar") rule: ``w_ij`` moves towards ``y_j`` only while neuron ``i`` is active, so it
      tracks the conditional probability ``P(j active | i active)``.  We add a rate ``eta``:
      ``w*_ij = w_ij + eta y_i (y_j - y_i w_ij)`` (``w_ij`` stays in [0, 1]; ``w_ii = 0``).  (With
      +-1 outputs the printed rule would reduce to ``w*_ij = y_i y_j``, overwriting every step.)
    * Inputs: a switch gives ``z = s`` in {0, 1}; a direction kernel gives
      ``z_k = exp(-dphi_k^2 / 2 sigma^2)`` in (0, 1] (circular distance to the centre
      ``36 k`` deg).  ``mu = 0.5``: with only its input, a neuron is active when its switch is closed
      or its kernel is above half height; in recall a free neuron turns on when the summed
      conditional probabilities of the active neurons exceed one half.  ``sigma = 36`` deg (one
      kernel spacing): two or three direction neurons are active for any ``phi``.
    * During learning the neurons are clamped by their inputs (``y = step(z - mu)``, Fig. 8 left).
    * Which steps are learned: only those with a closed switch (``learn_on_touch``), so the weights
      hold the direction-touch co-occurrence at contacts; learning every step, as the text says,
      dilutes ``P(touch | direction)`` by the many steps without contact (``learn_on_touch=False``).
    * Recall (Fig. 8 right): the cued neurons are clamped, the others start inactive and are updated
      synchronously with eq. (1) (no external input) until nothing changes or ``max_iterations``.
      Overlapping stored patterns (60 and 90 deg both closing A) recall their union.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from bodyschema.config import Config, param
from bodyschema.errors import InputError
from bodyschema.models.coding import CircularGaussianCode

__all__ = ["GNNConfig", "GatingNetwork"]

FloatArray = NDArray[np.float64]

N_TACTILE = 2


class GNNConfig(Config):
    """Parameters of the gating network (the paper gives none beyond the neuron counts)."""

    n_direction: int = param(
        10,
        unit="",
        doc="direction neurons / Gaussian kernels of phi (paper: 10); at most 72 (every 5 deg)",
        ge=2,
        le=72,
    )
    mu: float = param(
        0.5,
        unit="",
        symbol="μ",
        doc="threshold of eq. (1): half the kernel peak, half a closed switch",
        gt=0,
        lt=1,
    )
    kernel_width_deg: float = param(
        36.0,
        unit="deg",
        symbol="σ",
        doc="std of the direction kernels; one kernel spacing (36 deg); at most a full turn",
        gt=0,
        le=360,
    )
    eta: float = param(
        0.02,
        unit="",
        symbol="η",
        doc="learning rate of eq. (2) (paper: none); 0.02 averages over ~50 contact steps",
        gt=0,
        le=1,
    )
    learn_on_touch: bool = param(
        True, doc="learn only the steps with a closed switch (False: every step, as the text says)"
    )
    max_iterations: int = param(
        20, unit="", doc="synchronous recall updates at most; at most 1000", ge=1, le=1000
    )


class GatingNetwork:
    """12-neuron gating network (2 tactile + 10 direction neurons by default).

    Neuron order: ``[A, B, direction_0, ..., direction_{n-1}]``.

    Args:
        config: Parameters.

    Attributes:
        weights: ``w_ij`` from neuron ``j`` to ``i`` (``P(j | i)`` at contacts), shape (12, 12),
            zero diagonal.
        code: The direction code (kernel centres, width, threshold ``mu``).
    """

    def __init__(self, config: GNNConfig | None = None) -> None:
        self.config = config or GNNConfig()
        cfg = self.config
        self.code = CircularGaussianCode(
            cfg.n_direction, width=cfg.kernel_width_deg / (360.0 / cfg.n_direction), threshold=cfg.mu
        )
        self.n = N_TACTILE + cfg.n_direction
        self.weights = np.zeros((self.n, self.n))
        self.n_learned = 0

    # -- inputs -----------------------------------------------------------------------------------
    def inputs(self, phi: ArrayLike, touch: ArrayLike) -> FloatArray:
        """External inputs ``z`` of all neurons, shape (T, 12).

        Args:
            phi: Approach direction [rad], shape (T,); NaN gives zero direction input.
            touch: Switch states in {0, 1}, shape (T, 2).
        """
        ph = np.atleast_1d(np.asarray(phi, dtype=float))
        s = np.atleast_2d(np.asarray(touch, dtype=float))
        if s.shape != (len(ph), N_TACTILE):
            raise InputError(f"touch has shape {s.shape}; expected ({len(ph)}, 2) for {len(ph)} phi samples")
        zk = np.where(np.isfinite(ph)[:, None], self.code.kernels(np.nan_to_num(ph)), 0.0)
        return np.hstack([s, zk])

    def clamp(self, z: ArrayLike) -> FloatArray:
        """0/1 outputs of neurons driven by their inputs alone, ``step(z - mu)``, shape like ``z``."""
        return np.where(np.asarray(z, dtype=float) > self.config.mu, 1.0, 0.0)

    # -- learning ---------------------------------------------------------------------------------
    def learn(self, phi: ArrayLike, touch: ArrayLike) -> int:
        """Apply eq. (2) (with rate ``eta``) at every step of a stream, in time order.

        Args:
            phi: Approach direction [rad], shape (T,).
            touch: Switch states in {0, 1}, shape (T, 2).

        Returns:
            Number of steps learned.
        """
        y = self.clamp(self.inputs(phi, touch))
        s = np.atleast_2d(np.asarray(touch, dtype=float))
        if self.config.learn_on_touch:
            y = y[(s > 0.5).any(axis=1)]
        eta = self.config.eta
        # Eq. (2) with rate eta, step by step: row i moves towards y only while y_i = 1 (y_i^2 = y_i).
        w = self.weights
        for yt in y:
            act = yt > 0
            w[act] += eta * (yt[None, :] - w[act])
        np.fill_diagonal(w, 0.0)
        self.n_learned += len(y)
        return len(y)

    # -- recall -----------------------------------------------------------------------------------
    def settle(self, y0: ArrayLike, clamped: ArrayLike) -> FloatArray:
        """Synchronous eq. (1) updates of the free neurons (no external input) to a fixed point.

        Args:
            y0: Initial 0/1 outputs, shape (T, 12).
            clamped: Boolean, shape (12,): neurons held at ``y0``.

        Returns:
            Final states, shape (T, 12).
        """
        y = np.array(np.atleast_2d(y0), dtype=float)
        free = ~np.asarray(clamped, dtype=bool)
        for _ in range(self.config.max_iterations):
            h = y @ self.weights.T - self.config.mu
            new = np.where(free, np.where(h > 0, 1.0, 0.0), y)
            if np.array_equal(new, y):
                break
            y = new
        return y

    def recall_direction(self, touch: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Approach direction recalled from the switches (Fig. 8 right).

        Args:
            touch: Switch states in {0, 1}, shape (T, 2).

        Returns:
            ``(phi_hat, states)``: decoded direction [rad, in [0, 2 pi)] of shape (T,), NaN where no
            direction neuron ends active; and the final states, shape (T, 12).
        """
        s = np.atleast_2d(np.asarray(touch, dtype=float))
        if s.ndim != 2 or s.shape[1] != N_TACTILE:
            raise InputError(f"touch has shape {s.shape}; expected (T, 2)")
        y0 = np.zeros((len(s), self.n))
        y0[:, :N_TACTILE] = self.clamp(s)
        mask = np.zeros(self.n, dtype=bool)
        mask[:N_TACTILE] = True
        y = self.settle(y0, mask)
        return self.code.decode(y[:, N_TACTILE:]), y

    def recall_touch(self, phi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Switch states recalled from the approach direction.

        Args:
            phi: Approach direction [rad], shape (T,).

        Returns:
            ``(touch_hat, states)``: recalled switches in {0, 1} of shape (T, 2), and final states.
        """
        ph = np.atleast_1d(np.asarray(phi, dtype=float))
        y0 = self.clamp(self.inputs(ph, np.zeros((len(ph), N_TACTILE))))
        y0[:, :N_TACTILE] = 0.0
        mask = np.zeros(self.n, dtype=bool)
        mask[N_TACTILE:] = True
        y = self.settle(y0, mask)
        return y[:, :N_TACTILE].copy(), y

    def tactile_output(self, touch: ArrayLike) -> FloatArray:
        """Outputs of the tactile neurons as 0/1 (clamped by the switches), shape (T, 2); eq. (3)'s input."""
        s = np.atleast_2d(np.asarray(touch, dtype=float))
        return self.clamp(s)

    def reset(self) -> None:
        """Forget everything."""
        self.weights[:] = 0.0
        self.n_learned = 0
