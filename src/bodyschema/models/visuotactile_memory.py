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
    * ``fit_window_s`` (the final 0.6 s of the recall window) is used for the lag fit below, and the
      tolerances were set on synthetic streams (tests): at zero delay the best lag came out within
      -0.1..+0.2 s for approach profiles from concave to convex, and at 0.5 s delay within
      -0.6..-0.3 s, so ``lag_tol_s = 0.25`` separates them; delays of 0.25 s and less are accepted.
    * A recalled ``d`` exists only after the touch onset (``p > 0``); it is shifted back by the
      delay onto the visual time axis, so the recall window is ``[t_on - delay, t_on]``.
    * Rationalization of candidate ``c`` with observed ``d_c`` (:meth:`rationalize`) requires all of
        1. time-correlation: Pearson ``r`` of recalled and observed ``d`` over the recall window
           ``>= r_min`` (this ``r`` is the candidate's score and :func:`recall_correlation`);
        2. timing: the lag that best matches the recalled approach to the observation is within
           ``lag_tol_s`` of zero.  For every lag ``tau`` in ``[-max_lag, max_lag]`` the observation
           over the shifted window, measured from the candidate's closest approach ``m``, is fitted
           by a non-negative multiple of the recalled approach measured from its contact value
           (``d_c(t + tau) - m ~ g (d_hat(t) - d_hat(t_on))``: a free speed ratio ``g``, a fixed
           zero at contact); the lag with the smallest relative residual wins.  Fixing the zero at
           contact is what makes a touch that comes after the visual contact (an injected delay, a
           touch not caused by the point) lose: a pure shape or Pearson comparison cannot tell a
           shifted straight approach from the true one;
        3. contact: the observed distance at the touch onset is no more than the recalled contact
           distance plus ``level_tol_m`` (a touch while the point is far from the target is
           rejected);
        4. optionally (``phi_tol_deg`` set), the recalled approach direction within ``phi_tol_deg``
           of the candidate's mean direction over the window.
      The consistent candidate with the highest score is the source; none consistent -> ``None``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field

from bodyschema.config import Config, param
from bodyschema.errors import InputError
from bodyschema.models.coding import GaussianCode
from bodyschema.models.gating_network import GatingNetwork, GNNConfig
from bodyschema.models.nonmonotone_network import NNNConfig, NonmonotoneNetwork

__all__ = [
    "MemoryConfig",
    "RationalizationConfig",
    "VisuotactileMemory",
    "RecalledPattern",
    "CandidateScore",
    "Decision",
    "recall_correlation",
    "integrate_touch",
    "latch",
]

FloatArray = NDArray[np.float64]


class RationalizationConfig(Config):
    """Thresholds of the consistency test between a recalled and an observed visual pattern."""

    r_min: float = param(
        0.8, unit="", doc="minimum Pearson r of recalled vs observed d over the recall window", ge=-1, le=1
    )
    lag_tol_s: float = param(
        0.25, unit="s", doc="largest accepted best-matching lag (five 50 ms samples)", ge=0
    )
    max_lag_s: float = param(1.0, unit="s", doc="lags searched on each side of zero", gt=0)
    fit_window_s: float = param(
        0.6,
        unit="s",
        doc="final part of the recall window used for the lag fit (a shorter window is less sensitive to "
        "the difference in speed profile between a hand reach and a stick swing)",
        gt=0,
    )
    level_tol_m: float = param(
        0.03,
        unit="m",
        doc="observed distance at touch onset may exceed the recalled contact distance by this",
        ge=0,
    )
    phi_tol_deg: float | None = param(
        None,
        unit="deg",
        doc="if set, recalled vs observed approach direction must agree within this (None: not used, the "
        "switch pattern of a stick hit need not match the hand's)",
    )
    min_window_samples: int = param(
        5, unit="", doc="fewest samples in a recall window to decide at all", ge=3
    )


class MemoryConfig(Config):
    """Parameters of the visuo-tactile memory."""

    delay_s: float = param(
        1.5,
        unit="s",
        paper=1.5,
        doc="delay of the visual learning signal behind touch (section 5: 1500 ms)",
        ge=0,
    )
    d_range: tuple[float, float] | None = param(
        None,
        unit="m",
        doc="coded distance range [lo, hi]; None: the range of the learned (delayed) distances, so the "
        "20 kernels resolve the approach actually seen",
    )
    p_max: float | None = param(
        None, unit="s", doc="upper end of the coded p range [0, p_max]; None: the largest learned p"
    )
    n_d: int = param(20, unit="", paper=20, doc="NNN neurons coding d[t]", ge=2)
    n_p: int = param(20, unit="", paper=20, doc="NNN neurons coding p[t]", ge=2)
    code_width: float = param(
        4.0,
        unit="kernel spacings",
        doc="std of the NNN's Gaussian kernels (about a third of neurons active)",
        gt=0,
    )
    nnn: NNNConfig = Field(default_factory=NNNConfig)
    gnn: GNNConfig = Field(default_factory=GNNConfig)
    rationalization: RationalizationConfig = Field(default_factory=RationalizationConfig)


@dataclass(frozen=True)
class RecalledPattern:
    """A visual pattern recalled from touch alone (Fig. 12), on the input's time axis.

    Attributes:
        t: Sample times [s], shape (T,).
        d_hat: Recalled distance [m] at visual time ``t`` (the delay undone), shape (T,); NaN
            outside the recall window.
        phi_hat: Recalled approach direction [rad, in [0, 2 pi)], shape (T,); NaN outside.
        p: Eq. (3) integrated touch [s], shape (T,).
        d_hat_delayed: The NNN's recalled distance at each touch time (the delayed visual signal),
            shape (T,); NaN before the onset.
        onset_s: Time of the first closed switch [s], or NaN without touch.
        window: Boolean mask of the recall window ``[onset - delay, onset]``, shape (T,).
    """

    t: FloatArray
    d_hat: FloatArray
    phi_hat: FloatArray
    p: FloatArray
    d_hat_delayed: FloatArray
    onset_s: float
    window: NDArray[np.bool_]


@dataclass(frozen=True)
class CandidateScore:
    """How one candidate visual point compares with the recalled pattern.

    Attributes:
        score: Pearson r of recalled vs observed d over the recall window (NaN if undefined).
        lag_s: Best-matching lag [s] (observation later than recall is positive).
        contact_distance_m: Observed distance at the touch onset [m].
        recalled_contact_m: Recalled distance at the touch onset [m].
        phi_error_deg: Recalled vs observed mean approach direction [deg] (NaN if unavailable).
        consistent: All tests passed.
        reason: Why not, or ``"consistent"``.
    """

    score: float
    lag_s: float
    contact_distance_m: float
    recalled_contact_m: float
    phi_error_deg: float
    consistent: bool
    reason: str


@dataclass(frozen=True)
class Decision:
    """The outcome of rationalization.

    Attributes:
        source: Name of the candidate the touch is attributed to, or ``None``.
        scores: Candidate name -> score (Pearson r over the recall window).
        threshold: The ``r_min`` the scores were held to.
        consistent: Whether any candidate was consistent (``source is not None``).
        details: Candidate name -> :class:`CandidateScore`.
        recalled: The recalled pattern the candidates were compared with.
    """

    source: str | None
    scores: dict[str, float]
    threshold: float
    consistent: bool
    details: dict[str, CandidateScore] = field(default_factory=dict)
    recalled: RecalledPattern | None = None


def recall_correlation(d_hat: ArrayLike, d_obs: ArrayLike) -> float:
    """Pearson r between a recalled and an observed distance pattern over their common finite samples.

    Args:
        d_hat: Recalled distances [m], shape (T,) (NaN where not recalled).
        d_obs: Observed distances [m], shape (T,).

    Returns:
        r in [-1, 1], or NaN with fewer than 3 common samples or a constant pattern.
    """
    a = np.asarray(d_hat, dtype=float)
    b = np.asarray(d_obs, dtype=float)
    if a.shape != b.shape:
        raise InputError(f"d_hat shape {a.shape} and d_obs shape {b.shape} differ")
    ok = np.isfinite(a) & np.isfinite(b)
    if ok.sum() < 3:
        return float("nan")
    a, b = a[ok] - a[ok].mean(), b[ok] - b[ok].mean()
    den = np.sqrt((a * a).sum() * (b * b).sum())
    return float((a * b).sum() / den) if den > 1e-15 else float("nan")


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


def _circ_mean(a: FloatArray) -> float:
    a = a[np.isfinite(a)]
    if a.size == 0:
        return float("nan")
    return float(np.arctan2(np.sin(a).mean(), np.cos(a).mean()) % (2 * np.pi))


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
        phi_const = _circ_mean(phi_rec)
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
            details[name] = self._compare(rec, dc, pc, rc)
        scores = {k: v.score for k, v in details.items()}
        ok = [k for k, v in details.items() if v.consistent]
        source = max(ok, key=lambda k: scores[k]) if ok else None
        return Decision(source, scores, rc.r_min, source is not None, details, rec)

    def _compare(
        self, rec: RecalledPattern, d: FloatArray, phi: FloatArray, rc: RationalizationConfig
    ) -> CandidateScore:
        nan = float("nan")
        w = np.flatnonzero(rec.window & np.isfinite(rec.d_hat))
        if not np.isfinite(rec.onset_s):
            return CandidateScore(nan, nan, nan, nan, nan, False, "no touch")
        if len(w) < rc.min_window_samples:
            return CandidateScore(nan, nan, nan, nan, nan, False, "recall window too short")
        tt = rec.t
        a = rec.d_hat[w]
        r0 = recall_correlation(a, d[w])
        contact_obs = float(np.interp(rec.onset_s, tt, d))
        contact_rec = float(a[-1])
        # timing: anchored, scale-free fit over lags, on the final part of the window
        step = float(np.median(np.diff(tt)))
        keep = tt[w] >= tt[w[-1]] - rc.fit_window_s - 1e-9
        w, a = w[keep], a[keep]
        kmax = int(round(rc.max_lag_s / step))
        lo, hi = max(0, w[0] - kmax), min(len(tt), w[-1] + kmax + 1)
        m = np.nanmin(d[lo:hi]) if np.isfinite(d[lo:hi]).any() else nan
        x = a - contact_rec
        xx = float(x @ x)
        best_k, best_res = 0, np.inf
        for k in range(-kmax, kmax + 1):
            idx = w + k
            if idx[0] < 0 or idx[-1] >= len(tt):
                continue
            yk = d[idx] - m
            if not np.all(np.isfinite(yk)):
                continue
            g = max(0.0, float(x @ yk) / xx) if xx > 0 else 0.0
            den = float(yk @ yk)
            res = float(((yk - g * x) ** 2).sum() / den) if den > 0 else np.inf
            if res < best_res - 1e-12 or (abs(res - best_res) <= 1e-12 and abs(k) < abs(best_k)):
                best_k, best_res = k, res
        lag = best_k * step if np.isfinite(best_res) else nan
        phi_obs = _circ_mean(phi[w])
        phi_rec = _circ_mean(rec.phi_hat[w])
        dphi = abs((phi_obs - phi_rec + np.pi) % (2 * np.pi) - np.pi)
        phi_err = float(np.rad2deg(dphi)) if np.isfinite(dphi) else nan
        if not np.isfinite(r0) or r0 < rc.r_min:
            reason = f"time-correlation r={r0:.2f} < {rc.r_min}"
        elif not np.isfinite(lag) or abs(lag) > rc.lag_tol_s + 1e-9:
            reason = f"best-matching lag {lag:+.2f} s beyond ±{rc.lag_tol_s} s"
        elif not contact_obs <= contact_rec + rc.level_tol_m:
            reason = (
                f"distance at touch {contact_obs:.3f} m > recalled contact {contact_rec:.3f} m"
                f" + {rc.level_tol_m}"
            )
        elif rc.phi_tol_deg is not None and not phi_err <= rc.phi_tol_deg:
            reason = f"approach direction off by {phi_err:.0f} deg > {rc.phi_tol_deg}"
        else:
            reason = "consistent"
        return CandidateScore(r0, lag, contact_obs, contact_rec, phi_err, reason == "consistent", reason)

    def reset(self) -> None:
        """Forget all episodes."""
        self.gnn.reset()
        self.nnn.reset()
        self._episodes.clear()
        self._dirty = False
        self.d_code = self.p_code = None
