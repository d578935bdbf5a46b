"""The cutaneo-motor experiment (paper 001): a fingertip learns its micro-movements and feels curvature.

Rucci & Dario, "Development of cutaneo-motor coordination in an autonomous robotic system"
(``shared/papers/001_9fad7e8e9760fefa.txt``).  A fingertip with a 16x16 space-variant tactile
array on a servoed wrist learns by circular reaction which micro-movement (z, theta, alpha) changed
its touch, then classifies cone curvature, servoes to prototype patterns, estimates curvature
actively and re-adapts after damage.

Package: ``config.py`` (the components' configs, nested), ``protocol.py`` (one function per step),
``grading.py`` (every use of ground truth; it only grades), ``metrics.py`` (metrics and series),
``budget.py`` (robot time and memory estimated from the settings before a run starts).

Paper step -> function (protocol.py) -> paper section, and the library parts each step assembles::

    step                                       function                     section
    0  calibrate the array against the F/T     calibrate_array              ours, on the rig of
       sensor (body: build_setup, the F/T                                     s.5 (Figs. 7-9)
       sensor's faults sensors.ft_sensor, the arm's repeatability embodiments.touch_rig;
       fit: sensors.tactile_array.fit_modulus; the array's own force estimate, calibrated on one
       cone: perception.tactile_force.ArrayForceEstimator)
    1  circular reaction: random micro-        learn_by_circular_reaction   s.3 (Fig. 4), s.4
       movements teach the motor maps;                                      (Figs. 5-6), s.5
       learning curve; Table I; errors against the change                   (Figs. 11-13, Table I)
       (behaviour.circular_reaction)
    2  curvature classification at the         classify_curvature,          s.5
       standard conditions                     standard_patterns
       (network: models.curvature_classifier)
    3  tactile servoing towards prototypes     servo_to_prototypes          s.5, Fig. 14
       (models.curvature_classifier.class_prototypes; behaviour.tactile_servo.servo_to_prototype
       and its force-restoring rounds, restore_force_and_centre)
       linking two poses of one curvature      link_poses                   s.5
       (and onto a decoy surface >= 3 classes away: the false-match rate, ours; the stop rule
       servo.link_threshold on a still press after a refinement at servo.refine_tau)
    4  active curvature estimation: rotate     estimate_curvature           s.5, Fig. 15
       until a shift; 1/R from rotation per shift
       (behaviour.tactile_rotation.rotate_until_shift; models.active_curvature.InverseRadiusFit)
    6  robustness: Table I and classification  resense_degraded             ours (no section)
       through noisier / partly dead arrays (runs before step 5, on the intact sensor)
    5  damage (dead sites, remounted array,    damage_and_readapt           s.3 ("adapt to
       gain drift); circular reaction again                                 changed conditions")
    7  each damage alone (adaptation.          damage.readapt_each_damage   ours
       per_damage), re-adapted by maps that can rewire (models.rewiring), tested on Table I's fields

    all steps in order, the rig closed in ``finally``: protocol.execute; then metrics.result,
    which grades through grading.py

Equations -> where they are implemented::

    eq. (1) centroid x^c, y^c and intensity p of a pattern  perception.tactile_features.pattern_features
            (printed p_{t+1} sums T_t; it must sum T_{t+1})  (ArrayFeatures: the array's layout, floor)
    eq. (2) feature change (x^c, y^c, log p_{t+1}/p_t)       perception.tactile_features.feature_change
    eq. (3) Gaussian units of the feature maps               models.feature_maps.GaussianFeatureMap.activation
    eq. (4) unit centres x_k = k (x_sup - x_inf)/N + x_inf   models.feature_maps.GaussianFeatureMap (centres)
            (the printed formula drops the index k)
    eq. (5) output units and the threshold tau               models.feature_maps.MotorMap.output / direction
    eq. (6) error-correction learning with S(delta q)        models.feature_maps.MotorMap.learn,
                                                             CutaneoMotorCoordination.learn
    Table I tally (correct / uncertain / wrong)              models.feature_maps.direction_scores
    Table I over resolvable changes (noise-free size at      models.feature_maps.direction_scores_where;
            least 2 noise floors); the smallest fifth's       uncertain_over_wrong; the sizes from
            uncertain / wrong (Fig. 13)                      grading.noise_free_changes, noise_floor
    Fig. 15 rotation per shift against 1/R                   models.active_curvature
    elastic-foundation pressure of the array (Fig. 8)        sensors.tactile_array.TactileArray
    the strip grid's crosstalk, the polymer's hysteresis     sensors.arts_faults (in TactileArray.frames)
    ... and creep, the load followed between kept frames     TactileArray.scan (TouchRig.start, press)
    the force from the 256 sites (the check that can fail)   perception.tactile_force
    the pad's elastic-foundation contact                     embodiments.fingertip_pad.PadConfig, Fingertip

Two moduli on purpose: the pad's true one (``finger.pad.modulus``) and the array's nominal one before
calibration (``sensor.nominal_modulus``, 20 % lower), so that step 0 has an error to find; see
:class:`~bodyschema.sensors.tactile_array.TactileArrayConfig`.
"""

