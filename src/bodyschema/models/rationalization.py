"""Rationalization: which seen point a touch came from, by comparing recalled vision with observed vision.

"If putative tactile signals are input into the associative network, the robot can recall the
visual images of approach and contact ... The recalled patterns were time-correlated with the
visual patterns obtained when the robot swung a stick and hit the target" (tool-use paper,
section 5).  The visuo-tactile memory (:mod:`~bodyschema.models.visuotactile_memory`) recalls a
:class:`RecalledPattern` from touch alone; :func:`compare` holds it against what one candidate
visual point (the hand, the stick's tip) actually did, and the memory attributes the touch to the
consistent candidate with the highest score (:class:`Decision`).

What we choose where the paper is silent: candidate ``c`` with observed distance ``d_c`` is
consistent when all of these hold (:class:`RationalizationConfig` holds the thresholds):

1. time-correlation: Pearson ``r`` of recalled and observed ``d`` over the recall window
   ``>= r_min`` (this ``r`` is the candidate's score, :func:`recall_correlation`);
2. timing: the lag that best matches the recalled approach to the observation is within
   ``lag_tol_s`` of zero (:func:`best_lag`), or of the recall's own lag on the robot's own on-time
   touches (``lag_zero``, :func:`~bodyschema.behaviour.hit_judge.own_lag`). For every lag ``tau`` in
   ``[-max_lag, max_lag]`` the observation over the shifted window, measured from the candidate's
   closest approach ``m``, is fitted by a non-negative multiple of the recalled approach measured
   from its contact value (``d_c(t + tau) - m ~ g (d_hat(t) - d_hat(t_on))``: a free speed ratio
   ``g``, a fixed zero at contact); the lag with the smallest relative residual wins. Fixing the
   zero at contact is what makes a touch that comes after the visual contact (an injected delay, a
   touch not caused by the point) lose: a pure shape or Pearson comparison cannot tell a shifted
   straight approach from the true one;
3. contact: the observed distance at the touch onset is no more than the recalled contact
   distance plus ``level_tol_m`` (a touch while the point is far from the target is rejected);
4. direction (``phi_tol_deg``, None switches it off): the GNN's recalled approach direction within
   ``phi_tol_deg`` of the candidate's mean direction over the window: "the visual patterns d[t] and
   phi[t] are extracted from the NNN through the GNN" and both must agree with what was seen.

The tolerances were set on synthetic streams (tests): at zero delay the best lag came out within
-0.1..+0.2 s for approach profiles from concave to convex, and at 0.5 s delay within -0.6..-0.3 s,
so ``lag_tol_s = 0.25`` separates them; delays of 0.25 s and less are accepted.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import model_validator

from bodyschema.config import Config, param
from bodyschema.errors import InputError

__all__ = [
    "RationalizationConfig",
    "RecalledPattern",
    "CandidateScore",
    "Decision",
    "recall_correlation",
    "circular_mean",
    "best_lag",
    "compare",
]

FloatArray = NDArray[np.float64]


class RationalizationConfig(Config):
    """Thresholds of the consistency test between a recalled and an observed visual pattern."""

    r_min: float = param(
        0.6,
        unit="",
        doc="minimum Pearson r of recalled vs observed d over the recall window. Settled at the value the "
        "tool-use robot was measured with (the generic 0.8 of earlier versions was overridden by the "
        "experiment): the recall of a bare-hand approach matches the hand's own approach with r ~ 0.93, "
        "but a stick swing approaches faster and straighter than a curved reach, so a true stick hit "
        "scores r ~ 0.75-0.9; the timing itself is judged by the lag and contact tests, which reject "
        "injected delays of 0.5 s and more at any r",
        ge=-1,
        le=1,
    )
    lag_tol_s: float = param(
        0.25,
        unit="s",
        doc="largest accepted best-matching lag (five 50 ms samples); at most 5 s; at most max_lag_s",
        ge=0,
        le=5,
    )
    max_lag_s: float = param(1.0, unit="s", doc="lags searched on each side of zero; at most 5 s", gt=0, le=5)
    lag_zero: Literal["own_reaches", "zero"] = param(
        "own_reaches",
        doc="where the timing test's zero lies: 'own_reaches', the median best lag of the bare hand on "
        "the memory's own training reaches, whose touch it knows was on time (ours: the recall's timing "
        "is off by 0.10-0.35 s by seed, measured alike on the hand's reaches and on the stick's on-time "
        "hits, and 0.5 s-late hits then passed at -0.15 s); 'zero', the lag itself",
    )
    fit_window_s: float = param(
        0.6,
        unit="s",
        doc="final part of the recall window used for the lag fit (a shorter window is less sensitive to "
        "the difference in speed profile between a hand reach and a stick swing)"
        "; at most 10 s",
        gt=0,
        le=10,
    )
    level_tol_m: float = param(
        0.01,
        unit="m",
        doc="observed distance at touch onset may exceed the recalled contact distance by this. Settled "
        "at the tool-use robot's 1 cm (earlier versions defaulted to 3 cm and the experiment overrode "
        "it): a touch on the stick's shaft leaves the tip several centimetres from the target, and the "
        "hand's and the tip's contact distances differ by the 6 mm between their radii"
        "; at most 0.5 m",
        ge=0,
        le=0.5,
    )
    phi_tol_deg: float | None = param(
        90.0,
        unit="deg",
        doc="recalled (GNN) vs observed approach direction must agree within this (None: not used). The "
        "GNN recalls a direction from which switch closed; the bare hand learned two directions per "
        "switch (60/90 and 240/270 deg), so the recall says on which side of the palm the target came: "
        "90 deg is 'the same half-plane'. Measured (quick, seeds 0-2): true stick-tip hits 39-80 deg off "
        "the recall, hits with the switches crossed 100-140 deg. Settled from None (issue 12: the GNN "
        "took part in no decision)"
        "; at most 180 deg (any direction agrees)",
        gt=0,
        le=180,
    )
    min_window_samples: int = param(
        5,
        unit="",
        doc="fewest samples in a recall window to decide at all; at most 200 samples",
        ge=3,
        le=200,
    )

    @model_validator(mode="after")
    def _lag_inside_search(self) -> RationalizationConfig:
        if self.lag_tol_s > self.max_lag_s:
            raise ValueError(
                f"memory.rationalization.lag_tol_s={self.lag_tol_s:g} exceeds max_lag_s={self.max_lag_s:g}: "
                "the accepted lag must lie inside the lags searched"
            )
        return self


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

    @property
    def direction_only(self) -> bool:
        """Rejected by the approach direction alone: every distance test (1-3) passed, test 4 failed."""
        return self.reason.startswith("approach direction")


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

    def rejected_by_direction(self, name: str) -> bool:
        """Whether ``name`` would have been accepted on the distance profile d alone and the GNN's
        recalled direction rejected it (so the touch was not attributed to it)."""
        det = self.details.get(name)
        return det is not None and det.direction_only and self.source != name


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


def circular_mean(a: FloatArray) -> float:
    """Mean direction of the finite angles in ``a`` [rad], in [0, 2 pi); NaN if none is finite."""
    a = a[np.isfinite(a)]
    if a.size == 0:
        return float("nan")
    return float(np.arctan2(np.sin(a).mean(), np.cos(a).mean()) % (2 * np.pi))


def best_lag(recalled: FloatArray, d: FloatArray, w: np.ndarray, kmax: int) -> tuple[int, float]:
    """Test 2's anchored, scale-free fit: the sample lag that best maps the recall onto the observation.

    Args:
        recalled: Recalled approach measured from its contact value, ``d_hat(t) - d_hat(t_on)`` [m],
            over the window samples ``w``, shape (W,).
        d: The candidate's observed distance [m] on the full time axis, shape (T,).
        w: Indices of the window samples into ``d``, shape (W,), increasing.
        kmax: Largest lag tried on each side, samples.

    Returns:
        ``(k, residual)``: the best lag in samples (ties go to the smaller ``|k|``) and its relative
        residual ``|y - g x|^2 / |y|^2``; ``residual`` is inf when no lag could be fitted.
    """
    lo, hi = max(0, w[0] - kmax), min(len(d), w[-1] + kmax + 1)
    m = np.nanmin(d[lo:hi]) if np.isfinite(d[lo:hi]).any() else float("nan")
    x = recalled
    xx = float(x @ x)
    best_k, best_res = 0, np.inf
    for k in range(-kmax, kmax + 1):
        idx = w + k
        if idx[0] < 0 or idx[-1] >= len(d):
            continue
        yk = d[idx] - m
        if not np.all(np.isfinite(yk)):
            continue
        g = max(0.0, float(x @ yk) / xx) if xx > 0 else 0.0
        den = float(yk @ yk)
        res = float(((yk - g * x) ** 2).sum() / den) if den > 0 else np.inf
        if res < best_res - 1e-12 or (abs(res - best_res) <= 1e-12 and abs(k) < abs(best_k)):
            best_k, best_res = k, res
    return best_k, float(best_res)


def compare(
    rec: RecalledPattern, d: FloatArray, phi: FloatArray, rc: RationalizationConfig, lag_zero_s: float = 0.0
) -> CandidateScore:
    """Hold one candidate's observation against the recalled pattern (tests 1-4 of the module docstring).

    Args:
        rec: The pattern recalled from the touch.
        d: The candidate's observed distance to the target [m], shape (T,) on ``rec.t``.
        phi: The candidate's observed approach direction [rad], shape (T,).
        rc: The thresholds.
        lag_zero_s: Where the timing test's zero lies, s (``rc.lag_zero``: the memory's own reaches'
            best lag; the lag is accepted within ``rc.lag_tol_s`` of it).

    Returns:
        The candidate's score, each test's measurement, and whether (or why not) it is consistent.
    """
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
    best_k, best_res = best_lag(a - contact_rec, d, w, int(round(rc.max_lag_s / step)))
    lag = best_k * step if np.isfinite(best_res) else nan
    phi_obs = circular_mean(phi[w])
    phi_rec = circular_mean(rec.phi_hat[w])
    dphi = abs((phi_obs - phi_rec + np.pi) % (2 * np.pi) - np.pi)
    phi_err = float(np.rad2deg(dphi)) if np.isfinite(dphi) else nan
    if not np.isfinite(r0) or r0 < rc.r_min:
        reason = f"time-correlation r={r0:.2f} < {rc.r_min}"
    elif not np.isfinite(lag) or abs(lag - lag_zero_s) > rc.lag_tol_s + 1e-9:
        reason = f"best-matching lag {lag:+.2f} s beyond {lag_zero_s:+.2f} ± {rc.lag_tol_s} s"
    elif not contact_obs <= contact_rec + rc.level_tol_m:
        reason = (
            f"distance at touch {contact_obs:.3f} m > recalled contact {contact_rec:.3f} m + {rc.level_tol_m}"
        )
    elif rc.phi_tol_deg is not None and not phi_err <= rc.phi_tol_deg:
        reason = f"approach direction off by {phi_err:.0f} deg > {rc.phi_tol_deg}"
    else:
        reason = "consistent"
    return CandidateScore(r0, lag, contact_obs, contact_rec, phi_err, reason == "consistent", reason)
