"""The tool-use experiment's configuration: the protocol's own settings, nesting each component's config.

Every component owns its parameters, with one default, next to its code; this module nests them:

============  ============================================================  ===========================
key           what                                                          defined in
============  ============================================================  ===========================
``tool``      the tool: shape (straight, bent, rake), length, bend          study_config
``study``     the other tool shapes studied in the same run                 study_config
``timing``    control period, injected visuo-tactile delay                  here
``protocol``  section 5's protocol: directions, targets, counts, times      here
``arm``       the robot and its scene                                       embodiments.planar_arm_mjcf
``memory``    GNN + NNN (Table 1: ``memory.nnn.*``), rationalization        models.visuotactile_memory
``jacobian``  the J_c perceptron and its 500 ms sampling period             models.jacobian_learner
``posture_jacobian``  J_c(theta) for a tool off the forearm's axis (RBF net)  models.posture_jacobian
``reach``     the Bezier reach planner and its internal simulation          behaviour.reaching
``swing``     swinging the stick                                            behaviour.babbling
``babbling``  one joint-babbling episode (25 s)                             behaviour.babbling
``poke``      the experimenter's decoy pushes                               behaviour.poking
``camera``    lens distortion, sensor noise, lens calibration, exposure      sensors.lens
``tracking``  the markers' Kalman tracks through missed frames              perception.tracking
============  ============================================================  ===========================
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from bodyschema.behaviour.babbling import BabblingConfig, SwingConfig
from bodyschema.behaviour.poking import PokeConfig
from bodyschema.behaviour.reaching import ReachConfig
from bodyschema.config import Config, param
from bodyschema.embodiments.planar_arm import PlanarArmConfig
from bodyschema.experiments.tool_use.study_config import StudyConfig, ToolConfig
from bodyschema.models.jacobian_learner import JacobianLearnerConfig
from bodyschema.models.posture_jacobian import PostureJacobianConfig
from bodyschema.models.visuotactile_memory import MemoryConfig
from bodyschema.perception.tracking import TrackingConfig
from bodyschema.sensors.lens import CameraConfig

__all__ = [
    "NAME",
    "CAMERA_SETTINGS",
    "HAND_SETTINGS",
    "SWING_SETTINGS",
    "ToolConfig",
    "TimingConfig",
    "ProtocolConfig",
    "ToolUseConfig",
]

NAME = "tool-use"
"""The experiment's registered name."""

Deg = Annotated[float, Field(ge=-360.0, le=360.0)]
"""A direction or angle, deg: within one turn either way."""
TableM = Annotated[float, Field(ge=0.02, le=1.0)]
"""A distance from the shoulder on the table, m: beyond the base, within the camera's view."""
TableM2 = Annotated[float, Field(ge=-2.0, le=2.0)]
"""A table coordinate, m: the camera sees at most a few metres."""
DelayS = Annotated[float, Field(ge=0.0, le=5.0)]
"""An injected delay of touch behind vision, s (``timing.visuotactile_delay_s``'s range)."""


def _ordered(pair: tuple[float, float], key: str, strict: bool = False) -> None:
    """Refuse a [lo, hi] pair whose lo exceeds hi (or equals it, ``strict``), naming ``key``."""
    if pair[0] > pair[1] or (strict and pair[0] == pair[1]):
        raise ValueError(f"{key}: the first value must be below the second, got {list(pair)}")


