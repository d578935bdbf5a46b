"""Configuration of the cutaneo-motor experiment: the components' own configs, nested, and the protocol's.

Sections and who owns them (each parameter has its one default where its component is defined):

=============  ==========================================================  ============================
section        owner                                                       what
=============  ==========================================================  ============================
``finger``     :class:`~bodyschema.embodiments.fingertip.FingertipConfig`   wrist servos, F/T limit, pad
``sensor``     :class:`~bodyschema.sensors.tactile_array.TactileArrayConfig` the ARTS array (+ ``calibrate``)
``ft``         :class:`~bodyschema.sensors.ft_sensor.ForceTorqueConfig`     the wrist F/T sensor's faults
``pose``       :class:`~bodyschema.embodiments.touch_rig.PoseErrorConfig`   the arm's repeatability
``movement``   :class:`~bodyschema.behaviour.circular_reaction.CircularReactionConfig`  micro-movements
``maps``       :class:`~bodyschema.models.feature_maps.CoordinationConfig`  eqs. (3)-(6)
``classifier`` :class:`~bodyschema.models.curvature_classifier.CurvatureClassifierConfig`  256-8-5-10
``servo``      :class:`~bodyschema.behaviour.tactile_servo.TactileServoConfig` (+ the trials)  Fig. 14
``estimation`` :class:`~bodyschema.behaviour.tactile_rotation.RotationConfig` (+ the radii)  Fig. 15
``contact``, ``training``, ``curvature``, ``damage``, ``adaptation``, ``robustness``: the protocol's
=============  ==========================================================  ============================

Where a section extends a component's config with the protocol's fields (``sensor``, ``servo``,
``estimation``), it subclasses it, so the component's fields and defaults are not copied.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from bodyschema.behaviour.circular_reaction import CircularReactionConfig
from bodyschema.behaviour.tactile_rotation import RotationConfig
from bodyschema.behaviour.tactile_servo import TactileServoConfig
from bodyschema.config import Config, param
from bodyschema.embodiments.fingertip import FingertipConfig
from bodyschema.embodiments.touch_rig import PoseErrorConfig
from bodyschema.models.curvature_classifier import CurvatureClassifierConfig
from bodyschema.models.feature_maps import CoordinationConfig
from bodyschema.sensors.ft_sensor import ForceTorqueConfig
from bodyschema.sensors.tactile_array import TactileArrayConfig

__all__ = [
    "CutaneoMotorConfig",
    "SensorConfig",
    "ContactConfig",
    "TrainingConfig",
    "CurvatureConfig",
    "ServoConfig",
    "EstimationConfig",
    "DamageConfig",
    "AdaptationConfig",
    "RobustnessConfig",
    "CALIBRATION_FORCES_N",
    "CALIBRATION_RADII",
]

# Step 0 presses the reference cones at these forces (N), on this many radii spread over the classes.
CALIBRATION_FORCES_N: tuple[float, ...] = (3.0, 8.0, 13.0, 18.0)
CALIBRATION_RADII = 5


class SensorConfig(TactileArrayConfig):
    """The ARTS array (paper Fig. 8) and whether step 0 calibrates it."""

    calibrate: bool = param(True, doc="fit the foundation modulus to the force/torque sensor first")


class ContactConfig(Config):
    """The standard pressing force."""

    force_n: float = param(
        13.0,
        unit="N",
        ge=0.5,
        le=20,
        symbol="F",
        paper=13.0,
        doc="pressure of the standard conditions; 0.5-20 N, inside the array's 0.1-20 N range and at "
        "most the F/T safety limit (finger.force_limit_n)",
    )


class TrainingConfig(Config):
    """Circular reaction: how long, and how it is measured."""

    iterations: int = param(
        4000,
        ge=1,
        le=100000,
        paper=4000,
        doc="learning movements (at most 100 000: 25x the paper's, about 2 robot hours and 15 minutes "
        "on this machine)",
    )
    eval_every: int = param(
        100,
        ge=1,
        le=100000,
        doc="movements between learning-curve points (at most 100 000; the end of the run is always one)",
    )
    n_test: int = param(
        300, ge=10, le=10000, doc="fixed test movements of the learning curve (Fig. 11); at most 10 000"
    )
    n_eval: int = param(1000, ge=10, le=100000, doc="fresh movements of Table I (at most 100 000)")


class CurvatureConfig(Config):
    """Curvature classification: the paper's classes and the patterns of the standard conditions."""

    n_classes: int = param(
        10, ge=2, le=50, paper=10, doc="classes over the radius range (at most 50: 0.4 mm per class)"
    )
    r_min_mm: float = param(
        10.0,
        unit="mm",
        ge=10.0,
        le=30.5,
        paper=10.0,
        doc="smallest radius; 10-30.5 mm: the scene's cones hold radii 9.9-30.6 mm 8 mm from their ends",
    )
    r_max_mm: float = param(
        30.0,
        unit="mm",
        ge=10.0,
        le=30.5,
        paper=30.0,
        doc="largest radius; 10-30.5 mm: the scene's cones hold radii 9.9-30.6 mm; at least 2.5 mm "
        "above r_min_mm (the reference cones of step 0 keep 1 mm inside the range)",
    )
    train_per_class: int = param(
        60, ge=2, le=1000, doc="training patterns per class (random heights); at most 1000"
    )
    frames_per_pattern: int = param(
        8,
        ge=1,
        le=200,
        doc="frames averaged into one pattern of a still press (noise / sqrt(frames)); the paper "
        "gives only its spatial pre-filter; at most 200 (4 s of a 50 Hz scan)",
    )
    test_per_class: int = param(
        30, ge=1, le=1000, doc="held-out patterns per class (other random heights); at most 1000"
    )

    @model_validator(mode="after")
    def _check_range(self) -> CurvatureConfig:
        if self.r_max_mm - self.r_min_mm < 2.5:
            raise ValueError(
                f"r_min_mm={self.r_min_mm} and r_max_mm={self.r_max_mm}: the range must span at least 2.5 mm"
            )
        return self


