"""Reaching by quadratic Bezier paths, simulated internally before they are executed (paper sec. 5).

The robot reaches a target by a quadratic Bezier curve from the effector's current (seen) position
``P0`` to the target ``P2`` whose end tangent points along the approach direction ``phi`` (the angle
between the line effector -> target and a horizontal line parallel to the torso, paper Fig. 6): the
control point is ``P1 = P2 - c (cos phi, sin phi)`` with ``c = control_fraction * |P2 - P0|``. The
paper's four directions are ``phi = 60, 90, 240, 270`` deg.

A path becomes a joint trajectory through a resolved-rate controller ``dtheta = J^-1(theta) dr``
(with a midpoint correction). ``J`` is the effector's Jacobian: ``J_h`` (eq. 9) for the hand, which
the robot knows, and ``J_h J_c`` for the stick tip, with the learned ``J_c`` passed in (eq. 12).
For the hand the forward kinematics closes the loop on the predicted position; for the stick the
robot knows no forward model, so the predicted tip position is integrated from the seen start
with the same Jacobian. Every path is first SIMULATED (kinematics only, no physics) and rejected
where it would cross a joint limit, meet a singular posture or demand a joint speed the servos
cannot give (paper Fig. 15 left: "the lines ending halfway indicate rejection ... due to the joint
limit"); one executable path is then executed on the embodiment (:func:`execute`).

:func:`decide` runs this for each available effector (hand first, then the stick) and says which
one reaches the target, or that none can: the paper's "the robot was able to judge whether the
target was reachable by the hand or if the stick had to be employed".

Example:
    >>> import numpy as np
    >>> hand = hand_effector(0.1, 0.1)
    >>> theta0 = np.radians([60.0, 100.0])
    >>> plans = plan_paths(hand, theta0, hand.forward(theta0), (0.02, 0.17),
    ...                    limits=np.radians([[0, 180], [0, 150]]))
    >>> [p.phi_deg for p in plans]
    [60.0, 90.0, 240.0, 270.0]
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from bodyschema.behaviour.recording import StepCallback, run_commands
from bodyschema.errors import InputError
from bodyschema.models import kinematics
from bodyschema.perception.markers import MarkerTracker

__all__ = [
    "PAPER_PHIS_DEG",
    "Effector",
    "hand_effector",
    "tool_effector",
    "bezier_path",
    "approach_direction",
    "approach_start",
    "start_posture",
    "arm_clearance",
    "reach_zone",
    "find_start",
    "PathPlan",
    "simulate_path",
    "plan_paths",
    "choose_plan",
    "Decision",
    "decide",
    "execute",
]

PAPER_PHIS_DEG: tuple[float, ...] = (60.0, 90.0, 240.0, 270.0)

JacobianFn = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Effector:
    """What the controller knows about one effector.

    Attributes:
        name: ``"hand"`` or ``"stick_tip"`` (the marker that is tracked).
        jacobian: ``theta (2,) rad -> d r / d theta (2, 2) m/rad``.
        forward: ``theta (2,) -> r (2,) m`` when the robot knows it (the hand), else ``None``.
    """

    name: str
    jacobian: JacobianFn
    forward: Callable[[np.ndarray], np.ndarray] | None = None


def _hand_jacobian(th: np.ndarray, l1: float, l2: float) -> np.ndarray:
    """Eq. (9) for one posture (scalar fast path of :func:`kinematics.jacobian`)."""
    a1 = float(th[0])
    a12 = a1 + float(th[1])
    s1, c1, s12, c12 = math.sin(a1), math.cos(a1), math.sin(a12), math.cos(a12)
    return np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])


def _hand_forward(th: np.ndarray, l1: float, l2: float) -> np.ndarray:
    a1 = float(th[0])
    a12 = a1 + float(th[1])
    return np.array([l1 * math.cos(a1) + l2 * math.cos(a12), l1 * math.sin(a1) + l2 * math.sin(a12)])


def hand_effector(l1: float, l2: float) -> Effector:
    """The hand with its a-priori kinematics (eq. 9): ``J_h`` and the forward map.

    Equal to :func:`bodyschema.models.kinematics.jacobian` / ``forward`` (a test checks it), written
    for one posture at a time because the internal simulation calls it thousands of times.
    """
    kinematics.jacobian(np.zeros(2), l1, l2)  # validates the lengths
    return Effector(
        name="hand",
        jacobian=lambda th: _hand_jacobian(th, l1, l2),
        forward=lambda th: _hand_forward(th, l1, l2),
    )


def tool_effector(l1: float, l2: float, jc: np.ndarray | JacobianFn) -> Effector:
    """The stick tip driven through a (learned) ``J_c``: ``J_s(theta) = J_h(theta) J_c`` (eq. 12).

    Args:
        l1: Upper-arm length, m.
        l2: Forearm length (shoulder of the hand point), m.
        jc: ``J_c`` as a (2, 2) matrix, or a callable ``theta -> (2, 2)`` (e.g. a learned model).

    Returns:
        An effector without a forward model (the tip is predicted by integrating ``J_s``).
    """
    if callable(jc):
        jc_fn: JacobianFn = jc
    else:
        mat = np.asarray(jc, dtype=float)
        if mat.shape != (2, 2) or not np.all(np.isfinite(mat)):
            raise InputError(f"J_c has shape {mat.shape}; expected a finite (2, 2) matrix")
        jc_fn = lambda th: mat  # noqa: E731
    kinematics.jacobian(np.zeros(2), l1, l2)  # validates the lengths
    return Effector(name="stick_tip", jacobian=lambda th: _hand_jacobian(th, l1, l2) @ jc_fn(th))


def approach_direction(effector_xy: np.ndarray, target_xy: np.ndarray) -> np.ndarray:
    """Approach direction phi (Fig. 6): angle of the line effector -> target from +x, in [0, 360) deg.

    Args:
        effector_xy: Effector positions, shape (2,) or (N, 2), m.
        target_xy: Target positions, same shape or (2,), m.

    Returns:
        phi in degrees, shape () or (N,); NaN where a position is NaN.
    """
    d = np.asarray(target_xy, dtype=float) - np.asarray(effector_xy, dtype=float)
    return np.degrees(np.arctan2(d[..., 1], d[..., 0])) % 360.0


def bezier_path(
    start: ArrayLike,
    target: ArrayLike,
    phi_deg: float,
    n: int = 200,
    control_fraction: float = 0.6,
    min_control_m: float = 0.06,
) -> np.ndarray:
    """Quadratic Bezier curve from ``start`` to ``target`` arriving along direction ``phi``.

    Args:
        start: P0, shape (2,), m.
        target: P2, shape (2,), m.
        phi_deg: Approach direction at arrival, deg.
        n: Number of segments (the curve has ``n + 1`` points).
        control_fraction: ``|P2 - P1| / |P2 - P0|``.
        min_control_m: Smallest ``|P2 - P1|``, m: keeps the last few centimetres of the curve
            (where the effector meets the target's surface) close to the direction ``phi``.

    Returns:
        Points ``B(s)`` for ``s = 0, 1/n, ..., 1``, shape (n + 1, 2), m.
    """
    p0 = np.asarray(start, dtype=float)
    p2 = np.asarray(target, dtype=float)
    if p0.shape != (2,) or p2.shape != (2,) or not np.all(np.isfinite(np.r_[p0, p2])):
        raise InputError(f"start {start!r} / target {target!r}: expected finite (x, y) in m")
    u = np.array([np.cos(np.radians(phi_deg)), np.sin(np.radians(phi_deg))])
    p1 = p2 - max(control_fraction * np.linalg.norm(p2 - p0), min_control_m) * u
    s = np.linspace(0.0, 1.0, n + 1)[:, None]
    return (1 - s) ** 2 * p0 + 2 * (1 - s) * s * p1 + s**2 * p2


def approach_start(
    target_xy: ArrayLike, phi_deg: float, distance: float = 0.09, offset_deg: float = 25.0
) -> np.ndarray:
    """A start point from which a Bezier reach arrives along ``phi`` without grazing the target.

    The point lies ``distance`` from the target on the side the approach comes from, turned by
    ``offset_deg`` so that the curve bends (a quadratic Bezier from a point exactly behind the
    target is a straight line).

    Args:
        target_xy: Target, shape (2,), m.
        phi_deg: Approach direction, deg.
        distance: Start-target distance, m.
        offset_deg: Turn of the start point about the target, deg.

    Returns:
        The start point, shape (2,), m.
    """
    a = np.radians(phi_deg + 180.0 + offset_deg)
    return np.asarray(target_xy, dtype=float) + distance * np.array([np.cos(a), np.sin(a)])


def start_posture(
    l1: float,
    l2: float,
    start_xy: ArrayLike,
    limits: np.ndarray,
) -> np.ndarray | None:
    """Joint angles putting the point at ``l2`` along the forearm at ``start_xy``, within limits.

    Returns:
        ``theta``, shape (2,), rad, or ``None`` if the point is out of reach or outside the limits.
    """
    lim = np.asarray(limits, dtype=float)
    for elbow in (1, -1):
        th = kinematics.inverse(np.asarray(start_xy, dtype=float), l1, l2, elbow=elbow)
        if not np.all(np.isfinite(th)):
            return None
        for cand in (th, th + np.array([2 * np.pi, 0.0]), th - np.array([2 * np.pi, 0.0])):
            if np.all(cand >= lim[:, 0]) and np.all(cand <= lim[:, 1]):
                return cand
    return None


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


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
        :func:`decide` answers by internal simulation.
    """
    if start_posture(l1, l2, target_xy, limits) is not None:
        return "hand"
    if start_posture(l1, l2 + stick_length, target_xy, limits) is not None:
        return "stick"
    return "none"


def arm_clearance(theta: ArrayLike, l1: float, l_eff: float, point: ArrayLike) -> float:
    """Distance from ``point`` to the arm's centre lines (upper arm, and forearm out to ``l_eff``), m.

    Args:
        theta: Joint angles, shape (2,), rad.
        l1: Upper-arm length, m.
        l_eff: Length along the forearm to the effector (``l2``, or ``l2 + stick``), m.
        point: A table point, shape (2,), m.
    """
    th = np.asarray(theta, dtype=float)
    p = np.asarray(point, dtype=float)
    elbow = l1 * np.array([np.cos(th[0]), np.sin(th[0])])
    tip = elbow + l_eff * np.array([np.cos(th[0] + th[1]), np.sin(th[0] + th[1])])
    return min(_segment_distance(p, np.zeros(2), elbow), _segment_distance(p, elbow, tip))


def find_start(
    l1: float,
    l_eff: float,
    target_xy: ArrayLike,
    phi_deg: float,
    limits: np.ndarray,
    *,
    distance: float = 0.06,
    clearance: float = 0.04,
    offsets_deg: Sequence[float] = (25.0, -25.0, 45.0, -45.0, 0.0),
) -> tuple[np.ndarray, np.ndarray] | None:
    """A start point and posture for a reach along ``phi`` with the arm clear of the target.

    Tries :func:`approach_start` with each offset in turn and keeps the first whose posture is
    within the joint limits and whose links (out to the effector) pass at least ``clearance`` from
    the target's centre. Uses the hand's a-priori kinematics (with ``l_eff = l2 + stick`` for an
    experimenter placing the arm; the robot itself never needs the stick's length).

    Returns:
        ``(start_xy (2,) m, theta (2,) rad)``, or ``None`` if no offset works.
    """
    for off in offsets_deg:
        start = approach_start(target_xy, phi_deg, distance, off)
        th = start_posture(l1, l_eff, start, limits)
        if th is not None and arm_clearance(th, l1, l_eff, target_xy) >= clearance:
            return start, th
    return None


def _solve2(jac: np.ndarray, dr: np.ndarray, min_abs_det: float) -> np.ndarray | None:
    """``jac^-1 dr`` for a 2x2 ``jac`` (Cramer's rule), ``None`` if ``|det| < min_abs_det``."""
    a, b, c, d = float(jac[0, 0]), float(jac[0, 1]), float(jac[1, 0]), float(jac[1, 1])
    det = a * d - b * c
    if not abs(det) >= min_abs_det:  # also catches NaN
        return None
    x, y = float(dr[0]), float(dr[1])
    return np.array([(d * x - b * y) / det, (a * y - c * x) / det])


def _min_jerk(tau: np.ndarray) -> np.ndarray:
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


@dataclass
class PathPlan:
    """One internally simulated reach.

    Attributes:
        effector: Effector name.
        phi_deg: Approach direction, deg.
        path: The desired Bezier path, shape (n + 1, 2), m.
        t: Times of the simulated samples, shape (M,), s (``t[0] = 0``).
        theta: Simulated joint commands, shape (M, 2), rad (ends where the path was rejected).
        predicted: Predicted effector positions, shape (M, 2), m.
        feasible: Whether the whole path can be executed.
        reason: ``"ok"``, ``"joint_limit"``, ``"singular"``, ``"too_fast"`` or ``"off_path"``.
        duration_s: Planned duration of the whole path, s.
    """

    effector: str
    phi_deg: float
    path: np.ndarray
    t: np.ndarray
    theta: np.ndarray
    predicted: np.ndarray
    feasible: bool
    reason: str
    duration_s: float
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def joint_travel(self) -> float:
        """Total joint-space path length, rad."""
        return float(np.sum(np.linalg.norm(np.diff(self.theta, axis=0), axis=1)))

    def commands(self, control_dt: float) -> np.ndarray:
        """The joint trajectory resampled at the control period, shape (K, 2), rad (from t=dt)."""
        if len(self.t) < 2:
            return self.theta[-1:].copy()
        tk = np.arange(control_dt, self.t[-1] + 0.5 * control_dt, control_dt)
        tk = np.minimum(tk, self.t[-1])
        return np.stack([np.interp(tk, self.t, self.theta[:, j]) for j in range(2)], axis=1)


def simulate_path(
    effector: Effector,
    theta0: ArrayLike,
    start_xy: ArrayLike,
    path: np.ndarray,
    limits: np.ndarray,
    *,
    duration_s: float,
    phi_deg: float = float("nan"),
    sim_dt: float = 0.02,
    max_joint_speed: float = 4.0,
    min_abs_det: float = 1e-5,
    tol_m: float = 0.003,
) -> PathPlan:
    """Internally simulate following ``path`` with the effector's controller (no physics).

    Args:
        effector: The effector model.
        theta0: Current commanded joint angles, shape (2,), rad.
        start_xy: Current seen effector position, shape (2,), m.
        path: Desired path, shape (n + 1, 2), m, ``path[0]`` near ``start_xy``.
        limits: Joint limits, shape (2, 2) rad (rows joints, columns lower/upper).
        duration_s: Time to traverse the path, s (minimum-jerk timing along the curve).
        phi_deg: Approach direction, for the record.
        sim_dt: Internal simulation step, s.
        max_joint_speed: Fastest joint motion the servos follow, rad/s.
        min_abs_det: Smallest ``|det J|`` (m^2/rad^2) accepted before a posture counts as singular.
        tol_m: Largest deviation from the path (hand: forward model) accepted, m.

    Returns:
        The plan; ``feasible`` is False with the reason and the trajectory up to the rejection.
    """
    lim = np.asarray(limits, dtype=float)
    th = np.asarray(theta0, dtype=float).copy()
    r = np.asarray(start_xy, dtype=float).copy()
    if th.shape != (2,) or r.shape != (2,) or not np.all(np.isfinite(np.r_[th, r])):
        raise InputError(
            f"theta0 {theta0!r} / start {start_xy!r}: expected finite (2,) joint angles and position"
        )
    n_steps = max(2, int(np.ceil(duration_s / sim_dt)))
    tau = np.linspace(0.0, 1.0, n_steps + 1)
    s = _min_jerk(tau)
    # arc-length-free sampling of the curve by its parameter; desired points by interpolation
    idx = s * (len(path) - 1)
    lo = np.floor(idx).astype(int).clip(0, len(path) - 2)
    w = (idx - lo)[:, None]
    desired = (1 - w) * path[lo] + w * path[lo + 1]
    thetas, preds, times = [th.copy()], [r.copy()], [0.0]
    reason = "ok"
    max_step = max_joint_speed * duration_s / n_steps
    (lo0, hi0), (lo1, hi1) = (float(v) for v in lim[0]), (float(v) for v in lim[1])
    for k in range(1, n_steps + 1):
        cur = effector.forward(th) if effector.forward is not None else r
        dr = desired[k] - cur
        dth = _solve2(effector.jacobian(th), dr, min_abs_det)
        if dth is None:
            reason = "singular"
            break
        jmid = effector.jacobian(th + 0.5 * dth)
        dth = _solve2(jmid, dr, min_abs_det)
        if dth is None:
            reason = "singular"
            break
        d0, d1 = float(dth[0]), float(dth[1])
        if abs(d0) > max_step or abs(d1) > max_step:
            reason = "too_fast"
            break
        new = th + dth
        n0, n1 = float(new[0]), float(new[1])
        if not (lo0 <= n0 <= hi0 and lo1 <= n1 <= hi1):
            reason = "joint_limit"
            break
        r = cur + jmid @ dth if effector.forward is None else effector.forward(new)
        th = new
        thetas.append(th)
        preds.append(np.asarray(r, dtype=float))
        times.append(k * duration_s / n_steps)
    pred = np.array(preds)
    if reason == "ok":
        err = np.linalg.norm(pred - desired[: len(pred)], axis=1).max()
        if err > tol_m:
            reason = "off_path"
    return PathPlan(
        effector=effector.name,
        phi_deg=float(phi_deg),
        path=path,
        t=np.array(times),
        theta=np.array(thetas),
        predicted=pred,
        feasible=reason == "ok",
        reason=reason,
        duration_s=float(duration_s),
    )


def _path_length(path: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))


