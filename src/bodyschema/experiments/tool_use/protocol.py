"""The tool-use experiment: a planar arm incorporates a stick into its body schema by timing.

Paper: "Adaptive body schema for robotic tool-use" (``shared/papers/000_...``), section 5.  The
protocol, as assembled here from library parts:

1. **Temporal integration (bare hand).**  The camera is calibrated once.  The hand reaches targets
   by quadratic Bezier paths arriving from ``phi = 60, 90, 240, 270`` deg, each simulated
   internally first and rejected at the joint limits; the executed reaches give the visuo-tactile
   patterns of Fig. 11 (hand-target distance ``d[t]`` and direction ``phi[t]`` from vision, palm
   switches ``A``, ``B``), which the spatio-temporal memory (GNN + NNN) learns with the visual
   signal delayed by 1.5 s.
2. **Stick swinging and rationalization.**  The stick is placed in the hand and the target put
   where only the stick reaches.  The arm swings until the switches report a hit; the tactile
   pattern recalls the learned visual pattern (Fig. 12), which is compared with what the hand and
   the stick tip actually did.  When the stick tip's pattern is consistent, the stick is
   incorporated; the robot time from the first swing to that moment is reported.
3. **Controller learning.**  Joint babbling for 25 s episodes, 50 repetitions; every 500 ms the
   perceptron learns ``(J_h^-1 dr_s, dtheta)`` and becomes ``J_c^-1`` (Fig. 13).
4. **Reaching with hand or stick.**  For each test target the robot simulates its hand's and its
   stick's reaches (the stick through the learned ``J_c``) and takes the hand if it can, the stick
   if only the stick can, or reports the target unreachable (Fig. 15); the chosen reach is executed
   and graded from the physics (which geom touched the target).
5. **Timing control.**  The swing of step 2 is repeated with the touch delayed behind vision by
   each of ``protocol.delay_sweep_s``; the incorporation rate against delay is the paper's claim
   that timing is crucial.  Hits with a delay of ``protocol.decoy_min_delay_s`` or more, and hits
   whose contact was not at the stick tip (the stick's shaft), are decoys and must be rejected.

``timing.visuotactile_delay_s`` applies the delay to step 2 itself: with a delay the stick must not
be incorporated, and then no ``J_c`` is learned and the stick is not used in step 4.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from pydantic import Field, model_validator

from bodyschema.behaviour import babbling, reaching
from bodyschema.behaviour.hit_judge import HitJudge, distance_and_direction
from bodyschema.behaviour.recording import run_commands
from bodyschema.behaviour.workspace import sample_targets, zones
from bodyschema.config import Config, apply_overrides, param
from bodyschema.embodiments.planar_arm import PlanarArm, PlanarArmConfig, calibrate_camera
from bodyschema.errors import ConfigError
from bodyschema.experiments import registry
from bodyschema.models import kinematics
from bodyschema.models.jacobian_learner import JacobianLearner, JacobianLearnerConfig
from bodyschema.models.jacobian_learner import babbling_pairs as jacobian_pairs
from bodyschema.models.visuotactile_memory import MemoryConfig, RationalizationConfig, VisuotactileMemory
from bodyschema.perception.markers import MarkerTracker
from bodyschema.results import RunResult
from bodyschema.rng import RngStreams
from bodyschema.sensors.delay import TouchDelay

__all__ = ["ToolUseConfig", "run", "SPEC"]

NAME = "tool-use"


# --------------------------------------------------------------------------------------- config
class ToolConfig(Config):
    """The stick."""

    length: float = param(
        0.12,
        unit="m",
        doc="stick length from the hand point to the tip, collinear with the forearm (paper silent; "
        "extends the reach from 0.20 to 0.32 m)",
        gt=0,
        le=0.4,
    )


class TimingConfig(Config):
    """Sensing rates and the injected visuo-tactile delay."""

    control_period_s: float = param(
        0.05, unit="s", doc="control and camera period (20 Hz; Table 1's dt)", gt=0.005, le=0.2
    )
    visuotactile_delay_s: float = param(
        0.0,
        unit="s",
        doc="delay of touch behind vision during stick swinging (0: the robot's own timing); "
        "with a delay the stick must not be incorporated",
        ge=0,
        le=5.0,
    )


class ProtocolConfig(Config):
    """The paper's section-5 protocol."""

    approach_deg: tuple[float, ...] = param(
        (60.0, 90.0, 240.0, 270.0),
        unit="deg",
        symbol="phi[t_c]",
        paper=[60, 90, 240, 270],
        doc="approach directions of the bare-hand reaches",
    )
    hand_targets: int = param(
        1,
        doc="target positions reached with the bare hand, each from every approach direction (paper Fig. 11: "
        "one target, four directions; with two targets the NNN's recall blurs, see the closing notes)",
        ge=1,
    )
    hand_target_rho: tuple[float, float] = param(
        (0.125, 0.135), unit="m", doc="range of the bare-hand targets' distance from the shoulder"
    )
    hand_target_deg: tuple[float, float] = param(
        (110.0, 118.0),
        unit="deg",
        doc="range of the bare-hand targets' direction from the shoulder: with the default arm all four "
        "approach directions are executable there without the forearm touching the target",
    )
    reach_start_m: float = param(
        0.05, unit="m", doc="distance from the target where a bare-hand reach starts", gt=0
    )
    reach_offset_deg: float = param(
        -25.0, unit="deg", doc="turn of a reach's start point about the target (a curved Bezier path)"
    )
    reach_speed: float = param(
        0.03, unit="m/s", doc="mean hand speed along a Bezier reach (paper silent)", gt=0
    )
    still_s: float = param(1.0, unit="s", doc="time the hand rests, seen, before each reach", ge=0)
    hold_s: float = param(
        2.0,
        unit="s",
        doc="time the effector keeps pressing after its path ends (> the 1.5 s visual delay)",
        gt=0,
    )
    swing_max_s: float = param(
        120.0, unit="s", doc="longest stick swinging before giving up on incorporation (robot time)", gt=0
    )
    swing_target_rho: float | None = param(
        None,
        unit="m",
        doc="distance of the swing target from the shoulder; None: the middle of the zone only the stick "
        "reaches (0.26 m with the default arm and stick)",
        gt=0,
    )
    swing_amplitude_rad: float = param(
        0.4, unit="rad", doc="largest shoulder swing amplitude (paper silent)", gt=0
    )
    swing_period_s: float = param(4.0, unit="s", doc="swing period (paper silent)", gt=0)
    swing_offset_rad: float = param(
        0.32,
        unit="rad",
        doc="shoulder offset of the swing centre from the posture that puts the tip on the target: swings "
        "that reach the target do so near their end, decelerating as a reach arrives",
    )
    jacobian_episodes: int = param(50, paper=50, doc="joint-babbling episodes (Fig. 13)", ge=1)
    jacobian_episode_s: float = param(25.0, unit="s", paper=25.0, doc="length of one episode", gt=0)
    jacobian_sample_s: float = param(
        0.5, unit="s", paper=0.5, doc="period of the perceptron's learning samples (500 ms)", gt=0
    )
    babble_amplitude_rad: float = param(0.35, unit="rad", doc="largest babbling oscillation", gt=0)
    test_approach_deg: tuple[float, ...] = param(
        (0.0, 45.0, 60.0, 90.0, 135.0, 180.0, 225.0, 240.0, 270.0, 315.0),
        unit="deg",
        doc="approach directions the robot simulates when deciding hand or stick (the paper's four plus "
        "every 45 deg: near the edge of the stick's reach none of the four is executable, paper silent)",
    )
    n_test_targets: int = param(24, doc="test targets for hand-or-stick reaching (Fig. 15)", ge=1)
    delay_sweep_s: tuple[float, ...] = param(
        (0.0, 0.25, 0.5, 1.0, 1.5, 2.0), unit="s", doc="injected delays of the timing control"
    )
    hits_per_delay: int = param(4, doc="hits rationalized at each injected delay", ge=1)
    delay_swing_max_s: float = param(60.0, unit="s", doc="longest swing at each injected delay", gt=0)
    decoy_min_delay_s: float = param(
        0.5, unit="s", doc="hits delayed this much or more count as decoys (must be rejected)", ge=0
    )
    poke_decoys: int = param(
        4, doc="decoy touches made by pushing the target into the stick's shaft while the arm is still", ge=0
    )
    poke_tip_gap_m: float = param(
        0.04,
        unit="m",
        doc="a poke lands at least this far from the stick tip (nearer, it is a tip touch)",
        gt=0,
    )
    test_view_lo: tuple[float, float] = param(
        (-0.28, 0.0),
        unit="m",
        doc="lower corner of the table area test targets are drawn in (calibrated view)",
    )
    test_view_hi: tuple[float, float] = param(
        (0.28, 0.33),
        unit="m",
        doc="upper corner of the table area test targets are drawn in (calibrated view)",
    )
    poke_start_m: float = param(0.05, unit="m", doc="gap between target and stick when a poke starts", gt=0)
    poke_depth_m: float = param(0.01, unit="m", doc="how far a poke pushes past the stick's surface", gt=0)
    poke_s: float = param(1.5, unit="s", doc="duration of the push", gt=0)
    window_before_s: float = param(
        3.0, unit="s", doc="history before a touch onset handed to rationalization", gt=0
    )
    tip_contact_tol_m: float = param(
        0.02, unit="m", doc="a stick contact within this of the tip counts as a tip hit (grading only)", gt=0
    )