from __future__ import annotations

import time

from threadpoolctl import threadpool_limits

from bodyschema.experiments.cutaneo_motor import metrics, protocol
from bodyschema.experiments.cutaneo_motor.budget import estimate
from bodyschema.experiments.cutaneo_motor.config import CutaneoMotorConfig
from bodyschema.experiments.registry import Comparison, ExperimentSpec, RunContext, SweepPreset, register
from bodyschema.results import RunResult

__all__ = ["CutaneoMotorConfig", "SPEC", "run"]


def run(cfg: CutaneoMotorConfig, seed: int, ctx: RunContext) -> RunResult:
    """Execute the protocol (see the module docstring) and assemble its metrics and series.

    BLAS runs single-threaded: the arrays are small, and on a shared machine threaded BLAS made the
    classifier's training 7x slower.
    """
    cpu0 = time.process_time()
    with threadpool_limits(1):
        result = metrics.result(cfg, seed, protocol.execute(cfg, seed, ctx))
    cpu = time.process_time() - cpu0
    # wall time depends on what else the machine runs; CPU time is what the run itself costs
    # (kept out of the metrics, which must be the same bit for bit for the same seed and config)
    result.timings["cpu_s"] = cpu
    result.timings["speedup_cpu"] = result.sim_time_s / cpu if cpu > 0 else None
    return result