HAND_SETTINGS = (
    "protocol.approach_deg",
    "protocol.hand_target_rho",
    "protocol.hand_target_deg",
    "protocol.reach_start_m",
    "arm.kp",
    "arm.kv",
    "arm.max_torque",
    "arm.wrist_stiffness",
    "arm.switch_threshold_n",
    "arm.friction",
)
"""Settings that decide whether a bare-hand reach touches the target and closes a switch."""
CAMERA_SETTINGS = (
    "arm.cam_width",
    "arm.cam_height",
    "arm.cam_height_m",
    "arm.cam_center",
    "arm.cam_view_width_m",
)
"""Settings that decide whether the calibration grid lies in the camera's view."""
SWING_SETTINGS = (
    "protocol.swing_target_rho",
    "protocol.swing_target_deg",
    "protocol.swing_offset_rad",
    "tool.length",
)
"""Settings that decide where the swing target lies and whether the stick can reach it."""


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
    """The paper's section-5 protocol: where targets go, in which directions, how often, how long."""

    approach_deg: tuple[Deg, ...] = param(
        (60.0, 90.0, 240.0, 270.0),
        unit="deg",
        symbol="phi[t_c]",
        paper=[60, 90, 240, 270],
        doc="approach directions of the bare-hand reaches"
        "; at most 12 directions (each adds a memory episode per target)",
        max_length=12,
    )
    hand_targets: int = param(
        2,
        doc="target positions reached with the bare hand, each from every approach direction (paper Fig. 11 "
        "shows one target, four directions). 2 (was 1, issue 12): with the GNN's direction check the "
        "eight episodes incorporate the stick on quick seeds 0-3; the NNN's recalled d is an average of "
        "the episodes (its p cue cannot tell them apart, see models.nonmonotone_network), so the recall "
        "correlation drops from ~0.9 to ~0.66-0.81"
        "; at most 8 (each is len(approach_deg) reaches and episodes)",
        ge=1,
        le=8,
    )
    hand_target_rho: tuple[TableM, TableM] = param(
        (0.125, 0.135),
        unit="m",
        doc="range of the bare-hand targets' distance from the shoulder; each within [0.02, 1] m, lo <= hi",
    )
    hand_target_deg: tuple[Deg, Deg] = param(
        (110.0, 118.0),
        unit="deg",
        doc="range of the bare-hand targets' direction from the shoulder: with the default arm all four "
        "approach directions are executable there without the forearm touching the target"
        "; each within [-360, 360] deg, lo <= hi",
    )
    reach_start_m: float = param(
        0.05,
        unit="m",
        doc="distance from the target where a bare-hand reach starts; at most 0.2 m, the bare arm's length",
        gt=0,
        le=0.2,
    )
    reach_offset_deg: float = param(
        -25.0,
        unit="deg",
        doc="turn of a reach's start point about the target (a curved Bezier path)"
        "; a turn about the target: +-180 deg covers every start",
        ge=-180,
        le=180,
    )
    reach_speed: float = param(
        0.03,
        unit="m/s",
        doc="mean hand speed along a bare-hand learning reach (paper silent; slow, so the 1.5 s before "
        "contact that the memory learns is an approach)"
        "; 0.005-0.8 m/s: slower reaches last minutes, faster ones outrun the servos (4 rad/s x 0.2 m)",
        ge=0.005,
        le=0.8,
    )
    still_s: float = param(
        1.0,
        unit="s",
        doc="time the hand rests, seen, before each reach; at most 30 s of robot time per reach",
        ge=0,
        le=30,
    )
    hold_s: float = param(
        2.0,
        unit="s",
        doc="time the effector keeps pressing after its path ends (> the 1.5 s visual delay)"
        "; at most 30 s of robot time per reach",
        gt=0,
        le=30,
    )
    move_s: float = param(
        1.0,
        unit="s",
        doc="duration of the minimum-jerk joint move that places the arm before a trial"
        "; 0.05-30 s: one control period at least, 30 s of robot time at most",
        ge=0.05,
        le=30,
    )
    swing_max_s: float = param(
        120.0,
        unit="s",
        doc="longest stick swinging before giving up on incorporation (robot time)"
        "; 1 s to an hour of robot time",
        ge=1,
        le=3600,
    )
    swing_target_rho: float | None = param(
        None,
        unit="m",
        doc="distance of the swing target from the shoulder; None: the middle of the zone only the stick "
        "reaches (0.26 m with the default arm and stick)"
        "; 0.02-1 m: the table the camera sees",
        ge=0.02,
        le=1.0,
    )
    swing_target_deg: float = param(
        90.0,
        unit="deg",
        doc="direction of the swing target from the shoulder (straight ahead)"
        "; a direction, within one turn either way",
        ge=-360,
        le=360,
    )
    swing_offset_rad: float = param(
        0.32,
        unit="rad",
        doc="shoulder offset of the swing centre from the posture that puts the tip on the target (turned "
        "back): swings that reach the target do so near their end, decelerating as a reach arrives"
        "; within half a turn either way",
        ge=-3.2,
        le=3.2,
    )
    jacobian_episodes: int = param(
        50,
        paper=50,
        doc="joint-babbling episodes (Fig. 13); at most 1000 (25 s each: 7 h of robot time, ~20 min wall)",
        ge=1,
        le=1000,
    )
    babble_centre_deg: tuple[Deg, Deg] = param(
        (50.0, 130.0),
        unit="deg",
        doc="range of directions from the shoulder of the stick tip at each babbling episode's centre "
        "(its distance is drawn within the stick's zone)"
        "; each within [-360, 360] deg, lo <= hi",
    )
    babble_limit_margin_rad: float = param(
        0.1,
        unit="rad",
        doc="a babbling centre posture keeps this far from the joint limits"
        "; at most 1 rad, leaving the elbow's 150 deg some travel",
        ge=0,
        le=1.0,
    )
    test_approach_deg: tuple[Deg, ...] = param(
        (0.0, 45.0, 60.0, 90.0, 135.0, 180.0, 225.0, 240.0, 270.0, 315.0),
        unit="deg",
        doc="approach directions the robot simulates when deciding hand or stick (the paper's four plus "
        "every 45 deg: near the edge of the stick's reach none of the four is executable, paper silent)"
        "; at most 72 directions (every 5 deg), each within +-360 deg",
        max_length=72,
    )
    test_targets: Literal["uniform", "zones"] = param(
        "uniform",
        doc="how the experimenter places the test targets: 'uniform' over the table the camera sees "
        "(test_view_lo/hi), near the zone boundaries too, off the arm's rest posture; 'zones': cycling "
        "hand, stick, stick, none with 2 cm margins from every boundary (the protocol before issue 12, "
        "which never asked the hard decisions)",
    )
    n_test_targets: int = param(
        48,
        doc="test targets for hand-or-stick reaching (Fig. 15). 48 (was 24 with the zone-cycling targets): "
        "drawn uniformly, about one in five lies within 1 cm of a zone boundary, and the accuracy by "
        "margin needs a few there in every run; at most 2000 (~5 s of robot time each)",
        ge=1,
        le=2000,
    )
    test_reach_speed: float = param(
        0.08,
        unit="m/s",
        doc="mean effector speed of the hand-or-stick test reaches (paper silent)"
        "; 0.01-0.8 m/s: slower reaches last minutes, faster ones outrun the servos",
        ge=0.01,
        le=0.8,
    )
    test_hold_s: float = param(
        0.5,
        unit="s",
        doc="time a test reach keeps pressing after its path ends; at most 30 s of robot time per reach",
        ge=0,
        le=30,
    )
    test_stop_after_touch_s: float = param(
        0.3,
        unit="s",
        doc="a test reach stops this long after its first touch; at most 30 s of robot time per reach",
        ge=0,
        le=30,
    )
    test_view_lo: tuple[TableM2, TableM2] = param(
        (-0.28, 0.0),
        unit="m",
        doc="lower corner of the table area test targets are drawn in (calibrated view)"
        "; each within +-2 m, below test_view_hi",
    )
    test_view_hi: tuple[TableM2, TableM2] = param(
        (0.28, 0.33),
        unit="m",
        doc="upper corner of the table area test targets are drawn in (calibrated view)"
        "; each within +-2 m, above test_view_lo",
    )
    delay_sweep_s: tuple[DelayS, ...] = param(
        (0.0, 0.25, 0.5, 1.0, 1.5, 2.0),
        unit="s",
        doc="injected delays of the timing control"
        "; at most 20 delays, each 0-5 s (timing.visuotactile_delay_s's range)",
        max_length=20,
    )
    hits_per_delay: int = param(
        4,
        doc="hits rationalized at each injected delay; at most 100 (each a swing of up to delay_swing_max_s)",
        ge=1,
        le=100,
    )
    delay_swing_max_s: float = param(
        60.0,
        unit="s",
        doc="longest swing at each injected delay; 1 s to an hour of robot time per delay",
        ge=1,
        le=3600,
    )
    decoy_min_delay_s: float = param(
        0.5,
        unit="s",
        doc="hits delayed this much or more count as decoys (must be rejected)"
        "; within timing.visuotactile_delay_s's range",
        ge=0,
        le=5,
    )
    poke_decoys: int = param(
        4,
        doc="decoy touches made by pushing the target into the stick's shaft while the arm is still"
        "; at most 100 pokes (~3.5 s of robot time each)",
        ge=0,
        le=100,
    )
    crossed_hits: int = param(
        2,
        doc="hits judged in a swing with the palm's switch wires crossed (right timing, wrong side: only "
        "the GNN's recalled direction can reject them; 0: no such control); at most 100",
        ge=0,
        le=100,
    )
    window_before_s: float = param(
        3.0,
        unit="s",
        doc="history before a touch onset handed to rationalization"
        "; at most 30 s of history per judged touch; must cover memory.delay_s",
        gt=0,
        le=30,
    )
    tip_contact_tol_m: float = param(
        0.01,
        unit="m",
        doc="a stick contact (MuJoCo's contact point) no more than this behind the stick's end, along the "
        "stick, is a tip hit: the tip is the last centimetre (issue 12; grading only). Settled from 0.02, "
        "which was applied as 5 cm from the target's centre and let shaft contacts pass as tip hits"
        "; at most tool.length's largest value",
        gt=0,
        le=0.4,
    )

    @model_validator(mode="after")
    def _ranges_ordered(self) -> ProtocolConfig:
        _ordered(self.hand_target_rho, "protocol.hand_target_rho")
        _ordered(self.hand_target_deg, "protocol.hand_target_deg")
        _ordered(self.babble_centre_deg, "protocol.babble_centre_deg")
        for axis in (0, 1):
            pair = (self.test_view_lo[axis], self.test_view_hi[axis])
            _ordered(pair, f"protocol.test_view_lo / protocol.test_view_hi (axis {axis})", strict=True)
        return self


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
    memory: MemoryConfig = Field(default_factory=MemoryConfig)
    jacobian: JacobianLearnerConfig = Field(default_factory=JacobianLearnerConfig)
    posture_jacobian: PostureJacobianConfig = Field(default_factory=PostureJacobianConfig)
    study: StudyConfig = Field(default_factory=StudyConfig)
    reach: ReachConfig = Field(default_factory=ReachConfig)
    swing: SwingConfig = Field(default_factory=SwingConfig)
    babbling: BabblingConfig = Field(default_factory=BabblingConfig)
    poke: PokeConfig = Field(default_factory=PokeConfig)
    camera: CameraConfig = Field(default_factory=CameraConfig)
    tracking: TrackingConfig = Field(default_factory=TrackingConfig)

    @model_validator(mode="after")
    def _one_stick_length(self) -> ToolUseConfig:
        default = PlanarArmConfig.model_fields["stick_length"].default
        if self.arm.stick_length not in (default, self.tool.length):
            raise ValueError("set the stick length with tool.length, not arm.stick_length")
        return self

    @model_validator(mode="after")
    def _windows_fit(self) -> ToolUseConfig:
        pr, delay = self.protocol, self.memory.delay_s
        if pr.window_before_s <= delay:
            raise ValueError(
                f"protocol.window_before_s={pr.window_before_s:g} must exceed memory.delay_s={delay:g}: "
                "the recall window reaches that far back before a touch"
            )
        if pr.hold_s <= delay:
            raise ValueError(
                f"protocol.hold_s={pr.hold_s:g} must exceed memory.delay_s={delay:g}: the delayed vision "
                "of the contact must arrive while the hand still presses"
            )
        if self.jacobian.period_s < self.timing.control_period_s or (
            self.jacobian.period_s > self.babbling.duration_s
        ):
            raise ValueError(
                f"jacobian.period_s={self.jacobian.period_s:g} must lie between timing.control_period_s="
                f"{self.timing.control_period_s:g} and babbling.duration_s={self.babbling.duration_s:g}"
            )
        if self.camera.exposure_s > self.timing.control_period_s:
            raise ValueError(
                f"camera.exposure_s={self.camera.exposure_s:g} must not exceed the frame interval "
                f"timing.control_period_s={self.timing.control_period_s:g}"
            )
        if self.protocol.tip_contact_tol_m > self.tool.length:
            raise ValueError("protocol.tip_contact_tol_m must not exceed tool.length")
        return self
