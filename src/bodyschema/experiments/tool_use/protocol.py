"""The tool-use protocol, one function per paper step in the paper's order, assembled from library parts.

:func:`run` executes the steps on one arm that is never reset (its clock is the run's robot time);
each returns a record (:mod:`.records`) that :mod:`.metrics` reads, and :mod:`.grading` is the only
place that reads the simulator's truth.  The package docstring maps each step to its section.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bodyschema.behaviour import babbling, effectors, paths, reaching, staging
from bodyschema.behaviour.calibration import calibrate_camera, calibrate_lens_with_board, marker_tracker
from bodyschema.behaviour.hit_judge import HitJudge, own_lag
from bodyschema.behaviour.recording import concat_records, run_commands
from bodyschema.behaviour.workspace import Zones, zones
from bodyschema.embodiments.planar_arm import BOARD_PATTERN, BOARD_SQUARE_M, PlanarArm
from bodyschema.errors import ConfigError, ProtocolError, SensorError
from bodyschema.experiments import registry
from bodyschema.experiments.tool_use import study
from bodyschema.experiments.tool_use.config import (
    CAMERA_SETTINGS,
    HAND_SETTINGS,
    NAME,
    SWING_SETTINGS,
    ToolUseConfig,
)
from bodyschema.experiments.tool_use.controls import cross_wires, delay_touch, poke_decoys
from bodyschema.experiments.tool_use.grading import (
    Witness,
    draw_test_targets,
    reach_succeeded,
    stick_contacts,
    tip_hit,
    tool_geometry,
    touched_with,
)
from bodyschema.experiments.tool_use.metrics import assemble
from bodyschema.experiments.tool_use.records import (
    ControllerLearning,
    HandLearning,
    HandReach,
    Swinging,
    TestReach,
)
from bodyschema.experiments.tool_use.rig import Rig, arm_config, timed, turned_limits
from bodyschema.models import kinematics
from bodyschema.models.jacobian_learner import JacobianLearner, babbling_pairs_at
from bodyschema.models.posture_jacobian import PostureJacobian
from bodyschema.models.visuotactile_memory import VisuotactileMemory
from bodyschema.perception.markers import MarkerTracker
from bodyschema.perception.tracking import MarkerTracks
from bodyschema.results import RunResult
from bodyschema.rng import RngStreams

__all__ = [
    "calibrate",
    "learn_bare_hand",
    "swing_stick",
    "delay_touch",
    "poke_decoys",
    "learn_controller",
    "reach_hand_or_stick",
    "run",
]


# ------------------------------------------------------------------------- 0: calibration (sec. 4.1)
def calibrate(arm: Any, method: str = "homography") -> MarkerTracker:
    """Calibrate the camera to the body once, before the experiments, and track the body's markers.

    "We pre-calculate the transformation from camera-centered coordinates to body-centered
    coordinates ... using a set of perspective images collected with the camera before performing
    the actual experiments" (sec. 4.1): the calibration marker is shown on a 7 x 7 grid of known
    table positions and a homography is fitted to its pixel centroids.  "We pre-calibrate the
    distortion of the lens": with ``method="opencv"`` the lens's intrinsics and distortion are
    first recovered by OpenCV's standard procedure from a checkerboard held in several poses, and
    the homography is fitted to undistorted pixels.

    Args:
        arm: The body (through the witness).
        method: ``camera.lens_calibration``: ``"homography"`` or ``"opencv"``.

    Returns:
        The tracker of the hand, stick-tip and target markers in body coordinates.
    """
    try:
        lens = calibrate_lens_with_board(arm, BOARD_PATTERN, BOARD_SQUARE_M) if method == "opencv" else None
        return marker_tracker(arm, calibrate_camera(arm, lens=lens))
    except SensorError as exc:
        raise ProtocolError("camera calibration", str(exc), CAMERA_SETTINGS) from None


# ------------------------------------------------------------------ 1: temporal integration (sec. 5)
def _hand_reach(rig: Rig, mem: VisuotactileMemory, target: np.ndarray, phi: float) -> HandReach | None:
    """Reach ``target`` from ``phi`` with the bare hand (simulated first) and learn the episode.

    The arm is placed where a Bezier path arrives along ``phi`` (target hidden meanwhile), the
    target appears, the robot sees both, plans the path by internal simulation, rests ``still_s``
    seen, then executes and keeps pressing ``hold_s``; the memory learns the rest and the reach.

    Returns:
        The reach, or ``None`` if no start posture or no executable path exists for ``phi``.
    """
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
    touched = touched_with(rec, rig.grade(rec), "fingertip")
    t, d, phi_t, touch = rig.streams(concat_records(still, rec), "hand")
    stored = mem.learn_episode(t, d, phi_t, touch) > 0
    return HandReach(float(phi), t, d, phi_t, touch, stored, touched)


def learn_bare_hand(
    rig: Rig, mem: VisuotactileMemory, rng: np.random.Generator, ctx: registry.RunContext
) -> HandLearning:
    """Reach targets with the bare hand from every approach direction; the memory learns each episode.

    "The hand reaches the target by approaching it from four different directions ... The robot
    first simulates all movements, then selects a possible trajectory, and eventually executes the
    movement ... Because the visual patterns are cluttered after contact, they are delayed by 1500
    [msec], and then fed as learning signals to the associative memory" (sec. 5).

    Args:
        rig: The robot.
        mem: The visuo-tactile memory (GNN + NNN), learning in place.
        rng: Draws the targets within ``protocol.hand_target_rho`` / ``hand_target_deg``.
        ctx: The run context (progress).

    Returns:
        The reaches planned and executed, with the memory's streams of each.

    Raises:
        ProtocolError: If no reach gave the memory an episode (no touch): the bare-hand targets are
            out of reach, or the arm cannot press its switches, with these settings.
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
        raise ProtocolError("hand learning", "no bare-hand reach touched the target", HAND_SETTINGS)
    return out