def plan_paths(
    effector: Effector,
    theta0: ArrayLike,
    start_xy: ArrayLike,
    target_xy: ArrayLike,
    *,
    limits: np.ndarray,
    phis_deg: Iterable[float] = PAPER_PHIS_DEG,
    speed: float = 0.08,
    min_duration_s: float = 1.0,
    control_fraction: float = 0.6,
    min_control_m: float = 0.06,
    n_points: int = 200,
    **sim_kwargs: Any,
) -> list[PathPlan]:
    """Simulate one Bezier reach per approach direction.

    Args:
        effector: The effector model.
        theta0: Current commanded joint angles, shape (2,), rad.
        start_xy: Current seen effector position, shape (2,), m.
        target_xy: Seen target position, shape (2,), m (the path ends at its centre, so the
            effector presses on the target's surface when it gets there).
        limits: Joint limits, shape (2, 2), rad.
        phis_deg: Approach directions, deg.
        speed: Mean effector speed along the path, m/s.
        min_duration_s: Shortest reach, s.
        control_fraction: Bezier control distance as a fraction of the start-target distance.
        min_control_m: Smallest Bezier control distance, m.
        n_points: Segments of each Bezier curve.
        **sim_kwargs: Passed to :func:`simulate_path`.

    Returns:
        One plan per direction, in the order given.
    """
    plans = []
    for phi in phis_deg:
        path = bezier_path(start_xy, target_xy, float(phi), n_points, control_fraction, min_control_m)
        duration = max(min_duration_s, _path_length(path) / speed)
        plans.append(
            simulate_path(
                effector,
                theta0,
                start_xy,
                path,
                limits,
                duration_s=duration,
                phi_deg=float(phi),
                **sim_kwargs,
            )
        )
    return plans


