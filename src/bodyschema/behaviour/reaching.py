"""Reaching by quadratic Bezier paths, simulated internally before they are executed (paper sec. 5).

"The robot first simulates all movements, then selects a possible trajectory, and eventually
executes the movement."  A reach follows a Bezier path (:func:`~bodyschema.behaviour.paths.bezier_path`)
from the effector's seen position to the seen target, arriving along an approach direction ``phi``.
A path becomes a joint trajectory through a resolved-rate controller ``dtheta = J^-1(theta) dr``
(with a midpoint correction). ``J`` is the effector's Jacobian
(:mod:`~bodyschema.behaviour.effectors`): ``J_h`` (eq. 9) for the hand, which the robot knows, and
``J_h J_c`` for the stick tip, with the learned ``J_c`` (eq. 12). For the hand the forward
kinematics closes the loop on the predicted position; for the stick the robot knows no forward
model, so the predicted tip position is integrated from the seen start with the same Jacobian.
Every path is first SIMULATED (kinematics only, no physics) and rejected where it would cross a
joint limit, meet a singular posture or demand a joint speed the servos cannot give (paper Fig. 15
left: "the lines ending halfway indicate rejection ... due to the joint limit"); one executable path
is then executed on the embodiment (:func:`execute`).

:func:`decide` runs this for each available effector (hand first, then the stick) and says which
one reaches the target, or that none can: the paper's "the robot was able to judge whether the
target was reachable by the hand or if the stick had to be employed".  :class:`ReachConfig` holds
the planner's parameters (the paper gives none); the speed of a reach is the caller's request.

Example:
    >>> import numpy as np
    >>> from bodyschema.behaviour.effectors import hand_effector
    >>> hand = hand_effector(0.1, 0.1)
    >>> theta0 = np.radians([60.0, 100.0])
    >>> plans = plan_paths(hand, theta0, hand.forward(theta0), (0.02, 0.17),
    ...                    limits=np.radians([[0, 180], [0, 150]]), speed=0.08)
    >>> [p.phi_deg for p in plans]
    [60.0, 90.0, 240.0, 270.0]
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from bodyschema.behaviour.arrival import end_first
from bodyschema.behaviour.effectors import Effector
from bodyschema.behaviour.paths import PAPER_PHIS_DEG, bezier_path, path_length
from bodyschema.behaviour.profiles import min_jerk
from bodyschema.behaviour.recording import StepCallback, run_commands
from bodyschema.config import Config, param
from bodyschema.errors import InputError
from bodyschema.perception.markers import MarkerTracker

__all__ = [
    "ReachConfig",
    "PathPlan",
    "simulate_path",
    "plan_paths",
    "choose_plan",
    "end_first",
    "Decision",
    "decide",
    "execute",
]


class ReachConfig(Config):
    """Parameters of the Bezier reach planner and its internal simulation (the paper gives none)."""

    control_fraction: float = param(
        0.6,
        unit="",
        doc="Bezier control distance |P2 - P1| as a fraction of the start-target distance; at most 5",
        gt=0,
        le=5,
    )
    min_control_m: float = param(
        0.06,
        unit="m",
        doc="smallest Bezier control distance: keeps the last centimetres of a path along phi; at most 1 m",
        ge=0,
        le=1,
    )
    n_points: int = param(
        200, unit="", doc="segments of each Bezier curve; at most 10000 segments", ge=2, le=10000
    )
    min_duration_s: float = param(
        1.0, unit="s", doc="shortest reach; 0.05-60 s of robot time", ge=0.05, le=60
    )
    sim_dt: float = param(
        0.02,
        unit="s",
        doc="step of the internal simulation; 0.001-1 s (finer steps only cost time and memory)",
        ge=0.001,
        le=1,
    )
    max_joint_speed: float = param(
        4.0, unit="rad/s", doc="fastest joint motion the servos follow; at most 100 rad/s", gt=0, le=100
    )
    min_abs_det: float = param(
        1e-5,
        unit="m^2/rad^2",
        doc="smallest |det J| accepted before a posture counts as singular"
        "; at most 0.01 m^2/rad^2 (|det J_h| <= l1 l2)",
        gt=0,
        le=0.01,
    )
    tool_plan: Literal["least_travel", "end_first", "staged"] = param(
        "staged",
        doc="which executable path a held tool takes: 'staged', a joint move to a posture backed off "
        "from the target, a look, and a straight approach tool_arrival_deg off the line from the hand "
        "to the tool's end (read from the learned Jacobian; behaviour.staging); 'end_first', the direct "
        "path arriving most squarely along that line (ours: a bent stick's knee or shaft otherwise "
        "touches first); 'least_travel', the least joint travel (the hand's rule)",
    )
    tool_arrival_deg: float = param(
        30.0,
        unit="deg",
        doc="with tool_plan='staged', the angle from the hand-to-end line at which a held tool's reach "
        "aims to arrive (ours: along the line the wrist's switches get no lever torque, beyond "
        "90 deg - bend/2 a bent stick's shaft leads); 0-90 deg",
        ge=0,
        le=90,
    )
    tol_m: float = param(
        0.003,
        unit="m",
        doc="largest deviation from the path (hand: by its forward model) accepted; at most 0.1 m",
        gt=0,
        le=0.1,
    )


def _solve2(jac: np.ndarray, dr: np.ndarray, min_abs_det: float) -> np.ndarray | None:
    """``jac^-1 dr`` for a 2x2 ``jac`` (Cramer's rule), ``None`` if ``|det| < min_abs_det``."""
    a, b, c, d = float(jac[0, 0]), float(jac[0, 1]), float(jac[1, 0]), float(jac[1, 1])
    det = a * d - b * c
    if not abs(det) >= min_abs_det:  # also catches NaN
        return None
    x, y = float(dr[0]), float(dr[1])
    return np.array([(d * x - b * y) / det, (a * y - c * x) / det])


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


def _follow(
    effector: Effector,
    th: np.ndarray,
    r: np.ndarray,
    desired: np.ndarray,
    lim: np.ndarray,
    max_step: float,
    min_abs_det: float,
    duration_s: float,
) -> tuple[list[np.ndarray], list[np.ndarray], list[float], str]:
    """Resolved-rate control along ``desired`` (one point per step after the first), kinematics only.

    Returns:
        Joint angles, predicted positions and times of the steps taken (starting with ``th``, ``r``
        at 0 s), and ``"ok"`` or the reason the path was abandoned.
    """
    n_steps = len(desired) - 1
    thetas, preds, times = [th.copy()], [r.copy()], [0.0]
    (lo0, hi0), (lo1, hi1) = (float(v) for v in lim[0]), (float(v) for v in lim[1])
    for k in range(1, n_steps + 1):
        cur = effector.forward(th) if effector.forward is not None else r
        dr = desired[k] - cur
        dth = _solve2(effector.jacobian(th), dr, min_abs_det)
        if dth is None:
            return thetas, preds, times, "singular"
        jmid = effector.jacobian(th + 0.5 * dth)
        dth = _solve2(jmid, dr, min_abs_det)
        if dth is None:
            return thetas, preds, times, "singular"
        d0, d1 = float(dth[0]), float(dth[1])
        if abs(d0) > max_step or abs(d1) > max_step:
            return thetas, preds, times, "too_fast"
        new = th + dth
        n0, n1 = float(new[0]), float(new[1])
        if not (lo0 <= n0 <= hi0 and lo1 <= n1 <= hi1):
            return thetas, preds, times, "joint_limit"
        r = cur + jmid @ dth if effector.forward is None else effector.forward(new)
        th = new
        thetas.append(th)
        preds.append(np.asarray(r, dtype=float))
        times.append(k * duration_s / n_steps)
    return thetas, preds, times, "ok"


def simulate_path(
    effector: Effector,
    theta0: ArrayLike,
    start_xy: ArrayLike,
    path: np.ndarray,
    limits: np.ndarray,
    *,
    duration_s: float,
    phi_deg: float = float("nan"),
    config: ReachConfig | None = None,
) -> PathPlan:
    """Internally simulate following ``path`` with the effector's controller (no physics).

    The path is timed by the minimum-jerk profile along its parameter
    (:func:`~bodyschema.behaviour.profiles.min_jerk`).

    Args:
        effector: The effector model.
        theta0: Current commanded joint angles, shape (2,), rad.
        start_xy: Current seen effector position, shape (2,), m.
        path: Desired path, shape (n + 1, 2), m, ``path[0]`` near ``start_xy``.
        limits: Joint limits, shape (2, 2) rad (rows joints, columns lower/upper).
        duration_s: Time to traverse the path, s.
        phi_deg: Approach direction, for the record.
        config: Simulation step, joint-speed limit, singularity and path tolerances.

    Returns:
        The plan; ``feasible`` is False with the reason and the trajectory up to the rejection.

    Raises:
        InputError: If ``theta0`` or ``start_xy`` is not a finite (2,) array.
    """
    cfg = config if config is not None else ReachConfig()
    lim = np.asarray(limits, dtype=float)
    th = np.asarray(theta0, dtype=float).copy()
    r = np.asarray(start_xy, dtype=float).copy()
    if th.shape != (2,) or r.shape != (2,) or not np.all(np.isfinite(np.r_[th, r])):
        raise InputError(
            f"theta0 {theta0!r} / start {start_xy!r}: expected finite (2,) joint angles and position"
        )
    n_steps = max(2, int(np.ceil(duration_s / cfg.sim_dt)))
    s = min_jerk(np.linspace(0.0, 1.0, n_steps + 1))
    # arc-length-free sampling of the curve by its parameter; desired points by interpolation
    idx = s * (len(path) - 1)
    lo = np.floor(idx).astype(int).clip(0, len(path) - 2)
    w = (idx - lo)[:, None]
    desired = (1 - w) * path[lo] + w * path[lo + 1]
    max_step = cfg.max_joint_speed * duration_s / n_steps
    thetas, preds, times, reason = _follow(
        effector, th, r, desired, lim, max_step, cfg.min_abs_det, duration_s
    )
    pred = np.array(preds)
    if reason == "ok":
        err = np.linalg.norm(pred - desired[: len(pred)], axis=1).max()
        if err > cfg.tol_m:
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


def plan_paths(
    effector: Effector,
    theta0: ArrayLike,
    start_xy: ArrayLike,
    target_xy: ArrayLike,
    *,
    limits: np.ndarray,
    speed: float,
    phis_deg: Iterable[float] = PAPER_PHIS_DEG,
    config: ReachConfig | None = None,
) -> list[PathPlan]:
    """Simulate one Bezier reach per approach direction.

    Args:
        effector: The effector model.
        theta0: Current commanded joint angles, shape (2,), rad.
        start_xy: Current seen effector position, shape (2,), m.
        target_xy: Seen target position, shape (2,), m (the path ends at its centre, so the
            effector presses on the target's surface when it gets there).
        limits: Joint limits, shape (2, 2), rad.
        speed: Mean effector speed along the path, m/s (a reach lasts at least
            ``config.min_duration_s``).
        phis_deg: Approach directions, deg.
        config: The planner's parameters.

    Returns:
        One plan per direction, in the order given.
    """
    cfg = config if config is not None else ReachConfig()
    plans = []
    for phi in phis_deg:
        path = bezier_path(
            start_xy,
            target_xy,
            float(phi),
            n=cfg.n_points,
            control_fraction=cfg.control_fraction,
            min_control_m=cfg.min_control_m,
        )
        duration = max(cfg.min_duration_s, path_length(path) / speed)
        plans.append(
            simulate_path(
                effector, theta0, start_xy, path, limits, duration_s=duration, phi_deg=float(phi), config=cfg
            )
        )
    return plans


def choose_plan(
    plans: Sequence[PathPlan],
    rng: np.random.Generator | None = None,
    effector: Effector | None = None,
    hand: Effector | None = None,
) -> PathPlan | None:
    """Pick one executable plan: the least joint travel, or a random one when ``rng`` is given; with
    ``effector`` (a held tool), the one arriving most squarely end-first
    (:func:`~bodyschema.behaviour.arrival.end_first`, along the hand-to-end line when ``hand`` is given)."""
    ok = [p for p in plans if p.feasible]
    if not ok:
        return None
    if rng is not None:
        return ok[int(rng.integers(len(ok)))]
    if effector is not None:
        return max(ok, key=lambda p: end_first(p, effector, hand))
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
    speed: float,
    phis_deg: Iterable[float] = PAPER_PHIS_DEG,
    config: ReachConfig | None = None,
    rng: np.random.Generator | None = None,
    tool_end_first: bool = False,
    staging: Callable[[Effector, np.ndarray, list[PathPlan]], tuple[list[PathPlan], PathPlan | None]]
    | None = None,
) -> Decision:
    """Simulate reaches with each candidate effector in order and take the first that can.

    Args:
        candidates: ``(effector, seen_start_xy)`` pairs in order of preference (hand first).
        theta0: Current commanded joint angles, shape (2,), rad.
        target_xy: Seen target position, shape (2,), m.
        limits: Joint limits, shape (2, 2), rad.
        speed: Mean effector speed of every reach, m/s.
        phis_deg: Approach directions simulated for each effector, deg.
        config: The planner's parameters.
        rng: If given, a random executable path is chosen instead of the shortest.
        tool_end_first: For an effector without a forward model (a held tool), choose the path
            arriving most squarely end-first (:func:`end_first`, along the line from the first
            candidate with a forward model, the hand, to the tool's end) instead of the shortest.
        staging: With ``tool_end_first``, ``(tool, seen start, its direct plans) -> (more plans, the
            plan to take)`` for the tool (:func:`~bodyschema.behaviour.staging.staged_plans`).

    Returns:
        The decision; ``effector is None`` when no effector reaches the target.
    """
    plans: dict[str, list[PathPlan]] = {}
    chosen: PathPlan | None = None
    name: str | None = None
    hand = next((e for e, _ in candidates if e.forward is not None), None)
    for eff, start in candidates:
        if not np.all(np.isfinite(np.asarray(start, dtype=float))):
            plans[eff.name] = []
            continue
        ps = plan_paths(
            eff, theta0, start, target_xy, limits=limits, speed=speed, phis_deg=phis_deg, config=config
        )
        tool = eff if tool_end_first and eff.forward is None else None
        if tool is not None and staging is not None:
            extra, pick = staging(tool, np.asarray(start, dtype=float), ps)
            ps = ps + extra
        else:
            pick = choose_plan(ps, rng, tool, hand)
        plans[eff.name] = ps
        if chosen is None:
            if pick is not None:
                chosen, name = pick, eff.name
    return Decision(effector=name, plans=plans, chosen=chosen)


def execute(
    arm: Any,
    plan: PathPlan,
    tracker: MarkerTracker | None = None,
    *,
    control_dt: float,
    hold_s: float,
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