# ---------------------------------------------------- 2: stick swinging and rationalization (sec. 5)
def swing_stick(
    rig: Rig, mem: VisuotactileMemory, rng: np.random.Generator, ctx: registry.RunContext
) -> Swinging:
    """Hold the stick and swing it across a target only the stick reaches, judging each hit as it comes.

    "When the robot accidentally hits the target with the tip of the stick, it obtains concurrent
    tactile and visual information ... If the visual and tactile feedback is temporally consistent
    with the stored information, the robot becomes 'aware' of the extension of its hand" (sec. 5).
    The swing stops at the first hit the memory attributes to the stick's tip (the stick is
    incorporated) or after ``protocol.swing_max_s``; touch lags vision by
    ``timing.visuotactile_delay_s`` (0: the robot's own timing).

    Args:
        rig: The robot.
        mem: The memory learned in step 1.
        rng: Draws the swings.
        ctx: The run context.

    Returns:
        The swing's set-up (target, centre, start time) and every judged hit.

    Raises:
        ProtocolError: If the swing target is out of the stick's reach.
    """
    cfg, pr = rig.cfg, rig.cfg.protocol
    rho = (
        pr.swing_target_rho if pr.swing_target_rho is not None else float(np.mean(rig.zones.bounds["stick"]))
    )
    ang = np.radians(pr.swing_target_deg)
    target = rho * np.array([np.cos(ang), np.sin(ang)])
    # the experimenter puts the target in the swing's path: the shoulder turned back from the
    # posture that puts the tip on it, so swings reach it near their end, as a reach arrives
    reach, turn = tool_geometry(cfg)  # the tool's end: a point at reach on a line turned from the forearm
    lim = turned_limits(rig.limits, turn)
    centre = babbling.swing_centre(cfg.arm.l1, reach, target, lim, -pr.swing_offset_rad)
    centre = None if centre is None else centre - np.array([0.0, turn])
    if centre is None:
        raise ProtocolError(
            "stick swinging",
            f"the swing target at {rho:.3f} m is out of the stick's reach",
            SWING_SETTINGS,
        )
    setup = Swinging(target=target, centre=centre, start_s=0.0, times=[], judged=[])
    with ctx.phase("2 stick swinging", total=1) as ph:
        rig.arm.hold_stick(True)
        judge = HitJudge(
            mem, rig.dt, pr.window_before_s, cfg.memory.delay_s, stop_on_tip=True, tip_bar=rig.tip_bar()
        )
        delay_s = cfg.timing.visuotactile_delay_s
        rec, setup.start_s, lag = rig.swing(target, centre, delay_s, rng, judge, pr.swing_max_s)
        truth = rig.grade(rec)
        ph.advance()
    setup.times, setup.judged = judge.t, judge.decisions
    setup.at_tip = [tip_hit(truth, on - lag, pr.tip_contact_tol_m) for on, _, _ in judge.decisions]
    return setup