class ServoConfig(TactileServoConfig):
    """Tactile servoing (Fig. 14): the servo's parameters and its trials from random poses."""

    trials: int = param(100, ge=1, le=10000, doc="servo trials from random poses (at most 10 000)")
    link_trials: int = param(
        100, ge=1, le=10000, doc="linking trials (two poses, same curvature); at most 10 000"
    )
    start_angle_deg: float = param(
        4.0,
        unit="deg",
        ge=0,
        le=10.0,
        doc="random theta/alpha offset of a start (at most 10 deg, like movement.start_angle_deg)",
    )
    start_force_min_n: float = param(
        7.0, unit="N", gt=0, le=20, doc="smallest force of a start (at most start_force_max_n)"
    )
    start_force_max_n: float = param(
        18.0, unit="N", gt=0, le=20, doc="largest force of a start (at most the 20 N F/T limit)"
    )

    @model_validator(mode="after")
    def _check_forces(self) -> ServoConfig:
        if self.start_force_min_n > self.start_force_max_n:
            raise ValueError(
                f"start_force_min_n={self.start_force_min_n} exceeds "
                f"start_force_max_n={self.start_force_max_n}"
            )
        return self


class EstimationConfig(RotationConfig):
    """Active curvature estimation (Fig. 15): the rotation and the cones it is measured on."""

    n_calibration: int = param(
        6, ge=2, le=100, doc="known cone radii fitting rotation-per-shift to curvature (at most 100)"
    )
    high_force_n: float = param(
        18.0, unit="N", gt=0, le=20, doc="start force of the second series (Fig. 15's force-stopped case)"
    )
    n_test: int = param(20, ge=1, le=1000, doc="radii estimated (at most 1000)")


class DamageConfig(Config):
    """What the damage of step 5 does to the array (step 7 meets each part alone, see ``damage.py``)."""

    dead_fraction: float = param(0.15, ge=0, lt=1, doc="sites dead after the damage")
    remount_deg: float = param(
        180.0,
        unit="deg",
        ge=-360.0,
        le=360.0,
        doc="array remounted rotated about the pad normal in step 5 (one turn either way covers every "
        "mounting); step 7 meets 180 and 90 degrees alone",
    )
    gain_drift: float = param(
        -0.2,
        gt=-1,
        le=10.0,
        doc="common gain drift of all sites (aging); above -100 % and at most +1000 % (the readings "
        "saturate long before)",
    )


