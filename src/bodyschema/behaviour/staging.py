"""Staged reaches for a held tool: a joint move to a posture backed off from the target, then a
straight approach along the tool's end line (beyond the paper).

A direct Bezier reach (:func:`~bodyschema.behaviour.reaching.plan_paths`) starts where the arm rests;
from there many approach directions leave the joint limits at once, and the executable ones may
arrive with the tool's shaft in front (a bent stick reaching to the right of the table, where the
shoulder's lower limit is near).  A staged reach first finds, in internal simulation, where the arm
would be on the target: the final posture of an executable direct path.  From there it backs the
tool's end away from the target, straight along ``-u`` for ``reach.min_control_m`` (the Bezier's
straight end, 6 cm), by the same resolved-rate controller and learned Jacobian; ``u`` is the end
line (:func:`~bodyschema.behaviour.arrival.end_line`) at the target turned by each of
:data:`OFFSETS_DEG`.  The reach is then a joint move from the rest posture to the backed-off posture
(straight in joint space, minimum-jerk timed, inside the joint limits' box by construction; the end's
path predicted by integrating ``J_s = J_h J_c``) and the straight approach from there along ``u``.
Nothing of the tool's geometry is used: only its learned Jacobian and the arm's own kinematics.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from typing import Any

import numpy as np

from bodyschema.behaviour.arrival import end_first, end_line
from bodyschema.behaviour.effectors import Effector
from bodyschema.behaviour.paths import bezier_path, path_length
from bodyschema.behaviour.profiles import min_jerk
from bodyschema.behaviour.reaching import PathPlan, ReachConfig, execute, simulate_path
from bodyschema.behaviour.recording import concat_records

__all__ = [
    "OFFSETS_DEG",
    "joint_move",
    "back_off",
    "staged_plan",
    "arrival_score",
    "staged_plans",
    "stager",
    "execute_staged",
]

OFFSETS_DEG: tuple[float, ...] = (0.0, -15.0, 15.0, -30.0, 30.0, -45.0, 45.0, -60.0, 60.0)
"""Approach directions of staged reaches, deg from the end line at the target."""

_PEAK = 1.875
"""Peak over mean speed of the minimum-jerk profile."""


def _integrate(tool: Effector, thetas: np.ndarray, start: np.ndarray) -> np.ndarray:
    """The end's positions along a joint path (shape (M, 2), rad) from ``start`` (m), by ``J_s`` at
    each step's midpoint: shape (M, 2), m."""
    steps = np.diff(thetas, axis=0)
    mids = thetas[:-1] + 0.5 * steps
    moves = np.array([tool.jacobian(m) @ d for m, d in zip(mids, steps, strict=True)]).reshape(-1, 2)
    return np.vstack([start, start + np.cumsum(moves, axis=0)])


def joint_move(
    tool: Effector,
    theta0: np.ndarray,
    start: np.ndarray,
    theta1: np.ndarray,
    *,
    speed: float,
    config: ReachConfig,
) -> PathPlan:
    """A straight joint-space move from ``theta0`` to ``theta1`` (rad, (2,)), the end predicted from
    ``start`` (m, (2,)); as long as its predicted path at ``speed`` (m/s) or the servos' speed need,
    and at least ``config.min_duration_s``."""
    coarse = theta0 + np.linspace(0.0, 1.0, 21)[:, None] * (theta1 - theta0)
    length = path_length(_integrate(tool, coarse, start))
    travel = float(np.max(np.abs(theta1 - theta0)))
    duration = max(config.min_duration_s, length / speed, _PEAK * travel / config.max_joint_speed)
    n = max(2, int(np.ceil(duration / config.sim_dt)))
    tau = np.linspace(0.0, 1.0, n + 1)
    thetas = theta0 + min_jerk(tau)[:, None] * (theta1 - theta0)
    pred = _integrate(tool, thetas, start)
    return PathPlan(tool.name, float("nan"), pred, tau * duration, thetas, pred, True, "ok", duration)


def back_off(
    tool: Effector,
    theta_t: np.ndarray,
    at: np.ndarray,
    u: np.ndarray,
    *,
    limits: np.ndarray,
    speed: float,
    config: ReachConfig,
) -> np.ndarray | None:
    """The posture with the end ``config.min_control_m`` back from ``at`` (m) along ``-u`` (unit),
    found by following that line from the posture ``theta_t`` (rad) on the target; ``None`` if the
    line leaves the joint limits or meets a singular posture."""
    far = at - config.min_control_m * u
    line = at + np.linspace(0.0, 1.0, config.n_points + 1)[:, None] * (far - at)
    dur = max(config.min_duration_s, config.min_control_m / speed)
    plan = simulate_path(tool, theta_t, at, line, limits, duration_s=dur, config=config)
    return plan.theta[-1] if plan.feasible else None


