"""The tool-use protocol, one function per paper step, assembled from library parts.

The steps, in the paper's order (the package docstring maps each to its section and equations):
:func:`calibrate`, :func:`learn_bare_hand`, :func:`swing_stick`, its timing controls
:func:`delay_touch` and :func:`poke_decoys`, :func:`learn_controller`,
:func:`reach_hand_or_stick`; :func:`run` executes them in that order on one arm that is never
reset (its clock is the run's robot time).  Each step returns a small record of what happened;
:mod:`.metrics` turns the records into the run's metrics and series, and :mod:`.grading` is the
only place that reads the simulator's truth.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from bodyschema.behaviour import babbling, effectors, paths, poking, reaching
from bodyschema.behaviour.calibration import calibrate_camera, marker_tracker
from bodyschema.behaviour.hit_judge import HitJudge
from bodyschema.behaviour.recording import concat_records, move_joints, run_commands
from bodyschema.behaviour.workspace import Zones, zones
from bodyschema.config import apply_overrides
from bodyschema.embodiments.planar_arm import PlanarArm
from bodyschema.errors import ConfigError
from bodyschema.experiments import registry
from bodyschema.experiments.tool_use import grading, metrics
from bodyschema.experiments.tool_use.config import NAME, ToolUseConfig
from bodyschema.experiments.tool_use.records import (
    ControllerLearning,
    DelayTrial,
    HandLearning,
    HandReach,
    Swinging,
    TestReach,
)
from bodyschema.models import kinematics
from bodyschema.models.jacobian_learner import JacobianLearner, babbling_pairs
from bodyschema.models.visuotactile_memory import VisuotactileMemory
from bodyschema.perception.approach import distance_and_direction
from bodyschema.perception.markers import MarkerTracker
from bodyschema.results import RunResult
from bodyschema.rng import RngStreams
from bodyschema.sensors.delay import TouchDelay

__all__ = [
    "Rig",
    "calibrate",
    "learn_bare_hand",
    "swing_stick",
    "delay_touch",
    "poke_decoys",
    "learn_controller",
    "reach_hand_or_stick",
    "run",
]


@dataclass
class Rig:
    """The robot as every step drives it.

    Attributes:
        arm: The body, seen through the :class:`~.grading.Witness` (behaviours command it as the body).
        tracker: The calibrated marker tracker.
        cfg: The experiment's configuration.
        zones: Radial zones of the hand's and the stick's reach (the experimenter's geometry).
        sink: Receives rendered frames for the video, or ``None``.
    """

    arm: grading.Witness
    tracker: MarkerTracker
    cfg: ToolUseConfig
    zones: Zones
    sink: Callable[[np.ndarray], None] | None = None

    @property
    def dt(self) -> float:
        """Control period, s."""
        return self.cfg.timing.control_period_s

    @property
    def limits(self) -> np.ndarray:
        """Joint limits, shape (2, 2), rad."""
        return np.asarray(self.arm.joint_limits)

    def place(self, theta: np.ndarray) -> None:
        """Move the joints to ``theta`` without vision (between trials)."""
        move_joints(self.arm, theta, control_dt=self.dt, duration_s=self.cfg.protocol.move_s)

    def grade(self, rec: dict[str, Any]) -> grading.Truth:
        """The simulator's truth of a record just made (its vision errors are kept for the metrics)."""
        return self.arm.grade(rec)

    def see(self) -> dict[str, np.ndarray]:
        """The marker positions in the current camera frame, ``{name: (2,)}`` m."""
        return self.tracker.positions(self.arm.camera_frame())

    def streams(self, rec: dict[str, Any], point: str) -> tuple[np.ndarray, ...]:
        """The memory's streams of a record for one seen point: ``t``, ``d``, ``phi``, ``touch``."""
        d, phi = distance_and_direction(rec["vision"][point], rec["vision"]["target"])
        return rec["t"], d, phi, rec["switches"].astype(float)


# ------------------------------------------------------------------------- 0: calibration (sec. 4.1)
def calibrate(arm: Any) -> MarkerTracker:
    """Calibrate the camera to the body once, before the experiments, and track the body's markers."""
    return marker_tracker(arm, calibrate_camera(arm))


# ------------------------------------------------------------------ 1: temporal integration (sec. 5)
def _hand_reach(rig: Rig, mem: VisuotactileMemory, target: np.ndarray, phi: float) -> HandReach | None:
    """Reach ``target`` from ``phi`` with the bare hand (simulated first) and learn the episode."""
    arm, pr, cfg = rig.arm, rig.cfg.protocol, rig.cfg
    arm.hide_target()
    start = paths.approach_start(target, phi, pr.reach_start_m, pr.reach_offset_deg)
    th0 = paths.start_posture(cfg.arm.l1, cfg.arm.l2, start, rig.limits)
    if th0 is None:
        return None
    rig.place(th0)
    arm.set_target(target)
    seen = rig.see()
    hand = effectors.hand_effector(cfg.arm.l1, cfg.arm.l2)
    plan = reaching.choose_plan(
        reaching.plan_paths(
            hand,
            arm.joint_angles(),
            seen["hand"],
            seen["target"],
            limits=rig.limits,
            speed=pr.reach_speed,
            phis_deg=(phi,),
            config=cfg.reach,
        )
    )
    if plan is None:
        return None
    rest = [arm.joint_angles()] * int(round(pr.still_s / rig.dt))
    still = run_commands(arm, rest, tracker=rig.tracker, control_dt=rig.dt, frame_sink=rig.sink)
    rig.grade(still)
    rec = reaching.execute(arm, plan, rig.tracker, control_dt=rig.dt, hold_s=pr.hold_s, frame_sink=rig.sink)
    touched = grading.touched_with(rec, rig.grade(rec), "fingertip")
    t, d, phi_t, touch = rig.streams(concat_records(still, rec), "hand")
    stored = mem.learn_episode(t, d, phi_t, touch) > 0
    return HandReach(float(phi), t, d, phi_t, touch, stored, touched)


def learn_bare_hand(
    rig: Rig, mem: VisuotactileMemory, rng: np.random.Generator, ctx: registry.RunContext
) -> HandLearning:
    """Reach targets with the bare hand from every approach direction; the memory learns each episode.

    Raises:
        ConfigError: If no reach gave the memory an episode (no touch): the bare-hand targets are
            out of reach with these settings.
    """
    pr = rig.cfg.protocol
    rig.arm.hold_stick(False)
    out = HandLearning(planned=pr.hand_targets * len(pr.approach_deg))
    with ctx.phase("1 bare-hand reaching", total=out.planned) as ph:
        for _ in range(pr.hand_targets):
            rho = rng.uniform(*pr.hand_target_rho)
            ang = np.radians(rng.uniform(*pr.hand_target_deg))
            target = np.array([rho * np.cos(ang), rho * np.sin(ang)])
            for phi in pr.approach_deg:
                ph.advance()
                reach = _hand_reach(rig, mem, target, phi)
                if reach is not None:
                    out.reaches.append(reach)
    if not any(r.stored for r in out.reaches):
        raise ConfigError(
            "no bare-hand reach touched the target, so the memory learned nothing; set "
            "protocol.hand_target_rho / protocol.hand_target_deg inside the hand's reach"
        )
    return out


# ---------------------------------------------------- 2: stick swinging and rationalization (sec. 5)
def _swing_across(
    rig: Rig, setup: Swinging, delay_s: float, rng: np.random.Generator, judge: HitJudge, max_s: float
) -> tuple[dict[str, Any], float, int]:
    """Put the arm at the swing centre and the target in its path, then swing with touch ``delay_s`` late.

    Returns:
        The swing's record, the robot time it started, and the delay in control periods.
    """
    arm = rig.arm
    arm.hide_target()
    rig.place(setup.centre)
    arm.set_target(setup.target)
    start_s = arm.time
    body = TouchDelay(arm, delay_s, rig.dt)
    rec = babbling.swing_until_hits(
        body,
        rig.tracker,
        rng,
        rig.cfg.swing,
        control_dt=rig.dt,
        max_time_s=max_s,
        theta_center=setup.centre,
        n_hits=None,
        on_step=judge,
    )
    return rec, start_s, body.delay_steps


def swing_stick(
    rig: Rig, mem: VisuotactileMemory, rng: np.random.Generator, ctx: registry.RunContext
) -> Swinging:
    """Hold the stick and swing it across a target only the stick reaches, judging each hit as it comes.

    The swing stops at the first hit the memory attributes to the stick's tip (the stick is
    incorporated) or after ``protocol.swing_max_s``; touch lags vision by
    ``timing.visuotactile_delay_s`` (0: the robot's own timing).

    Raises:
        ConfigError: If the swing target is out of the stick's reach.
    """
    cfg, pr = rig.cfg, rig.cfg.protocol
    rho = (
        pr.swing_target_rho if pr.swing_target_rho is not None else float(np.mean(rig.zones.bounds["stick"]))
    )
    ang = np.radians(pr.swing_target_deg)
    target = rho * np.array([np.cos(ang), np.sin(ang)])
    # the experimenter puts the target in the swing's path: the shoulder turned back from the
    # posture that puts the tip on it, so swings reach it near their end, as a reach arrives
    l_tip = cfg.arm.l2 + cfg.tool.length
    centre = babbling.swing_centre(cfg.arm.l1, l_tip, target, rig.limits, -pr.swing_offset_rad)
    if centre is None:
        raise ConfigError(
            f"the swing target at {rho:.3f} m is out of the stick's reach; set protocol.swing_target_rho"
        )
    setup = Swinging(target=target, centre=centre, start_s=0.0, times=[], judged=[])
    with ctx.phase("2 stick swinging", total=1) as ph:
        rig.arm.hold_stick(True)
        judge = HitJudge(mem, rig.dt, pr.window_before_s, cfg.memory.delay_s, stop_on_tip=True)
        rec, setup.start_s, _ = _swing_across(
            rig, setup, cfg.timing.visuotactile_delay_s, rng, judge, pr.swing_max_s
        )
        rig.grade(rec)
        ph.advance()
    setup.times, setup.judged = judge.t, judge.decisions
    return setup


# ----------------------------------------------------- 2b: timing control (ours; "timing is crucial")
def delay_touch(
    rig: Rig, mem: VisuotactileMemory, setup: Swinging, streams: RngStreams, ctx: registry.RunContext
) -> list[DelayTrial]:
    """Repeat the swing with touch delayed behind vision by each ``protocol.delay_sweep_s``.

    Hits delayed by ``protocol.decoy_min_delay_s`` or more, and hits on the stick's shaft, are
    decoys the memory must reject (:mod:`.metrics` counts them).
    """
    cfg, pr = rig.cfg, rig.cfg.protocol
    delays = np.asarray(pr.delay_sweep_s, dtype=float)
    trials = []
    with ctx.phase("5 timing control (delays)", total=len(delays)) as ph:
        for k, delay in enumerate(delays):
            judge = HitJudge(
                mem, rig.dt, pr.window_before_s, cfg.memory.delay_s, max_judged=pr.hits_per_delay
            )
            rec, _, lag = _swing_across(
                rig, setup, float(delay), streams.fresh(f"delay-{k}"), judge, pr.delay_swing_max_s
            )
            truth = rig.grade(rec)
            trials.append(
                DelayTrial(
                    delay_s=float(delay),
                    to_tip=[dec.source == "stick_tip" for _, dec, _ in judge.decisions],
                    at_tip=[
                        grading.tip_hit(truth, on - lag, pr.tip_contact_tol_m) for on, _, _ in judge.decisions
                    ],
                )
            )
            ph.advance()
    return trials


def poke_decoys(
    rig: Rig, mem: VisuotactileMemory, setup: Swinging, rng: np.random.Generator, ctx: registry.RunContext
) -> list[list[str | None]]:
    """The experimenter pushes the target into the still stick's shaft: touch no tracked point caused.

    Returns:
        For each poke, the sources the memory gave the touches it felt (none must be the tip).
    """
    cfg, pr = rig.cfg, rig.cfg.protocol
    contact = cfg.arm.target_radius + cfg.arm.stick_radius
    sources = []
    with ctx.phase("5 timing control (pokes)", total=pr.poke_decoys) as ph:
        for _ in range(pr.poke_decoys):
            rig.arm.hide_target()
            rig.place(setup.centre)
            tip, hand = grading.stick_pose(rig.arm)  # the experimenter sees where the stick is
            path = poking.poke_path(
                tip, hand, rng, cfg.poke, stick_length=cfg.tool.length, contact_m=contact, control_dt=rig.dt
            )
            judge = HitJudge(mem, rig.dt, pr.window_before_s, cfg.memory.delay_s, max_judged=1)
            rec = poking.push_target(
                rig.arm,
                path,
                tracker=rig.tracker,
                control_dt=rig.dt,
                hold_after_s=cfg.memory.delay_s + cfg.poke.settle_s,
                on_step=judge,
                frame_sink=rig.sink,
            )
            rig.grade(rec)
            sources.append([dec.source for _, dec, _ in judge.decisions])
            ph.advance()
    return sources


# ------------------------------------------------ 3: controller learning (sec. 4.3, 5; Figs. 13-14)
def learn_controller(rig: Rig, rng: np.random.Generator, ctx: registry.RunContext) -> ControllerLearning:
    """Joint babbling with the stick in free space; the perceptron learns J_c^-1 every 500 ms (eqs. 13-16)."""
    cfg, pr = rig.cfg, rig.cfg.protocol
    l1, l2 = cfg.arm.l1, cfg.arm.l2
    learner = JacobianLearner(cfg.jacobian)
    every = max(1, int(round(cfg.jacobian.period_s / rig.dt)))
    at = slice(every - 1, None, every)  # the sampled steps (vision exists there)
    errors: list[np.ndarray] = []
    first: dict[str, np.ndarray] = {}
    lo_lim, hi_lim = (
        rig.limits[:, 0] + pr.babble_limit_margin_rad,
        rig.limits[:, 1] - pr.babble_limit_margin_rad,
    )
    with ctx.phase("3 controller learning", total=pr.jacobian_episodes) as ph:
        # babble in free space: contacts with the target would push the compliant palm and bias J_c
        rig.arm.hide_target()
        for ep in range(pr.jacobian_episodes):
            lo, hi = rig.zones.bounds["stick"]
            rho = rng.uniform(lo, hi)
            a = np.radians(rng.uniform(*pr.babble_centre_deg))
            c = kinematics.inverse(np.array([rho * np.cos(a), rho * np.sin(a)]), l1, l2 + cfg.tool.length)
            rig.place(np.clip(c, lo_lim, hi_lim))
            cmds = babbling.joint_babbling(
                rig.arm.joint_angles(), rig.limits, rng, cfg.babbling, control_dt=rig.dt
            )
            rec = run_commands(rig.arm, cmds, tracker=rig.tracker, control_dt=rig.dt, vision_every=every)
            rig.grade(rec)
            x, dth = babbling_pairs(rec["theta_cmd"][at], rec["vision"]["stick_tip"][at], l1, l2)
            errors.append(learner.update(x, dth))
            if ep == 0:
                first = {"hand": rec["vision"]["hand"][at], "tip": rec["vision"]["stick_tip"][at]}
            ph.advance()
    return ControllerLearning(jc=learner.jc, errors=errors, hand=first["hand"], tip=first["tip"])


# -------------------------------------------------------- 4: reaching with hand or stick (Fig. 15)
def _test_reach(rig: Rig, target: np.ndarray, zone: str, stick: effectors.Effector | None) -> TestReach:
    """Simulate hand and stick reaches to ``target``, take the hand if it can, else the stick; execute."""
    arm, cfg, pr = rig.arm, rig.cfg, rig.cfg.protocol
    arm.hide_target()
    arm.hold_stick(True)
    rig.place(np.radians(cfg.arm.initial_angles_deg))
    arm.set_target(target)
    seen = rig.see()
    cands = [(effectors.hand_effector(cfg.arm.l1, cfg.arm.l2), seen["hand"])]
    if stick is not None:
        cands.append((stick, seen["stick_tip"]))
    visible = bool(np.all(np.isfinite(seen["target"])))
    if not visible:  # a target the camera cannot see is not reached
        dec = reaching.Decision(effector=None, plans={}, chosen=None)
    else:
        dec = reaching.decide(
            cands,
            arm.joint_angles(),
            seen["target"],
            limits=rig.limits,
            speed=pr.test_reach_speed,
            phis_deg=pr.test_approach_deg,
            config=cfg.reach,
        )
    choice = {"hand": "hand", "stick_tip": "stick", None: "none"}[dec.effector]
    rec, truth = None, None
    if dec.chosen is not None:
        arm.hold_stick(choice == "stick")
        rec = reaching.execute(
            arm,
            dec.chosen,
            rig.tracker,
            control_dt=rig.dt,
            hold_s=pr.test_hold_s,
            stop_after_touch_s=pr.test_stop_after_touch_s,
            frame_sink=rig.sink,
        )
        truth = rig.grade(rec)
    ok = grading.reach_succeeded(choice, zone, rec, truth)
    return TestReach(target, zone, visible, dec, choice, rec, ok)


def reach_hand_or_stick(
    rig: Rig, jc: np.ndarray | None, rng: np.random.Generator, ctx: registry.RunContext
) -> list[TestReach]:
    """Reach each test target with the hand, the stick (through the learned ``jc``) or not at all.

    Args:
        rig: The robot.
        jc: The learned J_c, or ``None`` if the stick was not incorporated (then it is not used).
        rng: Draws the test targets.
        ctx: The run context.
    """
    cfg = rig.cfg
    l1, l2 = cfg.arm.l1, cfg.arm.l2
    targets, zone = grading.test_targets(rig.zones, cfg.protocol, l1, l2, cfg.tool.length, rig.limits, rng)
    stick = effectors.tool_effector(l1, l2, jc) if jc is not None else None
    trials = []
    with ctx.phase("4 reaching: hand or stick", total=len(targets)) as ph:
        for target, z in zip(targets, zone, strict=True):
            trials.append(_test_reach(rig, target, z, stick))
            ph.advance()
    return trials


# ---------------------------------------------------------------------------------------- the run
@contextlib.contextmanager
def _timed(timings: dict[str, float], name: str) -> Iterator[None]:
    t0 = time.perf_counter()
    yield
    timings[name] = time.perf_counter() - t0


def run(cfg: ToolUseConfig, seed: int, ctx: registry.RunContext) -> RunResult:
    """Execute the tool-use protocol (see the package docstring) and grade it."""
    streams = RngStreams(seed)
    arm_cfg = apply_overrides(cfg.arm, {"stick_length": cfg.tool.length})  # the stick is tool.length
    timings: dict[str, float] = {}
    with PlanarArm(arm_cfg) as body:
        arm = grading.Witness(body)
        with _timed(timings, "calibration"), ctx.phase("camera calibration", total=1) as ph:
            tracker = calibrate(arm)
            ph.advance()
        z = zones(arm_cfg.l1, arm_cfg.l2, cfg.tool.length, elbow_max_deg=arm_cfg.elbow_limits_deg[1])
        rig = Rig(arm, tracker, cfg, z, ctx.add_frame if ctx.video else None)
        mem = VisuotactileMemory(cfg.memory)
        with _timed(timings, "hand_reaching"):
            hand = learn_bare_hand(rig, mem, streams["protocol"], ctx)
        with _timed(timings, "swinging"):
            swing = swing_stick(rig, mem, streams["swing"], ctx)
        with _timed(timings, "timing_control"):
            delays = delay_touch(rig, mem, swing, streams, ctx)
            pokes = poke_decoys(rig, mem, swing, streams["pokes"], ctx)
        with _timed(timings, "controller_learning"):
            controller = learn_controller(rig, streams["babbling"], ctx) if swing.incorporated else None
        with _timed(timings, "tool_reaching"):
            tests = reach_hand_or_stick(rig, controller.jc if controller else None, streams["targets"], ctx)
        sim_time = arm.time  # the arm is never reset: its clock is the run's robot time
    m, series = metrics.assemble(cfg, hand, swing, delays, pokes, controller, tests, arm.vision_errors())
    return RunResult(
        experiment=NAME,
        seed=seed,
        config=cfg.to_dict(),
        metrics=m,
        series=series,
        sim_time_s=sim_time,
        timings={"phase_wall_s": timings},
    )