SPEC = register(
    ExperimentSpec(
        name="cutaneo-motor",
        title="Development of cutaneo-motor coordination in an autonomous robotic system",
        paper_file="001_9fad7e8e9760fefa.txt",
        summary=(
            "A fingertip with a 16x16 space-variant tactile array on a servoed wrist learns by circular "
            "reaction which micro-movement (z, theta, alpha) changed its touch, then classifies cone "
            "curvature, servoes to prototype patterns, estimates curvature actively and re-adapts after "
            "damage."
        ),
        config_cls=CutaneoMotorConfig,
        run=run,
        figures="bodyschema.plots.cutaneo_motor",
        estimate=estimate,
        sweep_presets=(
            SweepPreset(
                "noise",
                ("sensor.noise_std=0.0,0.01,0.02,0.05,0.1",),
                "Table I rates against taxel noise (standard deviation)",
            ),
            SweepPreset(
                "dead",
                ("sensor.dead_taxel_fraction=0.0,0.05,0.1,0.2,0.4",),
                "Table I rates against the fraction of dead taxels",
            ),
        ),
        comparisons=(
            Comparison("direction_correct.z", "Table I correct, z", paper=0.82, target=(">=", 0.82)),
            Comparison("direction_correct.theta", "Table I correct, theta", paper=0.94, target=(">=", 0.94)),
            Comparison("direction_correct.alpha", "Table I correct, alpha", paper=0.96, target=(">=", 0.96)),
            Comparison("direction_uncertain.z", "Table I uncertain, z", paper=0.10),
            Comparison("direction_uncertain.theta", "Table I uncertain, theta", paper=0.056),
            Comparison("direction_uncertain.alpha", "Table I uncertain, alpha", paper=0.036),
            Comparison("direction_wrong.z", "Table I wrong, z", paper=0.08, target=("<=", 0.08)),
            Comparison("direction_wrong.theta", "Table I wrong, theta", paper=0.004, target=("<=", 0.004)),
            Comparison("direction_wrong.alpha", "Table I wrong, alpha", paper=0.004, target=("<=", 0.004)),
            Comparison(
                "direction_correct_resolvable.z", "correct, resolvable changes, z", target=(">=", 0.95)
            ),
            Comparison(
                "direction_correct_resolvable.theta",
                "correct, resolvable changes, theta",
                target=(">=", 0.95),
            ),
            Comparison(
                "direction_correct_resolvable.alpha",
                "correct, resolvable changes, alpha",
                target=(">=", 0.95),
            ),
            Comparison("direction_wrong_resolvable.z", "wrong, resolvable changes, z", target=("<=", 0.01)),
            Comparison(
                "direction_wrong_resolvable.theta", "wrong, resolvable changes, theta", target=("<=", 0.01)
            ),
            Comparison(
                "direction_wrong_resolvable.alpha", "wrong, resolvable changes, alpha", target=("<=", 0.01)
            ),
            Comparison(
                "uncertain_over_wrong_small.z",
                "smallest fifth: uncertain / wrong, z",
                paper="> 1",
                target=(">", 1.0),
            ),
            Comparison(
                "uncertain_over_wrong_small.theta",
                "smallest fifth: uncertain / wrong, theta",
                paper="> 1",
                target=(">", 1.0),
            ),
            Comparison(
                "uncertain_over_wrong_small.alpha",
                "smallest fifth: uncertain / wrong, alpha",
                paper="> 1",
                target=(">", 1.0),
            ),
            Comparison(
                "curvature_accuracy",
                "curvature classification (held out)",
                paper="> 0.90",
                target=(">=", 0.95),
            ),
            Comparison(
                "curvature_accuracy_single_frame",
                "curvature classification, one frame",
                target=(">=", 0.90),
            ),
            Comparison(
                "servo_success_rate",
                "classification after the tactile servo",
                paper=0.74,
                target=(">=", 0.85),
            ),
            Comparison("servo_success_force_assisted", "... with the wrist force loop between rounds"),
            Comparison(
                "linking_false_match_rate",
                "linking onto a surface 3+ classes away",
                target=("<=", 0.05),
            ),
            Comparison(
                "linking_success_rate",
                "linking two poses of one curvature",
                paper="> 0.96",
                target=(">=", 0.96),
            ),
            Comparison("curvature_estimate_error_mm", "active curvature estimate error", unit="mm"),
            Comparison(
                "force_estimate_error",
                "force from the 256 sites vs F/T (median rel.)",
                target=("<=", 0.05),
            ),
            Comparison("force_estimate_error_p90", "force from the 256 sites vs F/T (90th pct)"),
            Comparison("contact_model_error.width", "pad contact width vs thin-layer theory (median rel.)"),
            Comparison(
                "contact_model_error.peak_pressure", "pad peak pressure vs thin-layer theory (median rel.)"
            ),
            Comparison("calibration_modulus_error", "calibrated vs pad modulus (rel.)"),
            Comparison("readaptation_iterations", "movements to re-adapt after the combined damage (step 5)"),
            *(
                Comparison(
                    f"readaptation_movements.{kind}",
                    f"movements to re-adapt, {kind.replace('_', ' ')} alone",
                    target=("<=", 2000),
                )
                for kind in ("dead_sites", "remount_180", "remount_90", "gain_drift")
            ),
        ),
        paper={
            "direction_correct": {"z": 0.82, "theta": 0.94, "alpha": 0.96},
            "direction_uncertain": {"z": 0.10, "theta": 0.056, "alpha": 0.036},
            "direction_wrong": {"z": 0.08, "theta": 0.004, "alpha": 0.004},
            "curvature_accuracy": 0.90,
            "servo_success_rate": 0.74,
            "linking_success_rate": 0.96,
        },
        quick={
            "training.iterations": 500,
            "training.n_test": 60,
            "training.n_eval": 150,
            "training.eval_every": 100,
            "curvature.train_per_class": 6,
            "curvature.test_per_class": 3,
            "servo.trials": 8,
            "servo.link_trials": 8,
            "servo.max_moves": 15,
            "estimation.n_calibration": 3,
            "estimation.n_test": 3,
            "adaptation.iterations": 300,
            "robustness.noise_levels": [0.005, 0.04],
            "robustness.dead_levels": [0.0, 0.3],
            "robustness.n_movements": 40,
        },
    )
)
