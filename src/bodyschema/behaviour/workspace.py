"""Where the planar arm's effectors can reach: zones of the workspace and test targets in them.

The tool-use test (paper Fig. 15) asks the robot to decide, for each target, whether its hand can
reach it, whether it needs the stick, or whether neither can.  The ground truth for that decision is
geometric: a target centre at distance ``rho`` from the shoulder is within reach of a point at
``L`` along the forearm (``L = l2`` for the hand, ``l2 + stick`` for the stick tip) when
``rho_min(L) <= rho <= l1 + L``, with ``rho_min`` set by the elbow's largest bend.  Test targets are
drawn from three zones with a margin from every zone boundary, so the true answer is unambiguous:

* ``hand``: reachable by the hand;
* ``stick``: beyond the hand, within the stick tip's reach;
* ``none``: beyond both (and still on the table, in the camera's view).

:func:`reach_zone` gives the same answer with the joint limits too.  The robot never sees this
module's answers: it decides by internally simulating its reaches
(:func:`bodyschema.behaviour.reaching.decide`); this module only grades the decision.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from bodyschema.behaviour.paths import start_posture
from bodyschema.errors import ConfigError

__all__ = [
    "Zones",
    "zones",
    "zone_of",
    "reach_zone",
    "sample_targets",
    "sample_uniform",
    "boundary_distance",
    "ZONE_NAMES",
]

ZONE_NAMES = ("hand", "stick", "none")
_CYCLE = ("hand", "stick", "stick", "none")


@dataclass(frozen=True)
class Zones:
    """Radial extent of each zone, m from the shoulder: ``{name: (rho_lo, rho_hi)}``."""

    bounds: dict[str, tuple[float, float]]
    angle_deg: tuple[float, float]


def _reach(l1: float, length: float, elbow_max_deg: float) -> tuple[float, float]:
    c = np.cos(np.radians(elbow_max_deg))
    rho_min = float(np.sqrt(l1**2 + length**2 + 2 * l1 * length * c))
    return rho_min, l1 + length


def zones(
    l1: float,
    l2: float,
    stick: float,
    *,
    elbow_max_deg: float = 150.0,
    margin: float = 0.02,
    none_width: float = 0.05,
    angle_deg: tuple[float, float] = (30.0, 150.0),
) -> Zones:
    """The three zones of a robot with links ``l1``, ``l2`` and a stick of length ``stick``.

    Args:
        l1: Upper-arm length, m.
        l2: Forearm length to the hand point, m.
        stick: Stick length beyond the hand point, m.
        elbow_max_deg: Largest elbow bend, deg (sets the inner edge of each reach).
        margin: Distance kept from every zone boundary, m.
        none_width: Radial width of the unreachable zone beyond the stick's reach, m.
        angle_deg: Directions from the shoulder (from +x, deg) targets are drawn from.

    Returns:
        The zones.

    Raises:
        ConfigError: If a zone is empty with these lengths and margin.
    """
    h_lo, h_hi = _reach(l1, l2, elbow_max_deg)
    s_lo, s_hi = _reach(l1, l2 + stick, elbow_max_deg)
    b = {
        "hand": (h_lo + margin, h_hi - margin),
        "stick": (max(h_hi, s_lo) + margin, s_hi - margin),
        "none": (s_hi + margin, s_hi + margin + none_width),
    }
    for name, (lo, hi) in b.items():
        if not lo < hi:
            raise ConfigError(
                f"the {name!r} zone is empty for l1={l1}, l2={l2}, stick={stick} m with a "
                f"{margin} m margin; use a longer stick or a smaller margin"
            )
    return Zones(bounds=b, angle_deg=angle_deg)


def zone_of(z: Zones, xy: np.ndarray) -> str | None:
    """The zone a target centre lies in (``None`` in a margin between zones)."""
    rho = float(np.hypot(*np.asarray(xy, float)))
    for name, (lo, hi) in z.bounds.items():
        if lo <= rho <= hi:
            return name
    return None


def reach_zone(
    target_xy: ArrayLike,
    l1: float,
    l2: float,
    stick_length: float,
    limits: np.ndarray,
) -> str:
    """Ground-truth zone of a target from the known kinematics and joint limits (for scoring).

    Args:
        target_xy: Target centre, shape (2,), m.
        l1: Upper-arm length, m.
        l2: Forearm length, m.
        stick_length: Stick length beyond the hand point, m.
        limits: Joint limits, shape (2, 2), rad.

    Returns:
        ``"hand"`` if the hand point can be put on the target centre within the joint limits,
        else ``"stick"`` if the stick tip can, else ``"none"``. Whether a Bezier path from a given
        posture along one of the approach directions gets there is a further question, which
        :func:`~bodyschema.behaviour.reaching.decide` answers by internal simulation.
    """
    if start_posture(l1, l2, target_xy, limits) is not None:
        return "hand"
    if start_posture(l1, l2 + stick_length, target_xy, limits) is not None:
        return "stick"
    return "none"


def sample_targets(
    z: Zones,
    n: int,
    rng: np.random.Generator,
    truth: Callable[[np.ndarray], str] | None = None,
    margin: float = 0.015,
    max_tries: int = 2_000,
) -> tuple[np.ndarray, list[str]]:
    """``n`` test targets cycling through the zones ``hand, stick, stick, none, hand, ...``.

    The stick zone gets half of the targets: reaching what the hand cannot is what the test is
    about.  With ``truth`` (e.g. :func:`reach_zone`, which also knows
    the joint limits) a drawn target is kept only if ``truth`` gives its zone at the target and at
    eight points ``margin`` around it, so every test target's answer is unambiguous.

    Args:
        z: The zones.
        n: Number of targets (>= 1).
        rng: Draws radius (uniform in the zone) and direction (uniform in ``angle_deg``).
        truth: Ground-truth zone of a table point, or ``None`` to use the radial zones alone.
        margin: Distance around a target that must lie in the same zone, m.
        max_tries: Draws per target before giving up.

    Returns:
        Target centres, shape (m, 2), m, and each target's zone; ``m < n`` when a zone has no
        unambiguous point that ``truth`` accepts (that zone's targets are left out).

    Raises:
        ConfigError: If ``n < 1`` or no zone has an unambiguous point.
    """
    if n < 1:
        raise ConfigError(f"protocol.n_test_targets={n}: need at least 1 test target")
    ring = margin * np.array([[np.cos(a), np.sin(a)] for a in np.linspace(0, 2 * np.pi, 8, endpoint=False)])
    xy: list[np.ndarray] = []
    names: list[str] = []
    empty: set[str] = set()
    for i in range(n):
        name = _CYCLE[i % len(_CYCLE)]
        if name in empty:
            continue
        lo, hi = z.bounds[name]
        for _ in range(max_tries):
            rho = rng.uniform(lo, hi)
            a = np.radians(rng.uniform(*z.angle_deg))
            p = np.array([rho * np.cos(a), rho * np.sin(a)])
            if truth is None or all(truth(q) == name for q in (p, *(p + ring))):
                xy.append(p)
                names.append(name)
                break
        else:
            empty.add(name)  # e.g. the unreachable zone of a long stick lies outside the camera's view
    if not names:
        raise ConfigError("no unambiguous test target could be drawn in any zone; check the arm and stick")
    return np.array(xy).reshape(-1, 2), names


def sample_uniform(
    n: int,
    lo: ArrayLike,
    hi: ArrayLike,
    rng: np.random.Generator,
    keep: Callable[[np.ndarray], bool] | None = None,
    max_tries: int = 100_000,
) -> np.ndarray:
    """``n`` points drawn uniformly over the rectangle ``[lo, hi]``, each kept only if ``keep`` accepts it.

    No margin from any zone boundary: the test asks the hard decisions too (issue 12).

    Args:
        n: Number of points (>= 1).
        lo: Lower corner, shape (2,), m.
        hi: Upper corner, shape (2,), m.
        rng: Draws the points.
        keep: Whether a point may be used (e.g. it does not overlap the robot), or ``None``.
        max_tries: Draws in all before giving up.

    Returns:
        Points, shape (n, 2), m.

    Raises:
        ConfigError: If fewer than ``n`` acceptable points were found in ``max_tries`` draws.
    """
    lo_a, hi_a = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    out: list[np.ndarray] = []
    for _ in range(max_tries):
        if len(out) >= n:
            break
        p = rng.uniform(lo_a, hi_a)
        if keep is None or keep(p):
            out.append(p)
    if len(out) < n:
        raise ConfigError(f"only {len(out)} of {n} test targets fit the table area; widen it")
    return np.array(out).reshape(-1, 2)


def boundary_distance(
    xy: ArrayLike,
    zone: Callable[[np.ndarray], str],
    max_m: float = 0.05,
    step_m: float = 0.001,
    n_dirs: int = 24,
) -> float:
    """Distance from ``xy`` to the nearest point whose zone differs (a zone boundary), to ``step_m``.

    Searched numerically on rings of growing radius (``n_dirs`` points each), so it holds for any
    zone function: radial reach limits, joint limits, a bent tool's reach.

    Args:
        xy: The point, shape (2,), m.
        zone: The zone of a point (e.g. :func:`reach_zone` with the arm's geometry).
        max_m: Largest distance searched, m (returned if no boundary is nearer).
        step_m: Radial step of the search, m.
        n_dirs: Directions on each ring.

    Returns:
        The distance, m, in ``[step_m, max_m]``.
    """
    p = np.asarray(xy, dtype=float)
    here = zone(p)
    ang = np.linspace(0.0, 2 * np.pi, n_dirs, endpoint=False)
    ring = np.c_[np.cos(ang), np.sin(ang)]
    for r in np.arange(step_m, max_m + 0.5 * step_m, step_m):
        if any(zone(q) != here for q in p + r * ring):
            return float(r)
    return float(max_m)