_MEMORY_DEFAULT = MemoryConfig(rationalization=RationalizationConfig(r_min=0.6, level_tol_m=0.01))
"""The memory as the tool-use robot uses it: the time-correlation threshold is 0.6, not the model's
generic 0.8.  Measured on the simulated robot, the recall of a bare-hand approach matches the hand's
own approach with r ~ 0.93, but a stick swing approaches faster and straighter than a curved reach,
so a true stick hit scores r ~ 0.75-0.9; the timing itself is judged by the lag and contact tests,
which reject injected delays of 0.5 s and more at any r.  The contact test allows 1 cm (not 3 cm)
between the recalled contact distance and the candidate's: a touch on the stick's shaft leaves the
tip several centimetres from the target, and the hand's and the tip's contact distances differ by
the 6 mm between their radii."""


class ToolUseConfig(Config):
    """Configuration of the tool-use experiment (defaults: the paper's settings).

    ``arm.stick_length`` is taken from ``tool.length``; set the stick with ``tool.length``.
    Table 1's parameters are ``memory.nnn.*`` (dt, tau, tau_prime, lam, alpha_prime, c, c_prime,
    h, kappa).
    """

    tool: ToolConfig = Field(default_factory=ToolConfig)
    timing: TimingConfig = Field(default_factory=TimingConfig)
    protocol: ProtocolConfig = Field(default_factory=ProtocolConfig)
    arm: PlanarArmConfig = Field(default_factory=PlanarArmConfig)
    memory: MemoryConfig = Field(default_factory=lambda: _MEMORY_DEFAULT)
    jacobian: JacobianLearnerConfig = Field(default_factory=JacobianLearnerConfig)

    @model_validator(mode="after")
    def _one_stick_length(self) -> ToolUseConfig:
        default = PlanarArmConfig.model_fields["stick_length"].default
        if self.arm.stick_length not in (default, self.tool.length):
            raise ValueError("set the stick length with tool.length, not arm.stick_length")
        return self