class AdaptationConfig(Config):
    """Renewed circular reaction after the damage: how long, and when it counts as re-adapted."""

    iterations: int = param(
        3000, ge=1, le=100000, doc="learning movements after the damage (at most 100 000, like training)"
    )
    recovery_fraction: float = param(
        0.95, gt=0, le=1, doc="recovered when every DoF's correct rate reaches this fraction of before"
    )
    plasticity_gain: float = param(
        4.0,
        ge=1,
        le=100,
        doc="largest factor by which a rewiring map's running error raises its learning rate after "
        "a damage (models.rewiring; ours, the paper is silent on how fast it re-adapts): the "
        "learning rate follows the robot's own surprise, the ratio of its running squared error to "
        "the intact maps' at the end of development, capped here; 1 is eq. (6) at the paper's "
        "fixed 0.05. Dev seeds 0-4, 180-degree remount: 500-900 movements at 4 (2100 and 2700 at 1 "
        "on seeds 3 and 4), 90-degree remount 300-400",
    )
    per_damage: bool = param(
        True,
        doc="step 7: each damage alone (dead sites, 180 and 90 degree remounts, gain drift) re-adapted "
        "by motor maps that can rewire (readaptation_movements); off: step 5's combined damage only "
        "(about 40 % less robot time)",
    )


NoiseLevel = Annotated[float, Field(ge=0, lt=0.5)]
DeadLevel = Annotated[float, Field(ge=0, lt=1)]


class RobustnessConfig(Config):
    """Degraded sensors (no relearning): how far Table I and classification hold up."""

    noise_levels: list[NoiseLevel] = param(
        [0.005, 0.01, 0.02, 0.04, 0.08],
        unit="full scale",
        max_length=20,
        doc="noise_std values (each in [0, 0.5) like sensor.noise_std; at most 20 levels)",
    )
    dead_levels: list[DeadLevel] = param(
        [0.0, 0.1, 0.2, 0.3, 0.5],
        max_length=20,
        doc="dead-site fractions (each in [0, 1); at most 20 levels)",
    )
    n_movements: int = param(
        300, ge=10, le=10000, doc="recorded movements re-sensed per condition (at most 10 000)"
    )


class CutaneoMotorConfig(Config):
    """Paper 001: Rucci & Dario, development of cutaneo-motor coordination."""

    finger: FingertipConfig = Field(default_factory=FingertipConfig)
    sensor: SensorConfig = Field(default_factory=SensorConfig)
    ft: ForceTorqueConfig = Field(default_factory=ForceTorqueConfig)
    pose: PoseErrorConfig = Field(default_factory=PoseErrorConfig)
    contact: ContactConfig = Field(default_factory=ContactConfig)
    movement: CircularReactionConfig = Field(default_factory=CircularReactionConfig)
    maps: CoordinationConfig = Field(default_factory=CoordinationConfig)
    training: TrainingConfig = Field(default_factory=TrainingConfig)
    curvature: CurvatureConfig = Field(default_factory=CurvatureConfig)
    classifier: CurvatureClassifierConfig = Field(default_factory=CurvatureClassifierConfig)
    servo: ServoConfig = Field(default_factory=ServoConfig)
    estimation: EstimationConfig = Field(default_factory=EstimationConfig)
    damage: DamageConfig = Field(default_factory=DamageConfig)
    adaptation: AdaptationConfig = Field(default_factory=AdaptationConfig)
    robustness: RobustnessConfig = Field(default_factory=RobustnessConfig)

    @model_validator(mode="after")
    def _check_forces(self) -> CutaneoMotorConfig:
        limit = self.finger.force_limit_n
        for key, force in (
            ("contact.force_n", self.contact.force_n),
            ("movement.start_force_max_n", self.movement.start_force_max_n),
            ("servo.start_force_max_n", self.servo.start_force_max_n),
            ("estimation.high_force_n", self.estimation.high_force_n),
        ):
            if force >= limit:
                raise ValueError(f"{key}={force} must lie below finger.force_limit_n={limit} (safety stop)")
        return self

    @property
    def radius_range(self) -> tuple[float, float]:
        """The classes' radius range, m."""
        return self.curvature.r_min_mm * 1e-3, self.curvature.r_max_mm * 1e-3
