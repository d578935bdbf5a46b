"""Spatio-temporal visuo-tactile memory of the tool-use paper (Fig. 7) and rationalization.

The memory is the gating network (:mod:`~bodyschema.models.gating_network`: touch <-> approach
direction) and the nonmonotone network (:mod:`~bodyschema.models.nonmonotone_network`: integrated
touch p[t] <-> distance d[t]) joined by eq. (3).  Everything is array-in, array-out and
time-stamped: a stream is ``t`` (T,) [s], ``d`` (T,) [m] (distance of a visual point to the target),
``phi`` (T,) [rad] (approach direction, the angle of the point->target line to the torso's x axis)
and ``touch`` (T, 2) in {0, 1} (palm switches A, B).

What the paper says (sections 3, 4.2, 5):
    * eq. (3): ``p[t] = sum_{t' < t} sum_{tactile i} y_i[t']`` -- the tactile neurons' outputs
      summed over time, a ramp that starts at contact;
    * the visual patterns are "cluttered after contact", so they are delayed by 1500 ms and then fed
      as learning signals: the NNN associates ``p[t]`` with ``d[t - 1.5 s]``, i.e. the ramp after a
      contact with the approach that preceded it;
    * after learning, a touch alone recalls the visual pattern of approach and contact (Fig. 12);
      the recalled pattern is compared with what each candidate visual point (hand, stick tip)
      actually did, and a consistent one is taken as the place the touch came from
      ("rationalization"); "the recalled patterns were time-correlated with the visual patterns".

What we choose where the paper is silent:
    * A touch is an event: each switch is latched from its first closure in a stream (:func:`latch`),
      the "step waveforms activated at time 0" of Fig. 12, so a brief accidental hit and a sustained
      press give the same ramp ``p``.  Streams are cut by the caller so that they hold one contact.
    * ``p`` is integrated in seconds of closed switch (``sum y dt``).  ``d`` and ``p`` are each coded
      by 20 Gaussian kernels of width 4 spacings, thresholded at half height to +-1 states
      (:class:`~bodyschema.models.coding.GaussianCode`), on the range of the learned data unless
      ``MemoryConfig.d_range`` / ``p_max`` fix it: the last 1.5 s of a hand approach spans a few
      centimetres, which a fixed 0-30 cm code would resolve with one or two kernels.
    * The NNN learns the samples after the touch onset (``p > 0``) whose delayed visual value exists
      (``t - delay >= t[0]``, finite vision): before the onset ``p = 0`` carries no information and
      its many conflicting ``d`` values would only blur the memory.  Each
      :meth:`VisuotactileMemory.learn_episode` stores the episode; before the next recall
      (:meth:`VisuotactileMemory.consolidate`) the NNN learns all stored episodes from zero weights,
      interleaved, ``NNNConfig.epochs`` times, so the last episode does not overwrite the first.
      The GNN learns each episode's contact steps with the direction delayed too.
    * A recalled ``d`` exists only after the touch onset (``p > 0``); it is shifted back by the
      delay onto the visual time axis, so the recall window is ``[t_on - delay, t_on]``.
    * Rationalization (:meth:`VisuotactileMemory.rationalize`) compares the recalled pattern with
      each candidate point's observed ``d`` and ``phi`` by :func:`~bodyschema.models.rationalization.compare`
      (time-correlation, best-matching lag, contact distance, optionally direction); the consistent
      candidate with the highest score is the source, none consistent -> ``None``.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field, model_validator

from bodyschema.config import Config, param
from bodyschema.errors import InputError
from bodyschema.models.coding import GaussianCode
from bodyschema.models.gating_network import GatingNetwork, GNNConfig
from bodyschema.models.nonmonotone_network import NNNConfig, NonmonotoneNetwork
from bodyschema.models.rationalization import (
    CandidateScore,
    Decision,
    RationalizationConfig,
    RecalledPattern,
    circular_mean,
    compare,
)

__all__ = [
    "MemoryConfig",
    "VisuotactileMemory",
    "integrate_touch",
    "latch",
]

FloatArray = NDArray[np.float64]


CodeM = Annotated[float, Field(ge=0.0, le=2.0)]
"""A coded distance, m."""


class MemoryConfig(Config):
    """Parameters of the visuo-tactile memory."""

    delay_s: float = param(
        1.5,
        unit="s",
        paper=1.5,
        doc="delay of the visual learning signal behind touch (section 5: 1500 ms)"
        "; at most 5 s (the history kept before a touch)",
        ge=0,
        le=5,
    )
    d_range: tuple[CodeM, CodeM] | None = param(
        None,
        unit="m",
        doc="coded distance range [lo, hi]; None: the range of the learned (delayed) distances, so the "
        "20 kernels resolve the approach actually seen"
        "; each 0-2 m, lo < hi",
    )
    p_max: float | None = param(
        None,
        unit="s",
        doc="upper end of the coded p range [0, p_max]; None: the largest learned p"
        "; 0.01-60 s of closed switch",
        ge=0.01,
        le=60,
    )
    n_d: int = param(
        20,
        unit="",
        paper=20,
        doc="NNN neurons coding d[t]; at most 200: the NNN's relaxation costs (n_d + n_p)^2 per step",
        ge=2,
        le=200,
    )
    n_p: int = param(
        20,
        unit="",
        paper=20,
        doc="NNN neurons coding p[t]; at most 200: the NNN's relaxation costs (n_d + n_p)^2 per step",
        ge=2,
        le=200,
    )
    code_width: float = param(
        4.0,
        unit="kernel spacings",
        doc="std of the NNN's Gaussian kernels (about a third of neurons active)"
        "; at most 50 spacings (all neurons alike beyond)",
        gt=0,
        le=50,
    )
    nnn: NNNConfig = Field(default_factory=NNNConfig)
    gnn: GNNConfig = Field(default_factory=GNNConfig)
    rationalization: RationalizationConfig = Field(default_factory=RationalizationConfig)

    @model_validator(mode="after")
    def _range_ordered(self) -> MemoryConfig:
        if self.d_range is not None and not self.d_range[0] < self.d_range[1]:
            raise ValueError(f"memory.d_range={list(self.d_range)}: the first value must be below the second")
        return self


def integrate_touch(t: ArrayLike, y: ArrayLike) -> FloatArray:
    """Eq. (3): ``p[t] = sum_{t' < t} sum_i y_i[t'] dt'`` in seconds of closed switch.

    Args:
        t: Sample times [s], shape (T,), increasing.
        y: Tactile neuron outputs in {0, 1}, shape (T, k).

    Returns:
        ``p`` [s], shape (T,), ``p[0] = 0``.
    """
    tt = np.asarray(t, dtype=float)
    yy = np.asarray(y, dtype=float).reshape(len(tt), -1).sum(axis=1)
    dt = np.diff(tt)
    return np.concatenate([[0.0], np.cumsum(yy[:-1] * dt)])


def latch(touch: ArrayLike) -> FloatArray:
    """Each switch held closed from its first closure on: the step waveform of a touch event (Fig. 12).

    Args:
        touch: Switch states in {0, 1}, shape (T, k).

    Returns:
        Latched states in {0, 1}, shape (T, k).
    """
    s = np.asarray(touch, dtype=float)
    return np.maximum.accumulate(s > 0.5, axis=0).astype(float)


class VisuotactileMemory:
    """GNN + eq. (3) + NNN: learns bare-hand reaching episodes, recalls vision from touch.

    Args:
        config: Memory parameters (codes, delay, the two networks, rationalization thresholds).

    Example:
        >>> mem = VisuotactileMemory()
        >>> mem.learn_episode(t, d, phi, touch)            # once per hand reaching episode
        >>> rec = mem.recall(t2, touch2)                    # Fig. 12
        >>> dec = mem.rationalize(t2, touch2, {"hand": (d_h, phi_h), "stick_tip": (d_s, phi_s)})
        >>> dec.source                                      # "stick_tip", "hand" or None
    """

    def __init__(self, config: MemoryConfig | None = None) -> None:
        self.config = config or MemoryConfig()
        cfg = self.config
        self.gnn = GatingNetwork(cfg.gnn)
        self.nnn = NonmonotoneNetwork(cfg.n_d + cfg.n_p, cfg.nnn)
        self._episodes: list[tuple[FloatArray, FloatArray]] = []  # (delayed d, p) of learned samples
        self._dirty = False
        self.lag_zero_s = 0.0
        """Zero of the rationalization's timing test, s (set by the experiment from its own reaches)."""
        self.d_code: GaussianCode | None = None
        self.p_code: GaussianCode | None = None

    @property
    def n_episodes(self) -> int:
        """Number of episodes learned."""
        return len(self._episodes)

    # -- input checks ---------------------------------------------------------------------------
    @staticmethod
    def _time(t: ArrayLike) -> FloatArray:
        tt = np.asarray(t, dtype=float)
        if tt.ndim != 1 or len(tt) < 2:
            raise InputError(f"t has shape {tt.shape}; expected (T,) with T >= 2 sample times [s]")
        if not np.all(np.isfinite(tt)) or np.any(np.diff(tt) <= 0):
            raise InputError("t must be finite and strictly increasing [s]")
        return tt

    @staticmethod
    def _series(name: str, x: ArrayLike, n: int) -> FloatArray:
        xx = np.asarray(x, dtype=float)
        if xx.shape != (n,):
            raise InputError(f"{name} has shape {xx.shape}; expected ({n},) like t")
        return xx

    @staticmethod
    def _touch(x: ArrayLike, n: int) -> FloatArray:
        s = np.asarray(x, dtype=float)
        if s.shape != (n, 2):
            raise InputError(f"touch has shape {s.shape}; expected ({n}, 2) switch states A, B in {{0, 1}}")
        if not np.all(np.isin(s, (0.0, 1.0))):
            raise InputError("touch must contain only 0 and 1 (open / closed switch)")
        return s

    def _delayed(self, t: FloatArray, x: FloatArray, circular: bool = False) -> FloatArray:
        """``x(t - delay)`` by linear interpolation; NaN before the stream starts."""
        tq = t - self.config.delay_s
        if circular:
            c = self._delayed(t, np.cos(x))
            s = self._delayed(t, np.sin(x))
            return np.arctan2(s, c) % (2 * np.pi)
        out = np.interp(tq, t, x)
        out[tq < t[0] - 1e-12] = np.nan
        # a NaN neighbour (vision lost) makes the interpolated value NaN
        bad = ~np.isfinite(x)
        if bad.any():
            nb = np.interp(tq, t, bad.astype(float)) > 0
            out[nb] = np.nan
        return out

    # -- learning ----------------------------------------------------------------------------------
    def learn_episode(self, t: ArrayLike, d: ArrayLike, phi: ArrayLike, touch: ArrayLike) -> int:
        """Learn one reaching episode (bare hand): vision delayed by ``delay_s`` against touch.

        Args:
            t: Sample times [s], shape (T,), strictly increasing.
            d: Hand-target distance [m], shape (T,); NaN where vision lost the marker.
            phi: Approach direction [rad], shape (T,).
            touch: Palm switches A, B in {0, 1}, shape (T, 2).

        Returns:
            Number of samples stored in the NNN for this episode.
        """
        tt = self._time(t)
        n = len(tt)
        dd, ph, s = self._series("d", d, n), self._series("phi", phi, n), self._touch(touch, n)
        d_del = self._delayed(tt, dd)
        ph_del = self._delayed(tt, ph, circular=True)
        see = np.isfinite(ph_del)
        s = latch(s)
        self.gnn.learn(ph_del[see], s[see])
        p = integrate_touch(tt, self.gnn.tactile_output(s))
        ok = np.isfinite(d_del) & (p > 0)
        if ok.sum() == 0:
            return 0
        self._episodes.append((d_del[ok], p[ok]))
        self._dirty = True
        return int(ok.sum())

    def _codes(self) -> tuple[GaussianCode, GaussianCode]:
        cfg = self.config
        d_all = np.concatenate([e[0] for e in self._episodes])
        p_all = np.concatenate([e[1] for e in self._episodes])
        if cfg.d_range is not None:
            lo, hi = cfg.d_range
        else:
            lo, hi = float(d_all.min()), float(d_all.max())
            pad = 0.05 * max(hi - lo, 1e-3)
            lo, hi = max(0.0, lo - pad), hi + pad
        p_hi = cfg.p_max if cfg.p_max is not None else float(p_all.max())
        return (
            GaussianCode(lo, hi, cfg.n_d, width=cfg.code_width),
            GaussianCode(0.0, max(p_hi, 1e-3), cfg.n_p, width=cfg.code_width),
        )

    def consolidate(self) -> None:
        """Store every learned episode in the NNN (done lazily before the first recall after learning).

        The codes are fitted to the learned data (unless fixed in the config), and the NNN learns all
        episodes from zero weights, interleaved, for ``NNNConfig.epochs`` presentations.
        """
        if not self._dirty:
            return
        self.d_code, self.p_code = self._codes()
        patterns = [np.hstack([self.d_code.encode(d), self.p_code.encode(p)]) for d, p in self._episodes]
        self.nnn.reset()
        self.nnn.learn(patterns)
        self._dirty = False

    # -- recall -------------------------------------------------------------------------------------
    def recall(self, t: ArrayLike, touch: ArrayLike) -> RecalledPattern:
        """Recall the visual pattern of approach and contact from touch alone (Fig. 12).

        Args:
            t: Sample times [s], shape (T,).
            touch: Palm switches in {0, 1}, shape (T, 2).  The first closed switch is the onset.

        Returns:
            The recalled pattern on the input's time axis.
        """
        tt = self._time(t)
        n = len(tt)
        s = latch(self._touch(touch, n))
        y = self.gnn.tactile_output(s)
        p = integrate_touch(tt, y)
        touched = (y > 0).any(axis=1)
        nan = np.full(n, np.nan)
        if not touched.any():
            return RecalledPattern(tt, nan, nan.copy(), p, nan.copy(), float("nan"), np.zeros(n, bool))
        if not self._episodes:
            raise InputError("recall before any episode was learned: call learn_episode first")
        self.consolidate()
        assert self.d_code is not None and self.p_code is not None
        i_on = int(np.argmax(touched))
        onset = float(tt[i_on])
        after = (np.arange(n) >= i_on) & (p <= self.p_code.hi + 1e-9)
        cue = np.hstack([np.zeros((n, self.config.n_d)), self.p_code.encode(p)])
        mask = np.arange(self.config.n_d + self.config.n_p) >= self.config.n_d
        u = self.nnn.recall(cue[after], mask)
        d_rec = nan.copy()
        d_rec[after] = self.d_code.decode(u[:, : self.config.n_d])
        d_rec[after & (p <= 0)] = np.nan
        phi_rec, _ = self.gnn.recall_direction(s)
        phi_rec = np.where(touched, phi_rec, np.nan)
        phi_const = circular_mean(phi_rec)
        # undo the delay: visual time tv shows what the NNN recalled at touch time tv + delay
        delay = self.config.delay_s
        tq = tt + delay
        inside = (tq >= onset - 1e-9) & (tq <= tt[-1] + 1e-9)
        d_hat = nan.copy()
        fin = np.isfinite(d_rec)
        if fin.sum() >= 2:
            d_hat[inside] = np.interp(tq[inside], tt[fin], d_rec[fin])
        window = inside & (tt <= onset + 1e-9)
        phi_hat = np.where(window, phi_const, np.nan)
        return RecalledPattern(tt, d_hat, phi_hat, p, d_rec, onset, window)

    # -- rationalization ---------------------------------------------------------------------------
    def rationalize(
        self,
        t: ArrayLike,
        touch: ArrayLike,
        candidates: dict[str, tuple[ArrayLike, ArrayLike]],
    ) -> Decision:
        """Attribute a touch to the candidate visual point whose approach agrees with the recall.

        Args:
            t: Sample times [s], shape (T,).
            touch: Palm switches in {0, 1}, shape (T, 2).
            candidates: Name -> ``(d, phi)``: the candidate point's observed distance to the target
                [m] and approach direction [rad], each shape (T,).

        Returns:
            The decision, with every candidate's score and the reason for each rejection.
        """
        rc = self.config.rationalization
        rec = self.recall(t, touch)
        tt = rec.t
        n = len(tt)
        details: dict[str, CandidateScore] = {}
        for name, pair in candidates.items():
            if len(pair) != 2:
                raise InputError(f"candidate {name!r}: expected a (d, phi) pair of arrays")
            dc = self._series(f"candidate {name!r} d", pair[0], n)
            pc = self._series(f"candidate {name!r} phi", pair[1], n)
            details[name] = compare(rec, dc, pc, rc, self.lag_zero_s)
        scores = {k: v.score for k, v in details.items()}
        ok = [k for k, v in details.items() if v.consistent]
        source = max(ok, key=lambda k: scores[k]) if ok else None
        return Decision(source, scores, rc.r_min, source is not None, details, rec)

    def reset(self) -> None:
        """Forget all episodes."""
        self.gnn.reset()
        self.nnn.reset()
        self._episodes.clear()
        self._dirty = False
        self.lag_zero_s = 0.0
        self.d_code = self.p_code = None
