"""Nonmonotone neural network (NNN) of the tool-use paper, eqs. (4)-(7) and Table 1.

What the paper says:
    A 40-neuron network (20 neurons Gaussian-coding the distance d[t], 20 the integrated touch
    p[t]) with the dynamics::

        tau du_i/dt = -u_i + sum_j w_ij y_j + z_i                       (4)
        y_i = f(u_i)                                                     (5)
        f(x) = (1 - e^{-c x})(1 + kappa e^{c'(|x| - h)})
               / ((1 + e^{-c x})(1 + e^{c'(|x| - h)}))                   (6)

    external input ``z_i = lambda r_i`` during learning (``r`` the learning signal, ``lambda``
    constant), the learning rule ``tau' dw_ij/dt = -w_ij + alpha r_i y_i`` (7) with
    ``alpha = alpha' x_i y_i``, and Table 1: dt 0.05, tau 2, tau' 30000, lambda 0.2, alpha' 0.2,
    c 50, c' 10, h 0.5, kappa -1.  "The activation patterns of the NNN are updated until its state
    stabilizes for every input and for each time step."

What the paper leaves garbled, and what we do:
    * Eq. (7)'s indices and learning coefficient are garbled (``r_i y_i`` has no presynaptic index
      ``j``; ``x_i`` is undefined).  We use the error-correcting form of Morita's nonmonotone memory
      by default::

          tau' dw_ij/dt = -w_ij + alpha (r_i - u_i) y_j

      with ``alpha = 2`` (:attr:`NNNConfig.alpha`); the printed rule with its indices made whole,
      ``tau' dw_ij/dt = -w_ij + alpha r_i y_j``, is ``NNNConfig.rule = "hebbian"``.  ``alpha'`` of
      Table 1 is kept as a documented, unused field.  ``w_ii = 0``.
    * What each rule stores, measured with both trained the same way (Table 1, ``alpha = 2``, 10
      epochs, the tests' sequence: 20 neurons a Gaussian bump of d moving down, 20 a ramp of p; the
      d half recalled from the p half, read as ``sgn(u)``; an all-silent guess scores 0.58):
      sequence length 25 / 50 / 100 / 200 / 400 steps: error-correcting 0.97 / 0.99 / 0.99 / 0.92
      / 0.94, printed Hebbian 0.98 / 0.99 / 0.94 / 0.58 / 0.66; with 20 % of the cue bits flipped
      (100 steps): 0.92 against 0.74.  So the printed rule does store a short sequence (an earlier
      version of this docstring said it does not, from a test that trained nothing); its capacity
      ends between 100 and 200 steps, where the error-correcting rule still recalls.  Several
      episodes cued by the same p ramp cannot be told apart by either rule (two 100-step sequences
      with one p cue: 0.46-0.73 for both): the cue p[t] carries no trace of which episode it came
      from, which is why the bare-hand memory's d profiles must be alike to be recalled together.
    * ``f`` with ``kappa = -1`` is nonmonotone: it equals ``tanh(c x / 2) tanh(c' (h - |x|) / 2)``,
      follows ``sgn(x)`` for ``|x| < h`` and turns back towards ``-sgn(x)`` for ``|x| > h``
      (:func:`nonmonotone`).  A learned state sits at ``|u| ~ 1 > h``, so a recalled pattern is read
      as ``sgn(u)``, not ``sgn(f(u))``.
    * Time scales: ``tau' / tau = 15000``, so the weights are constant while the state relaxes.  We
      use that separation (the adiabatic limit of eqs. 4 and 7): for every presented pattern the
      state is integrated with Euler steps of ``dt`` for a bounded number of steps
      (:attr:`NNNConfig.relax_steps`, "until its state stabilizes"), and the weight equation is then
      integrated exactly over the pattern's presentation time (:attr:`NNNConfig.hold_time`) with the
      relaxed state held.  Within one presentation of a whole sequence the weights are frozen, which
      lets all time steps (of all stored sequences) relax together as one matrix, which is what
      makes learning fast; the weight change of an epoch is the exact exponential step of eq. (7)
      over the epoch's total presentation time with the time-averaged drive.
    * Recall cue: the cued neurons get the same external input as in learning (``lambda r_i``) and
      start from their cue (``u_i(0) = r_i``); the others get no input and start inactive
      (``u_i(0) = -1``, the learned state of a silent neuron of a sparse code).  Starting them at
      ``u = 0`` instead passes them through ``f ~ sgn(u)`` for ``|u| < h``, the opposite of their
      learned output ``f(-1) ~ +1``; measured on a sequence that uses only part of each code's range
      (neurons that are always silent), that start fell into the sign-inverted pattern (< 30%
      agreement) while the inactive start recalls > 95%.  Each time step relaxes from that start
      independently; carrying the state over from the previous step, measured on the synthetic
      sequence, recalled worse (the state stayed in the previous pattern's basin).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import model_validator
from scipy.special import expit

from bodyschema.config import Config, param
from bodyschema.errors import ConfigError, InputError

__all__ = ["NNNConfig", "NonmonotoneNetwork", "nonmonotone"]

FloatArray = NDArray[np.float64]


class NNNConfig(Config):
    """Parameters of the nonmonotone network (paper Table 1 and our choices where it is silent)."""

    dt: float = param(
        0.05,
        unit="",
        symbol="Δt",
        paper=0.05,
        doc="Euler step of eq. (4) (network time units); at most 1; below tau for a stable Euler step",
        gt=0,
        le=1,
    )
    tau: float = param(
        2.0, unit="", symbol="τ", paper=2, doc="state time constant of eq. (4); at most 1000", gt=0, le=1000
    )
    tau_w: float = param(
        30000.0,
        unit="",
        symbol="τ'",
        paper=30000,
        doc="learning time constant of eq. (7); at most 1e7",
        gt=0,
        le=10000000.0,
    )
    lam: float = param(
        0.2,
        unit="",
        symbol="λ",
        paper=0.2,
        doc="gain of the external input z = λ r; at most 10 (the input swamps the recurrence beyond)",
        gt=0,
        le=10,
    )
    alpha_prime: float = param(
        0.2,
        unit="",
        symbol="α'",
        paper=0.2,
        doc="Table 1's learning-coefficient factor; eq. (7)'s use of it is garbled, the error-correcting "
        "rule uses `alpha` instead (kept for the record, unused)"
        "; at most 10",
        ge=0,
        le=10,
    )
    alpha: float = param(
        2.0,
        unit="",
        symbol="α",
        doc="gain of the error-correcting rule tau' dw/dt = -w + α (r - u) y; paper garbled, 2 stores the "
        "synthetic sequence of the tests"
        "; at most 100",
        gt=0,
        le=100,
    )
    rule: Literal["error_correcting", "hebbian"] = param(
        "error_correcting",
        doc="learning rule: 'error_correcting' tau' dw_ij/dt = -w_ij + α (r_i - u_i) y_j (Morita's); "
        "'hebbian' tau' dw_ij/dt = -w_ij + α r_i y_j (eq. 7 as printed, with the indices made whole); "
        "both trained the same way (see the module docstring for what each stores)",
    )
    c: float = param(
        50.0,
        unit="",
        symbol="c",
        paper=50,
        doc="slope of f at the origin, eq. (6); at most 1000",
        gt=0,
        le=1000,
    )
    c_prime: float = param(
        10.0,
        unit="",
        symbol="c'",
        paper=10,
        doc="steepness of f's turn-back, eq. (6); at most 1000",
        gt=0,
        le=1000,
    )
    h: float = param(
        0.5, unit="", symbol="h", paper=0.5, doc="|u| at which f turns back, eq. (6); at most 10", gt=0, le=10
    )
    kappa: float = param(
        -1.0,
        unit="",
        symbol="κ",
        paper=-1.0,
        doc="value f tends to for large |u|, eq. (6); -10 to 1 (1: a monotone sigmoid)",
        ge=-10,
        le=1,
    )
    hold_time: float = param(
        20.0,
        unit="",
        doc="network time each pattern is presented during learning (weight integration time); paper: "
        "'until its state stabilizes', we take 10 τ"
        "; at most 1e4",
        gt=0,
        le=10000.0,
    )
    relax_steps: int = param(
        200,
        unit="",
        doc="Euler steps of eq. (4) per pattern (200 dt = 5 τ: the state has stabilized)"
        "; at most 5000 per pattern (time grows with it)",
        ge=1,
        le=5000,
    )
    epochs: int = param(
        10,
        unit="",
        doc="presentations of the stored sequences per learning call (paper silent; 10 measured enough)"
        "; at most 200 presentations (time grows with it)",
        ge=1,
        le=200,
    )

    @model_validator(mode="after")
    def _stable_step(self) -> NNNConfig:
        if self.dt >= self.tau:
            raise ValueError(
                f"memory.nnn.dt={self.dt:g} must be below tau={self.tau:g} (a stable Euler step)"
            )
        return self


def nonmonotone(
    x: ArrayLike, c: float = 50.0, c_prime: float = 10.0, h: float = 0.5, kappa: float = -1.0
) -> FloatArray:
    """Output function f of eq. (6), evaluated without overflow.

    ``(1 - e^{-cx}) / (1 + e^{-cx}) = tanh(c x / 2)`` and
    ``(1 + kappa E) / (1 + E) = kappa + (1 - kappa) / (1 + E)`` with ``E = e^{c'(|x| - h)}``.

    Args:
        x: Internal potentials, any shape.
        c, c_prime, h, kappa: Parameters of eq. (6) (Table 1 defaults).

    Returns:
        ``f(x)``, same shape; for ``kappa = -1`` it is in (-1, 1), ``sgn(x)``-like for ``|x| < h``,
        zero at ``|x| = h`` and of the opposite sign beyond.
    """
    xv = np.asarray(x, dtype=float)
    return np.tanh(0.5 * c * xv) * (kappa + (1.0 - kappa) * expit(-c_prime * (np.abs(xv) - h)))


class NonmonotoneNetwork:
    """A fully connected nonmonotone network of ``n`` neurons with error-correcting learning.

    Args:
        n: Number of neurons (40 in the paper: 20 for d, 20 for p).
        config: Dynamics and learning parameters.

    Attributes:
        weights: ``w_ij`` from neuron ``j`` to ``i``, shape (n, n), zero diagonal.
    """

    def __init__(self, n: int, config: NNNConfig | None = None) -> None:
        if int(n) < 2:
            raise ConfigError(f"n={n}: the network needs at least 2 neurons")
        self.n = int(n)
        self.config = config or NNNConfig()
        self.weights = np.zeros((self.n, self.n))

    def f(self, u: ArrayLike) -> FloatArray:
        """Output function eq. (6) with this network's parameters."""
        cfg = self.config
        return nonmonotone(u, cfg.c, cfg.c_prime, cfg.h, cfg.kappa)

    def _patterns(self, patterns: ArrayLike, name: str) -> FloatArray:
        r = np.asarray(patterns, dtype=float)
        if r.ndim == 1:
            r = r[None, :]
        if r.ndim != 2 or r.shape[1] != self.n:
            raise InputError(f"{name} has shape {r.shape}; expected (T, {self.n})")
        if not np.all(np.isfinite(r)):
            raise InputError(f"{name} contains non-finite values")
        return r

    def relax(self, z: ArrayLike, u0: ArrayLike, steps: int | None = None) -> FloatArray:
        """Integrate eq. (4) with the current weights from ``u0`` under constant input ``z``.

        Rows are independent patterns relaxed together.

        Args:
            z: External inputs, shape (T, n) (or (n,)).
            u0: Initial potentials, same shape as ``z``.
            steps: Euler steps of ``dt`` (default :attr:`NNNConfig.relax_steps`).

        Returns:
            Potentials ``u`` after relaxation, shape (T, n).
        """
        cfg = self.config
        zz = np.atleast_2d(np.asarray(z, dtype=float))
        u = np.array(np.broadcast_to(np.atleast_2d(np.asarray(u0, dtype=float)), zz.shape))
        k = cfg.dt / cfg.tau
        wt = self.weights.T
        for _ in range(int(steps if steps is not None else cfg.relax_steps)):
            u += k * (-u + self.f(u) @ wt + zz)
        return u

    def learn(self, patterns: ArrayLike | list[ArrayLike], epochs: int | None = None) -> FloatArray:
        """Store sequences of +-1 learning signals with the error-correcting rule.

        Args:
            patterns: One sequence, shape (T, n), or a list of sequences, all presented in every
                epoch; ``r_i`` in {-1, +1} (any real learning signal is accepted).
            epochs: Presentations (default :attr:`NNNConfig.epochs`).

        Returns:
            The teacher-driven relaxed potentials of the last epoch, shape (sum T, n).
        """
        cfg = self.config
        seqs = patterns if isinstance(patterns, list) else [patterns]
        r = np.concatenate([self._patterns(p, "patterns") for p in seqs])
        u = np.zeros_like(r)
        decay = np.exp(-cfg.hold_time * len(r) / cfg.tau_w)
        for _ in range(int(epochs if epochs is not None else cfg.epochs)):
            u = self.relax(cfg.lam * r, r, cfg.relax_steps)
            error = r - u if cfg.rule == "error_correcting" else r  # "hebbian": eq. (7) as printed
            drive = cfg.alpha * error.T @ self.f(u) / len(r)
            self.weights = self.weights * decay + drive * (1.0 - decay)
            np.fill_diagonal(self.weights, 0.0)
        return u

    def recall(self, cue: ArrayLike, mask: ArrayLike, steps: int | None = None) -> FloatArray:
        """Complete patterns from the cued neurons.

        Args:
            cue: Cue patterns, shape (T, n); only the entries of cued neurons are used.
            mask: Boolean, shape (n,): which neurons are cued; the others start inactive (u = -1).
            steps: Euler steps per pattern (default :attr:`NNNConfig.relax_steps`).

        Returns:
            Relaxed potentials ``u``, shape (T, n); read the recalled pattern as ``sign(u)``.
        """
        r = self._patterns(cue, "cue")
        m = np.asarray(mask, dtype=bool)
        if m.shape != (self.n,):
            raise InputError(f"mask has shape {m.shape}; expected ({self.n},)")
        z = self.config.lam * np.where(m, r, 0.0)
        u0 = np.where(m, r, -1.0)
        return self.relax(z, u0, steps)

    def reset(self) -> None:
        """Forget everything (zero weights)."""
        self.weights[:] = 0.0