# ------------------------------------------------ 3: controller learning (sec. 4.3, 5; Figs. 13-14)
def learn_controller(rig: Rig, rng: np.random.Generator, ctx: registry.RunContext) -> ControllerLearning:
    """Joint babbling with the stick in free space; the perceptron learns J_c^-1 every 500 ms (eqs. 13-16).

    "During the learning of the controller, the robot moved individually its joints for 25 [sec]
    ... The resulting visual patterns dr_s[t] as well as the perceived movement dtheta[t] were fed
    every 500 msec ... The experiment was repeated 50 times with a fixed learning coefficient"
    (sec. 5).  Each episode starts from a posture that puts the tip within the stick's zone; vision
    is rendered only at the 500 ms samples.

    Args:
        rig: The robot.
        rng: Draws each episode's centre and its oscillations.
        ctx: The run context.

    Returns:
        The learned J_c, the learning errors and the first episode's seen paths (Fig. 13).
    """
    cfg, pr = rig.cfg, rig.cfg.protocol
    l1, l2 = cfg.arm.l1, cfg.arm.l2
    learner = JacobianLearner(cfg.jacobian)
    # a tool off the forearm's axis has a posture-dependent J_c: learned beside the perceptron, used to reach
    bent = cfg.tool.shape != "straight"
    model = PostureJacobian(rig.limits, l1, l2, cfg.posture_jacobian) if bent else None
    reach, turn = tool_geometry(cfg)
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
            c = kinematics.inverse(np.array([rho * np.cos(a), rho * np.sin(a)]), l1, reach) - [0.0, turn]
            rig.place(np.clip(c, lo_lim, hi_lim))
            cmds = babbling.joint_babbling(
                rig.arm.joint_angles(), rig.limits, rng, cfg.babbling, control_dt=rig.dt
            )
            rec = run_commands(rig.arm, cmds, tracker=rig.tracker, control_dt=rig.dt, vision_every=every)
            rig.grade(rec)
            mid, x, dth = babbling_pairs_at(rec["theta_cmd"][at], rec["vision"]["stick_tip"][at], l1, l2)
            errors.append(learner.update(x, dth))
            if model is not None:
                errors[-1] = model.update(mid, x, dth)
            if ep == 0:
                first = {"hand": rec["vision"]["hand"][at], "tip": rec["vision"]["stick_tip"][at]}
            ph.advance()
    if not np.all(np.isfinite(learner.jc)):
        raise ProtocolError(
            "controller learning",
            "the J_c perceptron diverged (J_c not finite)",
            ("jacobian.eta", "jacobian.normalized", "babbling.amplitude_rad"),
        )
    return ControllerLearning(jc=learner.jc, errors=errors, hand=first["hand"], tip=first["tip"], model=model)