def _approach(
    tool: Effector, theta: np.ndarray, at: np.ndarray, target: np.ndarray, phi_deg: float, **plan_kw: Any
) -> PathPlan:
    """The approach from the end at ``at`` to ``target`` (m) along ``phi_deg``: straight when ``at`` lies
    ``min_control_m`` back along it. ``plan_kw``: ``limits``, ``speed``, ``config``."""
    cfg, speed = plan_kw["config"], plan_kw["speed"]
    path = bezier_path(
        at,
        target,
        phi_deg,
        n=cfg.n_points,
        control_fraction=cfg.control_fraction,
        min_control_m=cfg.min_control_m,
    )
    dur = max(cfg.min_duration_s, path_length(path) / speed)
    return simulate_path(
        tool, theta, at, path, plan_kw["limits"], duration_s=dur, phi_deg=phi_deg, config=cfg
    )


def _part(plan: PathPlan, sl: slice) -> PathPlan:
    """The steps ``sl`` of a plan as a plan of their own (its clock from 0)."""
    t = plan.t[sl] - plan.t[sl][0]
    return dataclasses.replace(
        plan, t=t, theta=plan.theta[sl], predicted=plan.predicted[sl], duration_s=float(t[-1]), extra={}
    )


def _joined(move: PathPlan, app: PathPlan) -> PathPlan:
    """The joint move followed by the approach, as one plan."""
    return PathPlan(
        effector=app.effector,
        phi_deg=app.phi_deg,
        path=np.vstack([move.path, app.path]),
        t=np.r_[move.t, move.t[-1] + app.t[1:]],
        theta=np.vstack([move.theta, app.theta[1:]]),
        predicted=np.vstack([move.predicted, app.predicted[1:]]),
        feasible=app.feasible,
        reason=app.reason,
        duration_s=move.duration_s + app.duration_s,
        extra={"staged_at": move.theta[-1].copy(), "stage_s": move.duration_s},
    )


def staged_plan(
    tool: Effector,
    theta0: np.ndarray,
    start: np.ndarray,
    target: np.ndarray,
    theta_t: np.ndarray,
    phi_deg: float,
    *,
    limits: np.ndarray,
    speed: float,
    config: ReachConfig,
) -> PathPlan | None:
    """One staged reach arriving along ``phi_deg`` (module docstring), or ``None`` if it cannot back off.

    Args:
        tool: The held tool's effector.
        theta0: Current commanded joint angles, shape (2,), rad.
        start: Seen end position, shape (2,), m.
        target: Seen target, shape (2,), m.
        theta_t: A posture with the end on the target (a direct plan's last), shape (2,), rad.
        phi_deg: Approach direction, deg.
        limits: Joint limits, shape (2, 2), rad.
        speed: Mean end speed, m/s.
        config: The planner's parameters.
    """
    u = np.array([np.cos(np.radians(phi_deg)), np.sin(np.radians(phi_deg))])
    theta_p = back_off(tool, theta_t, target, u, limits=limits, speed=speed, config=config)
    if theta_p is None:
        return None
    move = joint_move(tool, np.asarray(theta0, float), start, theta_p, speed=speed, config=config)
    app = _approach(
        tool, theta_p, move.predicted[-1], target, phi_deg, limits=limits, speed=speed, config=config
    )
    return _joined(move, app)


def arrival_score(plan: PathPlan, tool: Effector, hand: Effector | None, arrival_deg: float) -> float:
    """``cos(|alpha| - arrival_deg)``, ``alpha`` the angle of the plan's arrival from the end line at its
    final posture (1: arriving ``arrival_deg`` to either side of the line)."""
    alpha = np.degrees(np.arccos(np.clip(end_first(plan, tool, hand), -1.0, 1.0)))
    return float(np.cos(np.radians(alpha - arrival_deg)))