# --------------------------------------------------------------------------------------- helpers
class _Log:
    """Accumulates the vision errors (seen against true marker positions) of every record."""

    def __init__(self) -> None:
        self.err: list[np.ndarray] = []

    def add(self, rec: dict[str, Any]) -> dict[str, Any]:
        for name, seen in rec["vision"].items():
            e = np.linalg.norm(seen - rec["truth"][name], axis=1)
            self.err.append(e[np.isfinite(e)])
        return rec


def _move_to(arm: Any, theta: np.ndarray, dt: float, log: _Log, duration_s: float = 1.0) -> None:
    """Move the joints smoothly to ``theta`` (no vision)."""
    q0 = arm.joint_angles()
    n = max(2, int(round(duration_s / dt)))
    s = np.linspace(0, 1, n + 1)[1:, None]
    s = s**3 * (10 - 15 * s + 6 * s**2)
    log.add(run_commands(arm, q0 + s * (theta - q0), control_dt=dt))


def _concat(a: dict[str, Any], b: dict[str, Any]) -> dict[str, Any]:
    """Two consecutive records as one (the nested ``vision``/``truth`` dicts too)."""
    out: dict[str, Any] = {}
    for key, va in a.items():
        if key not in b:
            continue
        vb = b[key]
        if isinstance(va, dict):
            out[key] = _concat(va, vb)
        elif isinstance(va, np.ndarray) and va.ndim >= 1:
            out[key] = np.concatenate([va, vb])
    return out


def _see(arm: Any, tracker: MarkerTracker) -> dict[str, np.ndarray]:
    return tracker.positions(arm.camera_frame())