# -------------------------------------------------------- 4: reaching with hand or stick (Fig. 15)
def _test_reach(rig: Rig, target: np.ndarray, zone: str, stick: effectors.Effector | None) -> TestReach:
    """Simulate hand and stick reaches to ``target``, take the hand if it can, else the stick; execute.

    The arm starts at rest holding the stick; a target the camera cannot see is not reached. The
    stick is removed for a hand reach, so only the chosen effector can touch.
    """
    arm, cfg, pr = rig.arm, rig.cfg, rig.cfg.protocol
    arm.hide_target()
    arm.hold_stick(True)
    rig.place(np.radians(cfg.arm.initial_angles_deg))
    arm.set_target(target)
    seen = rig.see()
    cands = [(effectors.hand_effector(cfg.arm.l1, cfg.arm.l2), seen["hand"])]
    if stick is not None:
        cands.append((stick, seen["stick_tip"]))
    visible, staged = bool(np.all(np.isfinite(seen["target"]))), cfg.reach.tool_plan == "staged"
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
            tool_end_first=cfg.reach.tool_plan != "least_travel",
            staging=staging.stager(cands[0][0], rig, seen["target"]) if staged else None,
        )
    choice = {"hand": "hand", "stick_tip": "stick", None: "none"}[dec.effector]
    rec, truth = None, None
    if dec.chosen is not None:
        arm.hold_stick(choice == "stick")
        kw = dict(control_dt=rig.dt, hold_s=pr.test_hold_s, stop_after_touch_s=pr.test_stop_after_touch_s)
        kw["frame_sink"] = rig.sink
        if "stage_s" in dec.chosen.extra and stick is not None:
            plan_kw = dict(limits=rig.limits, speed=pr.test_reach_speed, config=cfg.reach)
            rec = staging.execute_staged(arm, dec.chosen, stick, rig.see, plan_kw, tracker=rig.tracker, **kw)
        else:
            rec = reaching.execute(arm, dec.chosen, rig.tracker, **kw)
        truth = rig.grade(rec)
    ok = reach_succeeded(choice, zone, rec, truth)
    out = TestReach(target, zone, visible, dec, choice, rec, ok)
    if rec is not None and truth is not None and choice == "stick":
        out.tip_touched, out.stick_contacts, out.contact_at_tip = stick_contacts(
            rec, truth, pr.tip_contact_tol_m
        )
    return out


def _reach_jc(learned: ControllerLearning | None) -> Any:
    """The ``J_c`` the robot reaches with: ``J_c(theta)`` for a tool off the forearm's axis, the
    perceptron's constant one for the straight stick, ``None`` for a tool not incorporated."""
    if learned is None:
        return None
    return learned.model.jc if learned.model is not None else learned.jc


def reach_hand_or_stick(
    rig: Rig, jc: Any, rng: np.random.Generator, ctx: registry.RunContext
) -> list[TestReach]:
    """Reach each test target with the hand, the stick (through the learned ``jc``) or not at all.

    "The robot was able to judge whether the target was reachable by the hand or if the stick had to
    be employed. Here, it could successfully opt to use the tool and execute one of the possible
    paths" (sec. 5, Fig. 15). The targets lie uniformly over the table the camera sees, near the
    zone boundaries too (``protocol.test_targets``).

    Args:
        rig: The robot.
        jc: The learned J_c (a (2, 2) matrix or a function of the posture), or ``None`` if the stick
            was not incorporated (then it is not used).
        rng: Draws the test targets.
        ctx: The run context.
    """
    cfg = rig.cfg
    l1, l2 = cfg.arm.l1, cfg.arm.l2
    targets, zone, margins = draw_test_targets(rig.zones, cfg, rig.limits, rng)
    stick = effectors.tool_effector(l1, l2, jc) if jc is not None else None
    trials = []
    with ctx.phase("4 reaching: hand or stick", total=len(targets)) as ph:
        for target, z, margin in zip(targets, zone, margins, strict=True):
            trials.append(_test_reach(rig, target, z, stick))
            trials[-1].margin_m = float(margin)
            ph.advance()
    return trials


# ---------------------------------------------------------------------------------------- the run
def _tracked(calibrated: MarkerTracker, arm: Any, cfg: ToolUseConfig) -> Any:
    """The marker tracker of a tool's body: the calibrated camera, tracked on that body's clock."""
    return MarkerTracks(calibrated, lambda: arm.time, cfg.tracking) if cfg.tracking.enabled else calibrated


def _workspace(cfg: ToolUseConfig) -> Zones:
    """The experimenter's zones of the hand's and the tool's reach (where swing and babbling go)."""
    reach, turn = tool_geometry(cfg)
    try:
        elbow_max = cfg.arm.elbow_limits_deg[1] + np.degrees(turn)
        return zones(cfg.arm.l1, cfg.arm.l2, reach - cfg.arm.l2, elbow_max_deg=elbow_max)
    except ConfigError as exc:
        raise ProtocolError("workspace", str(exc), ("arm.l1", "arm.l2", "tool.length")) from None