def staged_plans(
    tool: Effector,
    start: np.ndarray,
    direct: list[PathPlan],
    *,
    hand: Effector | None,
    theta0: np.ndarray,
    target: np.ndarray,
    limits: np.ndarray,
    speed: float,
    config: ReachConfig,
) -> tuple[list[PathPlan], PathPlan | None]:
    """Staged reaches along the end line turned by each of :data:`OFFSETS_DEG`, and the plan to take.

    The posture on the target is the last of the executable direct plan arriving best
    (:func:`arrival_score`); the plan taken is the staged one arriving best, or, when no staged plan
    is executable, the best direct one (none if no direct plan is executable either: then the
    target's posture is unknown and no plan is staged).

    Args:
        tool: The held tool's effector.
        start: Seen end position, shape (2,), m.
        direct: The tool's direct plans (:func:`~bodyschema.behaviour.reaching.plan_paths`).
        hand: The hand's effector (the end line runs from the hand), or ``None`` (from the elbow).
        theta0: Current commanded joint angles, shape (2,), rad.
        target: Seen target, shape (2,), m.
        limits: Joint limits, shape (2, 2), rad.
        speed: Mean end speed, m/s.
        config: The planner's parameters (``tool_arrival_deg``).

    Returns:
        The staged plans (possibly none), and the plan to take or ``None``.
    """

    def score(p: PathPlan) -> float:
        return arrival_score(p, tool, hand, config.tool_arrival_deg)

    ok = [p for p in direct if p.feasible]
    if not ok:
        return [], None
    best = max(ok, key=score)
    theta_t = best.theta[-1]
    line = end_line(tool, theta_t, hand)
    psi = float(np.degrees(np.arctan2(line[1], line[0])))
    plans = [
        staged_plan(
            tool, theta0, start, target, theta_t, psi + off, limits=limits, speed=speed, config=config
        )
        for off in OFFSETS_DEG
    ]
    staged = [p for p in plans if p is not None]
    good = [p for p in staged if p.feasible]
    return staged, (max(good, key=score) if good else best)


def stager(
    hand: Effector, rig: Any, target: np.ndarray
) -> Callable[..., tuple[list[PathPlan], PathPlan | None]]:
    """:func:`staged_plans` for a reach to ``target`` (m, (2,)) from ``rig``'s current posture, as
    :func:`~bodyschema.behaviour.reaching.decide`'s ``staging``: ``rig`` has ``arm.joint_angles()``,
    ``limits``, ``cfg.protocol.test_reach_speed`` and ``cfg.reach``."""
    return functools.partial(
        staged_plans,
        hand=hand,
        theta0=rig.arm.joint_angles(),
        target=np.asarray(target, float),
        limits=rig.limits,
        speed=rig.cfg.protocol.test_reach_speed,
        config=rig.cfg.reach,
    )


def execute_staged(
    arm: Any,
    plan: PathPlan,
    tool: Effector,
    see: Callable[[], dict[str, np.ndarray]],
    plan_kw: dict[str, Any],
    **execute_kw: Any,
) -> dict[str, Any]:
    """Execute a staged plan: the joint move, a look, then the straight approach planned again from
    the seen end (the planned one if the new one is not executable), as one record.

    The look is what makes a staged reach robust to a learned ``J_c`` that is poor away from the
    target: the joint move needs no Jacobian, and the approach starts from where the end is seen.

    Args:
        arm: The embodiment.
        plan: A feasible staged plan (``extra["stage_s"]``).
        tool: The held tool's effector.
        see: The seen marker positions now (``{"stick_tip", "target", ...}``, m).
        plan_kw: ``limits`` (joint limits, (2, 2) rad), ``speed`` (mean end speed, m/s) and ``config``
            (the planner's :class:`~bodyschema.behaviour.reaching.ReachConfig`).
        **execute_kw: :func:`~bodyschema.behaviour.reaching.execute`'s keywords (``control_dt``,
            ``hold_s``, ``stop_after_touch_s``, ``tracker``, ``frame_sink``).

    Returns:
        The record of both parts (``touch_index`` counted from the first step of the move).
    """
    k = int(np.searchsorted(plan.t, plan.extra["stage_s"], side="right"))
    rec1 = execute(arm, _part(plan, slice(0, k)), **{**execute_kw, "hold_s": 0.0})
    if rec1["touch_index"] >= 0:
        return rec1
    seen = see()
    app = None
    if np.all(np.isfinite(np.r_[seen["stick_tip"], seen["target"]])):
        app = _approach(tool, plan.theta[k - 1], seen["stick_tip"], seen["target"], plan.phi_deg, **plan_kw)
    if app is None or not app.feasible:
        app = _part(plan, slice(k - 1, None))
    rec2 = execute(arm, app, **execute_kw)
    rec = concat_records(rec1, rec2)
    n1 = len(rec1["t"])
    rec["touch_index"] = n1 + rec2["touch_index"] if rec2["touch_index"] >= 0 else -1
    rec["plan_phi_deg"] = plan.phi_deg
    return rec
