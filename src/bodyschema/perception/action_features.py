"""Visual and proprioceptive action features, and the vision code (paper section IV-A, IV-B, Table III).

Image coordinates are normalised as in the paper: the origin is the image centre and the distance
from the centre to a corner is 1, so every distance lies in [0, 2].  With ``x_e`` the effector's and
``x_t`` the target's position, and ``x_n``, ``x_f`` the near and far sides::

    d_e = |x_t - x_e|  (7)      d_n = |x_t - x_n|  (8)      d_f = |x_t - x_f|  (9)
    v_t = |dx_t/dt|    (10)     v_e = |dx_e/dt|    (11)
    T_i = sum_j T_ij   (12)     v_hi = |dq_hi/dt|  (13)     v_ai = |dq_ai/dt|  (14)

The near side is the side from which the acting agent's arm comes (the image border its arm
enters), the far side its opposite; both are points at distance ``side_radius`` (default 1, the
corner distance) from the centre along that axis, so a target at the centre is at distance 1 from
both, as the paper says.  They are adapted to every demonstrator; instead of a border's
midpoint they may lie in the direction the effector approached from (:func:`approach_points`) or
where the agent's arm enters the image (:func:`entry_points`).

The vision code averages the initial and final 10% of each profile (the parts that include the
first and the last sample) and thresholds them by a step function: 0.5 for target-effector, 0.85
for target-near and target-far.  A code is (initial, final) x (d_e, d_n, d_f), 6 bits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bodyschema.errors import InputError

__all__ = [
    "SIDES",
    "normalise",
    "to_pixels",
    "side_points",
    "near_side",
    "approach_points",
    "entry_points",
    "FeatureProfile",
    "features",
    "vision_code",
    "vision_margins",
    "reach_scale",
    "observation_window",
    "stream_windows",
    "touch_profile",
]

SIDES: dict[str, np.ndarray] = {
    "left": np.array([-1.0, 0.0]),
    "right": np.array([1.0, 0.0]),
    "top": np.array([0.0, -1.0]),
    "bottom": np.array([0.0, 1.0]),
}
REACH_RANGE = (0.4, 1.0)  # bounds of reach_scale: a window's effector range, normalised distance
_OPPOSITE = {"left": "right", "right": "left", "top": "bottom", "bottom": "top"}


def normalise(points: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Pixel (x, y) -> normalised coordinates (centre 0, corner distance 1); shape kept (..., 2)."""
    h, w = shape
    half_diag = 0.5 * float(np.hypot(w, h))
    p = np.asarray(points, float)
    return (p - np.array([w / 2.0, h / 2.0])) / half_diag