STEPS = study.Steps(
    arm_config=arm_config,
    workspace=_workspace,
    swing_stick=swing_stick,
    learn_controller=learn_controller,
    test_reach=_test_reach,
)
"""The steps the study of the other tool shapes repeats (:mod:`.study`)."""


def run(cfg: ToolUseConfig, seed: int, ctx: registry.RunContext) -> RunResult:
    """Execute the tool-use protocol (see the package docstring) and grade it.

    Args:
        cfg: The experiment's configuration.
        seed: The run seed (named streams: protocol, swing, delay-<k>, pokes, babbling, targets).
        ctx: Progress callbacks and the video sink.

    Returns:
        The run's metrics and series; ``sim_time_s`` is the arm's clock (it is never reset).
    """
    streams = RngStreams(seed)
    arm_cfg = arm_config(cfg)  # the tool is tool.*
    timings: dict[str, float] = {}
    with PlanarArm(arm_cfg, lens=cfg.camera, rng=streams["camera"]) as body:
        arm = Witness(body)
        with timed(timings, "calibration"), ctx.phase("camera calibration", total=1) as ph:
            tracker = calibrate(arm, cfg.camera.lens_calibration)
            ph.advance()
        calibrated = tracker  # the camera's calibration: the same for every tool's body
        tracks = None
        if cfg.tracking.enabled:
            tracks = MarkerTracks(tracker, lambda: arm.time, cfg.tracking)
            tracker = tracks  # type: ignore[assignment]  # the same interface, tracked through gaps
        z = _workspace(cfg)
        rig = Rig(arm, tracker, cfg, z, ctx.add_frame if ctx.video else None)
        mem = VisuotactileMemory(cfg.memory)
        with timed(timings, "hand_reaching"):
            hand = learn_bare_hand(rig, mem, streams["protocol"], ctx)
            if cfg.memory.rationalization.lag_zero == "own_reaches":  # the test's zero: its own touches
                own = [(r.t, r.d, r.phi, r.touch) for r in hand.reaches if r.stored]
                mem.lag_zero_s = own_lag(mem, own, rig.dt, cfg.protocol.window_before_s, cfg.memory.delay_s)
        with timed(timings, "swinging"):
            swing = swing_stick(rig, mem, streams["swing"], ctx)
        with timed(timings, "timing_control"):
            delays = delay_touch(rig, mem, swing, streams, ctx)
            pokes = poke_decoys(rig, mem, swing, streams["pokes"], ctx)
            crossed = cross_wires(rig, mem, swing, streams["crossed"], ctx)
        with timed(timings, "controller_learning"):
            controller = learn_controller(rig, streams["babbling"], ctx) if swing.incorporated else None
        with timed(timings, "tool_reaching"):
            tests = reach_hand_or_stick(rig, _reach_jc(controller), streams["targets"], ctx)
        n_eval = cfg.study.eval_postures
        jc_eval = study.evaluate_jc(arm, cfg, controller, streams["jc-eval"], n_eval) if controller else None
        sim_time = arm.time  # the arm is never reset: its clock is the run's robot time
    lens = tracker.calibration.lens
    reproj = lens.reprojection_error_px if lens is not None else None
    m, series = assemble(
        cfg,
        hand,
        swing,
        delays,
        pokes,
        crossed,
        controller,
        tests,
        arm.vision_errors(),
        reproj,
        tracks.counts if tracks is not None else None,
    )
    m["rationalization_lag_zero_s"] = mem.lag_zero_s
    main = study.ToolStudy(cfg.tool.shape, swing, delays, controller, tests, jc_eval, sim_time)
    with timed(timings, "tool_study"):
        tools = study.study_tools(STEPS, cfg, mem, lambda a: _tracked(calibrated, a, cfg), streams, ctx)
    sim_time += study.merge(m, series, main, tools, cfg)  # the other tools' bodies' robot time
    return RunResult(
        experiment=NAME,
        seed=seed,
        config=cfg.to_dict(),
        metrics=m,
        series=series,
        sim_time_s=sim_time,
        timings={"phase_wall_s": timings},
    )
