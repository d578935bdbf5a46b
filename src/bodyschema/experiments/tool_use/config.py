"""The tool-use experiment's configuration: the protocol's own settings, nesting each component's config.

Every component owns its parameters, with one default, next to its code; this module nests them:

============  ============================================================  ===========================
key           what                                                          defined in
============  ============================================================  ===========================
``tool``      the stick (its length)                                        here
``timing``    control period, injected visuo-tactile delay                  here
``protocol``  section 5's protocol: directions, targets, counts, times      here
``arm``       the robot and its scene                                       embodiments.planar_arm_mjcf
``memory``    GNN + NNN (Table 1: ``memory.nnn.*``), rationalization        models.visuotactile_memory
``jacobian``  the J_c perceptron and its 500 ms sampling period             models.jacobian_learner
``reach``     the Bezier reach planner and its internal simulation          behaviour.reaching
``swing``     swinging the stick                                            behaviour.babbling
``babbling``  one joint-babbling episode (25 s)                             behaviour.babbling
``poke``      the experimenter's decoy pushes                               behaviour.poking
============  ============================================================  ===========================
"""

from __future__ import annotations

from pydantic import Field, model_validator

from bodyschema.behaviour.babbling import BabblingConfig, SwingConfig
from bodyschema.behaviour.poking import PokeConfig
from bodyschema.behaviour.reaching import ReachConfig
from bodyschema.config import Config, param
from bodyschema.embodiments.planar_arm import PlanarArmConfig
from bodyschema.models.jacobian_learner import JacobianLearnerConfig
from bodyschema.models.visuotactile_memory import MemoryConfig

__all__ = ["NAME", "ToolConfig", "TimingConfig", "ProtocolConfig", "ToolUseConfig"]

NAME = "tool-use"
"""The experiment's registered name."""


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
    """The paper's section-5 protocol: where targets go, in which directions, how often, how long."""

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
        0.03,
        unit="m/s",
        doc="mean hand speed along a bare-hand learning reach (paper silent; slow, so the 1.5 s before "
        "contact that the memory learns is an approach)",
        gt=0,
    )
    still_s: float = param(1.0, unit="s", doc="time the hand rests, seen, before each reach", ge=0)
    hold_s: float = param(
        2.0,
        unit="s",
        doc="time the effector keeps pressing after its path ends (> the 1.5 s visual delay)",
        gt=0,
    )
    move_s: float = param(
        1.0, unit="s", doc="duration of the minimum-jerk joint move that places the arm before a trial", gt=0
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
    swing_target_deg: float = param(
        90.0, unit="deg", doc="direction of the swing target from the shoulder (straight ahead)"
    )
    swing_offset_rad: float = param(
        0.32,
        unit="rad",
        doc="shoulder offset of the swing centre from the posture that puts the tip on the target (turned "
        "back): swings that reach the target do so near their end, decelerating as a reach arrives",
    )
    jacobian_episodes: int = param(50, paper=50, doc="joint-babbling episodes (Fig. 13)", ge=1)
    babble_centre_deg: tuple[float, float] = param(
        (50.0, 130.0),
        unit="deg",
        doc="range of directions from the shoulder of the stick tip at each babbling episode's centre "
        "(its distance is drawn within the stick's zone)",
    )
    babble_limit_margin_rad: float = param(
        0.1, unit="rad", doc="a babbling centre posture keeps this far from the joint limits", ge=0
    )
    test_approach_deg: tuple[float, ...] = param(
        (0.0, 45.0, 60.0, 90.0, 135.0, 180.0, 225.0, 240.0, 270.0, 315.0),
        unit="deg",
        doc="approach directions the robot simulates when deciding hand or stick (the paper's four plus "
        "every 45 deg: near the edge of the stick's reach none of the four is executable, paper silent)",
    )
    n_test_targets: int = param(24, doc="test targets for hand-or-stick reaching (Fig. 15)", ge=1)
    test_reach_speed: float = param(
        0.08, unit="m/s", doc="mean effector speed of the hand-or-stick test reaches (paper silent)", gt=0
    )
    test_hold_s: float = param(
        0.5, unit="s", doc="time a test reach keeps pressing after its path ends", ge=0
    )
    test_stop_after_touch_s: float = param(
        0.3, unit="s", doc="a test reach stops this long after its first touch", ge=0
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
    window_before_s: float = param(
        3.0, unit="s", doc="history before a touch onset handed to rationalization", gt=0
    )
    tip_contact_tol_m: float = param(
        0.02, unit="m", doc="a stick contact within this of the tip counts as a tip hit (grading only)", gt=0
    )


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
    reach: ReachConfig = Field(default_factory=ReachConfig)
    swing: SwingConfig = Field(default_factory=SwingConfig)
    babbling: BabblingConfig = Field(default_factory=BabblingConfig)
    poke: PokeConfig = Field(default_factory=PokeConfig)

    @model_validator(mode="after")
    def _one_stick_length(self) -> ToolUseConfig:
        default = PlanarArmConfig.model_fields["stick_length"].default
        if self.arm.stick_length not in (default, self.tool.length):
            raise ValueError("set the stick length with tool.length, not arm.stick_length")
        return self