def to_pixels(points: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Normalised coordinates -> pixel (x, y), the inverse of :func:`normalise`; shape kept (..., 2)."""
    h, w = shape
    half_diag = 0.5 * float(np.hypot(w, h))
    return np.array([w / 2.0, h / 2.0]) + np.asarray(points, float) * half_diag


def side_points(side: str, radius: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """The near and far points (normalised) for an agent whose arm comes from ``side``."""
    if side not in SIDES:
        raise InputError(f"side {side!r}: expected one of {sorted(SIDES)}")
    return SIDES[side] * radius, SIDES[_OPPOSITE[side]] * radius


def near_side(mask: np.ndarray, band: int = 4) -> str | None:
    """The image border most covered by an agent's pixels (where its arm enters), or None."""
    m = np.asarray(mask, bool)
    counts = {
        "left": int(m[:, :band].sum()),
        "right": int(m[:, -band:].sum()),
        "top": int(m[:band, :].sum()),
        "bottom": int(m[-band:, :].sum()),
    }
    side = max(counts, key=counts.__getitem__)
    return side if counts[side] > 0 else None


def approach_points(
    x_e: np.ndarray, x_t: np.ndarray, start: int, radius: float = 1.0, min_distance: float = 0.2
) -> tuple[np.ndarray, np.ndarray] | None:
    """Near and far points from the direction the effector approached the target from.

    The paper adapts the near and far sides "with respect to the direction of approach of the
    effector".  The approach direction is the unit vector from the target, where it was when the
    action started (sample ``start``), to the effector's mean position over its first three seen
    samples (where it came from); the near point lies at ``radius`` from the image centre along
    that direction, the far point opposite, so a target at the centre is at ``radius`` from both.

    Args:
        x_e: Effector track (n, 2), normalised, NaN where not seen.
        x_t: Target track (n, 2), normalised (NaN where not found).
        start: Sample at which the action starts.
        radius: Distance of the points from the centre.
        min_distance: The effector must first be seen at least this far from the target, or the
            direction is undefined (None is returned).

    Returns:
        ``(x_n, x_f)``, each (2,), or None when no direction can be read.
    """
    xe, xt = np.asarray(x_e, float).reshape(-1, 2), np.asarray(x_t, float).reshape(-1, 2)
    if not 0 <= start < len(xt) or not np.all(np.isfinite(xt[start])):
        return None
    seen = np.nonzero(np.all(np.isfinite(xe[: start + 1]), axis=1))[0][:3]
    if len(seen) == 0:
        return None
    d = xe[seen].mean(axis=0) - xt[start]
    norm = float(np.linalg.norm(d))
    if norm < min_distance:
        return None
    u = d / norm
    return u * radius, -u * radius


def entry_points(
    mask: np.ndarray, radius: float = 1.0, band: int = 4
) -> tuple[np.ndarray, np.ndarray] | None:
    """Near and far points from where an agent's arm enters the image.

    The arm's pixels (``mask``, accumulated over the stream) within ``band`` pixels of the image
    border are where it comes into view; the near point lies at ``radius`` from the image centre
    in the direction of their centroid, the far point opposite.  An arm that enters across a
    corner (a person standing at the table's corner is seen coming in over both the top and the
    side border) gets a near point towards that corner, not the midpoint of whichever border it
    happens to cover a few pixels more of (:func:`near_side`).

    Args:
        mask: The agent's moving-arm pixels (H, W) bool.
        radius: Distance of the points from the centre.
        band: Width of the border band [px].

    Returns:
        ``(x_n, x_f)`` normalised, each (2,), or None when the arm never touched the border.
    """
    m = np.asarray(mask, bool)
    h, w = m.shape
    edge = np.zeros_like(m)
    edge[:band, :] = edge[-band:, :] = edge[:, :band] = edge[:, -band:] = True
    ys, xs = np.nonzero(m & edge)
    if len(xs) == 0:
        return None
    d = normalise(np.array([xs.mean(), ys.mean()]), (h, w))
    norm = float(np.linalg.norm(d))
    if norm < 1e-6:
        return None
    u = d / norm
    return u * radius, -u * radius


@dataclass
class FeatureProfile:
    """Feature time series of one observed action.

    Attributes:
        t: Sample times [s] (n,).
        d_e, d_n, d_f: Distances (7)-(9), normalised (n,).
        v_t, v_e: Speeds (10)-(11) [normalised units / s] (n,).
        side: The near side used.
    """

    t: np.ndarray
    d_e: np.ndarray
    d_n: np.ndarray
    d_f: np.ndarray
    v_t: np.ndarray
    v_e: np.ndarray
    side: str

    def __len__(self) -> int:
        return len(self.t)

    def as_array(self) -> np.ndarray:
        """(n, 5): d_e, d_n, d_f, v_t, v_e."""
        return np.stack([self.d_e, self.d_n, self.d_f, self.v_t, self.v_e], axis=1)


def features(
    t: np.ndarray,
    x_t: np.ndarray,
    x_e: np.ndarray,
    side: str,
    side_radius: float = 1.0,
    points: tuple[np.ndarray, np.ndarray] | None = None,
) -> FeatureProfile:
    """Eqs. (7)-(11) from normalised target and effector tracks.

    Args:
        t: Times (n,) [s].
        x_t: Target positions (n, 2), normalised.
        x_e: Effector positions (n, 2), normalised.
        side: Near side of the acting agent (its name is recorded).
        side_radius: Distance of the near/far points from the centre.
        points: The near and far points (normalised), when they come from the approach
            (:func:`approach_points`) instead of the side's border midpoint.
    """
    t = np.asarray(t, float)
    xt, xe = np.asarray(x_t, float).reshape(-1, 2), np.asarray(x_e, float).reshape(-1, 2)
    if not (len(t) == len(xt) == len(xe)) or len(t) < 2:
        raise InputError(f"tracks of lengths {len(t)}, {len(xt)}, {len(xe)}: expected equal lengths >= 2")
    xn, xf = side_points(side, side_radius) if points is None else points
    dt = np.gradient(t)
    dt[dt <= 0] = 1e-9
    return FeatureProfile(
        t=t,
        d_e=np.linalg.norm(xt - xe, axis=1),
        d_n=np.linalg.norm(xt - xn, axis=1),
        d_f=np.linalg.norm(xt - xf, axis=1),
        v_t=np.linalg.norm(np.gradient(xt, axis=0), axis=1) / dt,
        v_e=np.linalg.norm(np.gradient(xe, axis=0), axis=1) / dt,
        side=side,
    )


def reach_scale(d_e: np.ndarray) -> float:
    """How far the effector came from in one window: the 90th percentile of ``d_e`` (n,), clipped to
    [:data:`REACH_RANGE`]; 1 for an effector that comes from a corner's distance or farther."""
    d = np.asarray(d_e, float)
    d = d[np.isfinite(d)]
    if len(d) == 0:
        return 1.0
    return float(np.clip(np.percentile(d, 90), *REACH_RANGE))


def vision_margins(
    profile: FeatureProfile,
    fraction: float = 0.1,
    effector_threshold: float = 0.5,
    side_threshold: float = 0.85,
    effector_scale: str = "fixed",
) -> np.ndarray:
    """How clearly each bit of the vision code was seen: (mean - threshold) / threshold, shape (2, 3).

    The means and thresholds are :func:`vision_code`'s; a bit is 1 where its margin is positive,
    and a margin near 0 is a bit the observation barely decided.
    """
    n = len(profile)
    if n < 2:
        raise InputError(f"profile of {n} samples: expected at least 2")
    if effector_scale not in ("fixed", "reach"):
        raise InputError(f"effector_scale {effector_scale!r}: expected 'fixed' or 'reach'")
    te = effector_threshold * (reach_scale(profile.d_e) if effector_scale == "reach" else 1.0)
    thr = np.array([te, side_threshold, side_threshold])
    k = max(1, int(round(fraction * n)))
    rows = []
    for sl in (slice(0, k), slice(n - k, n)):
        means = np.array([np.mean(profile.d_e[sl]), np.mean(profile.d_n[sl]), np.mean(profile.d_f[sl])])
        rows.append((means - thr) / thr)
    return np.asarray(rows, float)


def vision_code(
    profile: FeatureProfile,
    fraction: float = 0.1,
    effector_threshold: float = 0.5,
    side_threshold: float = 0.85,
    effector_scale: str = "fixed",
) -> np.ndarray:
    """Table III's code: (initial, final) x (target-effector, target-near, target-far), shape (2, 3) uint8.

    Each entry is the step function of the mean over the initial / final ``fraction`` of the
    profile (at least one sample) minus its threshold.  With ``effector_scale="reach"`` the
    target-effector threshold is ``effector_threshold`` times :func:`reach_scale` of the window
    (the paper: "the threshold can be determined automatically"): an effector counts as away from
    the target when it is farther than half the distance it came from, wherever its agent's hand
    rests; ``"fixed"`` uses ``effector_threshold`` as it is.
    """
    m = vision_margins(profile, fraction, effector_threshold, side_threshold, effector_scale)
    return (m > 0).astype(np.uint8)


def observation_window(
    d_e: np.ndarray,
    activity: np.ndarray,
    start_distance: float,
    still_samples: int,
    valid: np.ndarray | None = None,
) -> tuple[int, int] | None:
    """Start and end sample of an observed action, detected from the features.

    The action starts at the first sample where an effector is seen (``valid``) within
    ``start_distance`` of the target; it ends once the scene has been still (``activity`` False)
    for ``still_samples`` samples after some activity, or at the last sample.

    Returns:
        ``(start, stop)`` with ``stop`` exclusive, or None if nothing starts.
    """
    de = np.asarray(d_e, float)
    act = np.asarray(activity, bool)
    ok = np.isfinite(de) if valid is None else (np.asarray(valid, bool) & np.isfinite(de))
    cand = np.nonzero(ok & (de < start_distance))[0]
    if len(cand) == 0:
        return None
    start = int(cand[0])
    seen_activity = False
    still = 0
    for i in range(start, len(de)):
        if act[i]:
            seen_activity, still = True, 0
        else:
            still += 1
            if seen_activity and still >= still_samples:
                return start, i + 1
    if not seen_activity:
        return None
    return start, len(de)


def stream_windows(
    d_e: np.ndarray,
    activity: np.ndarray,
    start_distance: float,
    still_samples: int,
    valid: np.ndarray | None = None,
    min_samples: int = 3,
) -> list[tuple[int, int]]:
    """Every action window of a continuous stream, in order (onsets and ends found, not given).

    An onset is a sample with activity where an effector is seen (``valid``) within
    ``start_distance`` of the target; its window ends once the scene has been still for
    ``still_samples`` samples (or at the stream's end), and the next onset is searched from there.
    Windows shorter than ``min_samples`` are dropped.

    Args:
        d_e: Target-effector distance per sample (n,) (normalised; inf or NaN where unknown).
        activity: Whether anything moved at each sample (n,) bool.
        start_distance: ``d_e`` below which an action may start.
        still_samples: Still samples that end an action (at least 1).
        valid: Samples where target and effector are known (n,) bool (default: finite ``d_e``).
        min_samples: Shortest window kept.

    Returns:
        ``[(start, stop), ...]`` sample indices, ``stop`` exclusive, non-overlapping, ascending.
    """
    de = np.asarray(d_e, float)
    act = np.asarray(activity, bool)
    if de.shape != act.shape:
        raise InputError(f"d_e of shape {de.shape} and activity of shape {act.shape}: expected equal shapes")
    ok = np.isfinite(de) if valid is None else (np.asarray(valid, bool) & np.isfinite(de))
    onset = ok & (de < start_distance) & act
    out: list[tuple[int, int]] = []
    pos, n, need = 0, len(de), max(1, int(still_samples))
    while pos < n:
        cand = np.nonzero(onset[pos:])[0]
        if len(cand) == 0:
            break
        start = pos + int(cand[0])
        stop, still = n, 0
        for i in range(start, n):
            still = 0 if act[i] else still + 1
            if still >= need:
                stop = i + 1
                break
        if stop - start >= min_samples:
            out.append((start, stop))
        pos = stop
    return out


def touch_profile(taxels: np.ndarray) -> np.ndarray:
    """Eq. (12): ``T_i = sum_j T_ij`` per finger, from taxels (n, fingers, taxels) -> (n, fingers)."""
    t = np.asarray(taxels, float)
    if t.ndim != 3:
        raise InputError(f"taxel readings of shape {t.shape}: expected (samples, fingers, taxels)")
    return t.sum(axis=2)