def choose_plan(plans: Sequence[PathPlan], rng: np.random.Generator | None = None) -> PathPlan | None:
    """Pick one executable plan: the least joint travel, or a random one when ``rng`` is given."""
    ok = [p for p in plans if p.feasible]
    if not ok:
        return None
    if rng is not None:
        return ok[int(rng.integers(len(ok)))]
    return min(ok, key=lambda p: p.joint_travel)


@dataclass
class Decision:
    """Which effector reaches a target, by internal simulation.

    Attributes:
        effector: Name of the chosen effector (``"hand"`` preferred), or ``None`` if none reaches.
        plans: All simulated plans by effector name.
        chosen: The plan to execute, or ``None``.
    """

    effector: str | None
    plans: dict[str, list[PathPlan]]
    chosen: PathPlan | None

    @property
    def reachable_by(self) -> list[str]:
        """Effectors with at least one executable path."""
        return [k for k, ps in self.plans.items() if any(p.feasible for p in ps)]


def decide(
    candidates: Sequence[tuple[Effector, ArrayLike]],
    theta0: ArrayLike,
    target_xy: ArrayLike,
    *,
    limits: np.ndarray,
    rng: np.random.Generator | None = None,
    **plan_kwargs: Any,
) -> Decision:
    """Simulate reaches with each candidate effector in order and take the first that can.

    Args:
        candidates: ``(effector, seen_start_xy)`` pairs in order of preference (hand first).
        theta0: Current commanded joint angles, shape (2,), rad.
        target_xy: Seen target position, shape (2,), m.
        limits: Joint limits, shape (2, 2), rad.
        rng: If given, a random executable path is chosen instead of the shortest.
        **plan_kwargs: Passed to :func:`plan_paths`.

    Returns:
        The decision; ``effector is None`` when no effector reaches the target.
    """
    plans: dict[str, list[PathPlan]] = {}
    chosen: PathPlan | None = None
    name: str | None = None
    for eff, start in candidates:
        if not np.all(np.isfinite(np.asarray(start, dtype=float))):
            plans[eff.name] = []
            continue
        ps = plan_paths(eff, theta0, start, target_xy, limits=limits, **plan_kwargs)
        plans[eff.name] = ps
        if chosen is None:
            pick = choose_plan(ps, rng)
            if pick is not None:
                chosen, name = pick, eff.name
    return Decision(effector=name, plans=plans, chosen=chosen)