def _episode_streams(
    rec: dict[str, Any], point: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    t = rec["t"]
    d, phi = distance_and_direction(rec["vision"][point], rec["vision"]["target"])
    return t, d, phi, rec["switches"].astype(float)


def _tip_hit(rec: dict[str, Any], onset: int, tol: float, truth_window: int = 3) -> bool:
    """Whether the physical contact behind a hit was at the stick tip (grading only)."""
    lo, hi = max(0, onset - truth_window), min(len(rec["t"]), onset + 1)
    geoms = set(rec["contact_geom"][lo:hi].tolist())
    if "stick" not in geoms and "tip_marker" not in geoms:
        return False
    tip = rec["truth"]["stick_tip"][lo:hi]
    tgt = rec["truth"]["target"][lo:hi]
    return bool(np.min(np.linalg.norm(tip - tgt, axis=1)) <= tol + 0.03)


# --------------------------------------------------------------------------------------- protocol
def run(cfg: ToolUseConfig, seed: int, ctx: registry.RunContext) -> RunResult:  # noqa: C901
    """Execute the tool-use protocol (see the module docstring)."""
    streams = RngStreams(seed)
    pr, tm = cfg.protocol, cfg.timing
    dt = tm.control_period_s
    arm_cfg = apply_overrides(cfg.arm, {"stick_length": cfg.tool.length})
    arm = PlanarArm(arm_cfg)
    limits = arm.joint_limits
    l1, l2 = arm_cfg.l1, arm_cfg.l2
    log = _Log()
    sink = ctx.add_frame if ctx.video else None
    series: dict[str, Any] = {}
    metrics: dict[str, Any] = {}
    timings: dict[str, float] = {}
    try:
        # ---------------------------------------------------------------- 0: calibration
        t0 = time.perf_counter()
        with ctx.phase("camera calibration", total=1) as ph:
            tracker = MarkerTracker(calibrate_camera(arm))
            ph.advance()
        timings["calibration"] = time.perf_counter() - t0

        # ---------------------------------------------------------------- 1: bare-hand reaching
        t0 = time.perf_counter()
        mem = VisuotactileMemory(cfg.memory)
        hand = reaching.hand_effector(l1, l2)
        z = zones(l1, l2, cfg.tool.length, elbow_max_deg=arm_cfg.elbow_limits_deg[1])
        rng_p = streams["protocol"]
        arm.hold_stick(False)
        n_reach = pr.hand_targets * len(pr.approach_deg)
        learned, reach_ok, fig11 = 0, 0, {}
        with ctx.phase("1 bare-hand reaching", total=n_reach) as ph:
            for _ in range(pr.hand_targets):
                rho = rng_p.uniform(*pr.hand_target_rho)
                ang = np.radians(rng_p.uniform(*pr.hand_target_deg))
                target = np.array([rho * np.cos(ang), rho * np.sin(ang)])
                for phi in pr.approach_deg:
                    ph.advance()
                    arm.hide_target()
                    start = reaching.approach_start(
                        target, phi, distance=pr.reach_start_m, offset_deg=pr.reach_offset_deg
                    )
                    th0 = reaching.start_posture(l1, l2, start, limits)
                    if th0 is None:
                        continue
                    _move_to(arm, th0, dt, log)
                    arm.set_target(target)
                    seen = _see(arm, tracker)
                    plans = reaching.plan_paths(
                        hand,
                        arm.joint_angles(),
                        seen["hand"],
                        seen["target"],
                        limits=limits,
                        phis_deg=(phi,),
                        speed=pr.reach_speed,
                    )
                    plan = reaching.choose_plan(plans)
                    if plan is None:
                        continue
                    still = log.add(
                        run_commands(
                            arm,
                            [arm.joint_angles()] * int(round(pr.still_s / dt)),
                            tracker=tracker,
                            control_dt=dt,
                            frame_sink=sink,
                        )
                    )
                    rec = log.add(
                        reaching.execute(arm, plan, tracker, control_dt=dt, hold_s=pr.hold_s, frame_sink=sink)
                    )
                    touched = rec["touch_index"] >= 0 and "fingertip" in set(rec["contact_geom"].tolist())
                    reach_ok += int(touched)
                    rec = _concat(still, rec)
                    t, d, phi_t, touch = _episode_streams(rec, "hand")
                    learned += int(mem.learn_episode(t, d, phi_t, touch) > 0)
                    key = f"phi{int(phi)}"
                    if touched and key not in fig11:
                        on = int(np.argmax(touch.any(axis=1)))
                        fig11[key] = {"t": t - t[on], "d": d, "phi": phi_t, "touch": touch}
        series["fig11"] = fig11
        metrics["hand_learning_reaches"] = n_reach
        metrics["hand_learning_touches"] = reach_ok
        metrics["memory_episodes"] = learned
        timings["hand_reaching"] = time.perf_counter() - t0
        if learned == 0:
            raise RuntimeError("no bare-hand reach touched the target; the memory learned nothing")

        # ---------------------------------------------------------------- 2: swinging the stick
        t0 = time.perf_counter()
        ang = np.radians(90.0)
        rho = pr.swing_target_rho if pr.swing_target_rho is not None else float(np.mean(z.bounds["stick"]))
        swing_target = rho * np.array([np.cos(ang), np.sin(ang)])
        # the experimenter puts the target in the swing's path: the shoulder turned back from the
        # posture that puts the tip on it, so swings reach it near their end, as a reach arrives
        centre = babbling.swing_centre(l1, l2 + cfg.tool.length, swing_target, limits, -pr.swing_offset_rad)
        if centre is None:
            raise ConfigError(
                f"the swing target at {rho:.3f} m is out of the stick's reach; set protocol.swing_target_rho"
            )
        swing_kw = {"amplitude_rad": pr.swing_amplitude_rad, "period_s": pr.swing_period_s}
        with ctx.phase("2 stick swinging", total=1) as ph:
            arm.hold_stick(True)
            arm.hide_target()
            _move_to(arm, centre, dt, log)
            arm.set_target(swing_target)
            swing_start = arm.time
            body = TouchDelay(arm, tm.visuotactile_delay_s, dt)
            judge = HitJudge(mem, dt, pr.window_before_s, cfg.memory.delay_s, stop_on_tip=True)
            log.add(
                babbling.swing_until_hits(
                    body,
                    tracker,
                    streams["swing"],
                    theta_center=centre,
                    n_hits=10**9,
                    max_time_s=pr.swing_max_s,
                    control_dt=dt,
                    on_step=judge,
                    **swing_kw,
                )
            )
            ph.advance()
        accepted = [(onset, dec, w) for onset, dec, w in judge.decisions if dec.source == "stick_tip"]
        incorporated = bool(accepted)
        fig12 = accepted[0][2] if accepted else (judge.decisions[0][2] if judge.decisions else {})
        if accepted:
            onset = accepted[0][0]
            # decided once the visual delay after the onset has passed
            metrics["incorporation_sim_time_s"] = round(judge.t[onset] - swing_start + cfg.memory.delay_s, 3)
            metrics["recall_correlation"] = accepted[0][1].scores.get("stick_tip")
        else:
            metrics["incorporation_sim_time_s"] = None
            metrics["recall_correlation"] = None
        metrics["stick_incorporated"] = incorporated
        metrics["swing_hits_judged"] = len(judge.decisions)
        series["fig12"] = fig12
        series["swing_decisions"] = np.array(
            [
                (judge.t[o] - swing_start, d.source == "stick_tip", d.scores.get("stick_tip", np.nan))
                for o, d, _ in judge.decisions
            ],
            dtype=float,
        ).reshape(-1, 3)
        timings["swinging"] = time.perf_counter() - t0

        # ---------------------------------------------------------------- 5: timing control
        t0 = time.perf_counter()
        delays = np.asarray(pr.delay_sweep_s, dtype=float)
        rates, decoys, decoys_rejected, shaft_hits = [], 0, 0, 0
        with ctx.phase("5 timing control (delays)", total=len(delays)) as ph:
            for k, delay in enumerate(delays):
                arm.hide_target()
                _move_to(arm, centre, dt, log)
                arm.set_target(swing_target)
                body = TouchDelay(arm, float(delay), dt)
                judge = HitJudge(
                    mem, dt, pr.window_before_s, cfg.memory.delay_s, max_judged=pr.hits_per_delay
                )
                rec = log.add(
                    babbling.swing_until_hits(
                        body,
                        tracker,
                        streams.fresh(f"delay-{k}"),
                        theta_center=centre,
                        n_hits=10**9,
                        max_time_s=pr.delay_swing_max_s,
                        control_dt=dt,
                        on_step=judge,
                        **swing_kw,
                    )
                )
                ok_n = 0
                for onset, dec, _ in judge.decisions:
                    ok = dec.source == "stick_tip"
                    ok_n += int(ok)
                    at_tip = _tip_hit(rec, onset - body.delay_steps, pr.tip_contact_tol_m)
                    if delay >= pr.decoy_min_delay_s or not at_tip:
                        decoys += 1
                        decoys_rejected += int(not ok)
                        shaft_hits += int(not at_tip and delay < pr.decoy_min_delay_s)
                rates.append(ok_n / len(judge.decisions) if judge.decisions else np.nan)
                ph.advance()
        # touches not caused by a tracked point: the experimenter pushes the target into the stick's
        # shaft while the arm holds still; the switches close, but no tracked point approached
        pokes_rejected = pokes_felt = 0
        with ctx.phase("5 timing control (pokes)", total=pr.poke_decoys) as ph:
            rng_k = streams["pokes"]
            for _ in range(pr.poke_decoys):
                arm.hide_target()
                _move_to(arm, centre, dt, log)
                truth_now = arm.true_positions()
                axis = truth_now["stick_tip"] - truth_now["hand"]
                # where the poke lands: on the shaft, at least poke_tip_gap_m from the tip
                back = rng_k.uniform(pr.poke_tip_gap_m, max(pr.poke_tip_gap_m, 0.8 * cfg.tool.length))
                on_stick = truth_now["stick_tip"] - back * axis / np.linalg.norm(axis)
                normal = np.array([-axis[1], axis[0]]) / np.linalg.norm(axis) * rng_k.choice([-1.0, 1.0])
                contact = arm_cfg.target_radius + arm_cfg.stick_radius
                path = (
                    on_stick[None, :]
                    + normal[None, :]
                    * np.linspace(
                        contact + pr.poke_start_m, contact - pr.poke_depth_m, int(round(pr.poke_s / dt))
                    )[:, None]
                )
                judge = HitJudge(mem, dt, pr.window_before_s, cfg.memory.delay_s, max_judged=1)
                hold = [arm.joint_angles()] * (len(path) + int(round((cfg.memory.delay_s + 0.5) / dt)))

                def _poke(
                    k: int, sample: dict[str, Any], frame: np.ndarray | None, path=path, judge=judge
                ) -> bool:
                    arm.set_target(path[min(k + 1, len(path) - 1)])
                    return judge(k, sample, frame)

                arm.set_target(path[0])
                log.add(
                    run_commands(arm, hold, tracker=tracker, control_dt=dt, on_step=_poke, frame_sink=sink)
                )
                for _, dec, _ in judge.decisions:
                    # rejected as a stick touch (a poke next to the palm may rightly be put on the hand)
                    decoys += 1
                    decoys_rejected += int(dec.source != "stick_tip")
                    pokes_rejected += int(dec.source != "stick_tip")
                pokes_felt += len(judge.decisions)
                ph.advance()
        metrics["decoy_pokes_felt"] = pokes_felt
        metrics["decoy_pokes_rejected"] = pokes_rejected
        series["delay_sweep"] = {"delay_s": delays, "incorporation_rate": np.array(rates)}
        metrics["incorporation_rate_by_delay"] = {f"{d:g}": r for d, r in zip(delays, rates, strict=True)}
        metrics["decoy_touches"] = decoys
        metrics["decoy_shaft_hits"] = shaft_hits
        metrics["decoy_rejection_rate"] = decoys_rejected / decoys if decoys else None
        timings["timing_control"] = time.perf_counter() - t0

        # ---------------------------------------------------------------- 3: controller learning
        t0 = time.perf_counter()
        jc_theory = kinematics.theoretical_jc(l2, cfg.tool.length)
        learner = JacobianLearner(cfg.jacobian)
        errors: list[np.ndarray] = []
        traj_hand, traj_tip = None, None
        if incorporated:
            rng_b = streams["babbling"]
            every = max(1, int(round(pr.jacobian_sample_s / dt)))
            with ctx.phase("3 controller learning", total=pr.jacobian_episodes) as ph:
                # babble in free space: contacts with the target would push the compliant palm and bias J_c
                arm.hide_target()
                for ep in range(pr.jacobian_episodes):
                    lo, hi = z.bounds["stick"]
                    rho = rng_b.uniform(lo, hi)
                    a = np.radians(rng_b.uniform(50, 130))
                    c = kinematics.inverse(
                        np.array([rho * np.cos(a), rho * np.sin(a)]), l1, l2 + cfg.tool.length
                    )
                    c = np.clip(c, limits[:, 0] + 0.1, limits[:, 1] - 0.1)
                    _move_to(arm, c, dt, log)
                    cmds = babbling.joint_babbling(
                        arm.joint_angles(),
                        limits,
                        rng_b,
                        duration_s=pr.jacobian_episode_s,
                        control_dt=dt,
                        amplitude_rad=pr.babble_amplitude_rad,
                    )
                    rec = log.add(run_commands(arm, cmds, tracker=tracker, control_dt=dt, vision_every=every))
                    at_2hz = slice(every - 1, None, every)  # the 2 Hz samples (vision exists there)
                    x, dth = jacobian_pairs(
                        rec["theta_cmd"][at_2hz], rec["vision"]["stick_tip"][at_2hz], l1, l2
                    )
                    errors.append(learner.update(x, dth))
                    if ep == 0:
                        traj_hand, traj_tip = (
                            rec["vision"]["hand"][every - 1 :: every],
                            rec["vision"]["stick_tip"][every - 1 :: every],
                        )
                    ph.advance()
            jc_learned = learner.jc
            metrics["jc_learned"] = jc_learned
            metrics["jc_relative_error"] = float(
                np.linalg.norm(jc_learned - jc_theory) / np.linalg.norm(jc_theory)
            )
        else:
            metrics["jc_learned"] = None
            metrics["jc_relative_error"] = None
        metrics["jc_theory"] = jc_theory
        series["fig13"] = {
            "error": np.concatenate(errors) if errors else np.zeros(0),
            "episode_samples": np.array([len(e) for e in errors], dtype=int),
            "hand": traj_hand if traj_hand is not None else np.zeros((0, 2)),
            "tip": traj_tip if traj_tip is not None else np.zeros((0, 2)),
        }
        timings["controller_learning"] = time.perf_counter() - t0

        # ---------------------------------------------------------------- 4: hand or stick
        t0 = time.perf_counter()

        lo_xy, hi_xy = np.array(pr.test_view_lo), np.array(pr.test_view_hi)

        def _truth(xy: np.ndarray) -> str:
            if np.any(xy < lo_xy) or np.any(xy > hi_xy):
                return "out of view"
            return reaching.reach_zone(xy, l1, l2, cfg.tool.length, limits)

        targets, truth = sample_targets(z, pr.n_test_targets, streams["targets"], truth=_truth)
        rest = np.radians(arm_cfg.initial_angles_deg)
        stick_eff = reaching.tool_effector(l1, l2, metrics["jc_learned"]) if incorporated else None
        choices: list[str] = []
        success: list[bool] = []
        fig15: dict[str, Any] = {}
        unseen = 0
        with ctx.phase("4 reaching: hand or stick", total=len(targets)) as ph:
            for target, zone in zip(targets, truth, strict=True):
                arm.hide_target()
                arm.hold_stick(True)
                _move_to(arm, rest, dt, log)
                arm.set_target(target)
                seen = _see(arm, tracker)
                cands = [(hand, seen["hand"])]
                if stick_eff is not None:
                    cands.append((stick_eff, seen["stick_tip"]))
                if not np.all(np.isfinite(seen["target"])):  # a target the camera cannot see is not reached
                    unseen += 1
                    dec = reaching.Decision(effector=None, plans={}, chosen=None)
                else:
                    dec = reaching.decide(
                        cands,
                        arm.joint_angles(),
                        seen["target"],
                        limits=limits,
                        phis_deg=pr.test_approach_deg,
                    )
                choice = {"hand": "hand", "stick_tip": "stick", None: "none"}[dec.effector]
                choices.append(choice)
                ok = choice == "none" and zone == "none"  # a reach is graded by its touch below
                if dec.chosen is not None:
                    arm.hold_stick(choice == "stick")
                    rec = log.add(
                        reaching.execute(
                            arm,
                            dec.chosen,
                            tracker,
                            control_dt=dt,
                            hold_s=0.5,
                            stop_after_touch_s=0.3,
                            frame_sink=sink,
                        )
                    )
                    geoms = set(rec["contact_geom"].tolist())
                    want = "fingertip" if choice == "hand" else "stick"
                    ok = rec["touch_index"] >= 0 and want in geoms
                success.append(bool(ok))
                if zone == "stick" and not fig15 and stick_eff is not None:
                    fig15 = {
                        "target": target,
                        "plans_xy": np.concatenate(
                            [p.predicted for p in dec.plans.get("stick_tip", [])] or [np.zeros((0, 2))]
                        ),
                        "plan_sizes": np.array(
                            [len(p.predicted) for p in dec.plans.get("stick_tip", [])], int
                        ),
                        "plan_feasible": np.array([p.feasible for p in dec.plans.get("stick_tip", [])], bool),
                        "executed_tip": rec["vision"]["stick_tip"]
                        if dec.chosen is not None
                        else np.zeros((0, 2)),
                        "executed_hand": rec["vision"]["hand"]
                        if dec.chosen is not None
                        else np.zeros((0, 2)),
                    }
                ph.advance()
        truth_a, choice_a, ok_a = np.array(truth), np.array(choices), np.array(success)
        metrics["reach_decision_accuracy"] = float(np.mean(truth_a == choice_a))
        hand_sel = (truth_a == "hand") & (choice_a == "hand")
        stick_sel = truth_a == "stick"
        metrics["hand_reach_success_rate"] = float(ok_a[hand_sel].mean()) if hand_sel.any() else None
        metrics["tool_reach_success_rate"] = (
            float(np.mean(ok_a[stick_sel] & (choice_a[stick_sel] == "stick"))) if stick_sel.any() else None
        )
        metrics["unreachable_reported_rate"] = (
            float(np.mean(choice_a[truth_a == "none"] == "none")) if (truth_a == "none").any() else None
        )
        metrics["test_targets_unseen"] = unseen
        series["fig15"] = fig15
        series["test"] = {
            "targets": targets,
            "truth": truth_a,
            "choice": choice_a,
            "success": ok_a,
        }
        timings["tool_reaching"] = time.perf_counter() - t0

        sim_time = arm.time  # the arm is never reset: its clock is the run's robot time
    finally:
        arm.close()

    err = np.concatenate(log.err) if log.err else np.zeros(0)
    metrics["vision_error_mm"] = float(1000 * err.mean()) if len(err) else None
    metrics["vision_error_p95_mm"] = float(1000 * np.percentile(err, 95)) if len(err) else None
    return RunResult(
        experiment=NAME,
        seed=seed,
        config=cfg.to_dict(),
        metrics=metrics,
        series=series,
        sim_time_s=sim_time,
        timings={"phase_wall_s": timings},
    )



SPEC = registry.register(
    registry.ExperimentSpec(
        name=NAME,
        title="Adaptive body schema for robotic tool-use",
        paper_file="000_38a265f1fcd792c2.txt",
        summary=(
            "A planar arm with a camera and two palm switches learns the timing of sight and touch "
            "with its bare hand, detects from that timing that a held stick touched the target, "
            "learns the stick's Jacobian map J_c by joint babbling, and then reaches targets with "
            "the hand or the stick as internal simulation says; touch whose timing disagrees with "
            "vision must not extend the body schema."
        ),
        config_cls=ToolUseConfig,
        run=run,
        figures="bodyschema.plots.tool_use",
        sweep_presets=(
            registry.SweepPreset(
                "delay",
                ("timing.visuotactile_delay_s=0.0,0.1,0.25,0.5,1.0",),
                "incorporation rate against the delay between seen and felt contact (s)",
            ),
            registry.SweepPreset(
                "length",
                ("tool.length=0.05,0.1,0.15,0.2,0.25",),
                "incorporation rate and J_c error against stick length (m)",
            ),
        ),
        comparisons=(
            registry.Comparison("stick_incorporated", "stick incorporated into the body schema", paper=True),
            registry.Comparison(
                "incorporation_sim_time_s",
                "robot time to incorporate the stick",
                paper="< 60",
                target=("<=", 60.0),
                unit="s",
            ),
            registry.Comparison("recall_correlation", "recalled vs seen tip distance (Pearson r)"),
            registry.Comparison(
                "jc_relative_error",
                "J_c relative error (learned vs theory)",
                paper="agrees with theory",
                target=("<=", 0.03),
            ),
            registry.Comparison("jc_learned", "J_c learned"),
            registry.Comparison("jc_theory", "J_c theory [[1,0],[k-1,k]]"),
            registry.Comparison("hand_reach_success_rate", "hand reaches that touch", target=(">=", 0.95)),
            registry.Comparison(
                "tool_reach_success_rate",
                "stick reaches to hand-unreachable targets",
                paper="succeeded (Fig. 15)",
                target=(">=", 0.95),
            ),
            registry.Comparison(
                "reach_decision_accuracy",
                "hand / stick / none decision accuracy",
                paper="judged correctly",
                target=(">=", 0.98),
            ),
            registry.Comparison(
                "decoy_rejection_rate",
                "touches with wrong timing rejected",
                paper="timing is crucial",
                target=(">=", 0.95),
            ),
            registry.Comparison("vision_error_mm", "vision error (mean)", target=("<=", 3.0), unit="mm"),
        ),
        paper={
            "stick_incorporated": True,
            "incorporation_sim_time_s": "< 60",
            "jacobian_episodes": 50,
        },
        quick={
            "protocol.hand_targets": 1,
            "protocol.jacobian_episodes": 8,
            "jacobian.eta": 0.1,
            "protocol.n_test_targets": 8,
            "protocol.delay_sweep_s": [0.0, 1.0],
            "protocol.hits_per_delay": 2,
            "protocol.delay_swing_max_s": 30.0,
            "protocol.swing_max_s": 60.0,
        },
    )
)