def execute(
    arm: Any,
    plan: PathPlan,
    tracker: MarkerTracker | None = None,
    *,
    control_dt: float = 0.05,
    hold_s: float = 1.0,
    stop_after_touch_s: float | None = None,
    on_step: StepCallback | None = None,
    frame_sink: Callable[[np.ndarray], None] | None = None,
    vision_every: int = 1,
) -> dict[str, Any]:
    """Execute a simulated plan on the embodiment and record the senses.

    Args:
        arm: The embodiment (``PlanarArm``).
        plan: A feasible plan from :func:`simulate_path` / :func:`plan_paths`.
        tracker: Marker tracker (vision positions are recorded when given).
        control_dt: Control period, s.
        hold_s: Time to keep commanding the path's end after it is traversed, s (the effector
            keeps pressing on the target).
        stop_after_touch_s: If set, stop this long after the first switch closes.
        on_step: Extra per-step callback (see :func:`~bodyschema.behaviour.recording.run_commands`).
        frame_sink: Receives every rendered frame.
        vision_every: Track markers only every ``vision_every``-th control step.

    Returns:
        The record of :func:`~bodyschema.behaviour.recording.run_commands`, plus ``plan_phi_deg``
        and ``touch_index`` (first step with a closed switch, -1 if none).
    """
    if not plan.feasible:
        raise InputError(
            f"plan for {plan.effector} at phi={plan.phi_deg:g} deg was rejected ({plan.reason}); "
            "execute a feasible plan (choose_plan)"
        )
    cmds = plan.commands(control_dt)
    n_hold = int(round(hold_s / control_dt))
    if n_hold > 0:
        cmds = np.vstack([cmds, np.repeat(cmds[-1:], n_hold, axis=0)])
    state = {"touch": -1}

    def _cb(k: int, sample: dict[str, Any], frame: np.ndarray | None) -> bool:
        if state["touch"] < 0 and bool(np.any(sample["switches"])):
            state["touch"] = k
        stop = bool(on_step(k, sample, frame)) if on_step is not None else False
        if stop_after_touch_s is not None and state["touch"] >= 0:
            stop = stop or (k - state["touch"]) * control_dt >= stop_after_touch_s
        return stop

    rec = run_commands(
        arm,
        cmds,
        tracker=tracker,
        control_dt=control_dt,
        on_step=_cb,
        frame_sink=frame_sink,
        vision_every=vision_every,
    )
    rec["plan_phi_deg"] = plan.phi_deg
    rec["touch_index"] = state["touch"]
    return rec
