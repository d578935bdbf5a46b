"""The cutaneo-motor experiment (paper 001): a fingertip learns its micro-movements and feels curvature.

Protocol (each step a library part; this module only assembles them):

0. Calibration: press the reference cones at several forces and fit the elastic-foundation modulus
   of the tactile array to the wrist force/torque sensor (as one calibrates a real array); every
   later frame reports how far the pressure integral and the force sensor disagree (the pad's
   contact in the physics is itself an elastic foundation: ``contact.model``).
1. Learning by circular reaction (Figs. 6, 11, 13, Table I): random micro-movements along z, theta
   and alpha, eq. (6) with the encoders' sign as teacher; the learning curve on a fixed test set,
   Table I on fresh random movements, errors and undetermined answers against the feature change.
2. Curvature classification: patterns at the standard conditions (axes perpendicular, pad inclined
   by the 3 degree generatrix, 13 N) at random heights of the cones, each the mean of a few frames
   of the still press, 10 classes over 10-30 mm, a 256-8-5-10 back-propagation network, accuracy
   on held-out patterns.
3. Tactile servoing (Fig. 14): from a random pose and pressure, learned micro-movements towards the
   most similar prototype; classification after servoing, and linking two patterns of the same
   curvature taken at different poses.
4. Active curvature estimation (Fig. 15): rotate along theta until a fixed centroid shift along y or
   the 20 N threshold; the radius estimated from rotation per shift, calibrated on known cones.
5. Adaptation: damage the sensor (dead sites, a mounting rotated by 180 degrees, a gain drift) and
   let circular reaction adapt the coordination again.
6. Robustness: Table I and the classification against sensor noise and dead sites, by passing the
   recorded penetration fields through degraded arrays.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import Any, Literal

import numpy as np
from pydantic import Field
from threadpoolctl import threadpool_limits

from bodyschema.behaviour.circular_reaction import (
    MovementRanges,
    StartRanges,
    TouchRig,
    collect_movements,
    train_coordination,
)
from bodyschema.behaviour.tactile_servo import pattern_distance, rotate_until_shift, servo_to_pattern
from bodyschema.config import Config, param
from bodyschema.embodiments.fingertip import Fingertip, PadSpec
from bodyschema.experiments.registry import Comparison, ExperimentSpec, RunContext, SweepPreset, register
from bodyschema.models.curvature_classifier import CurvatureClassifier, class_edges, radius_class
from bodyschema.models.feature_maps import CutaneoMotorCoordination, GaussianFeatureMap
from bodyschema.perception.tactile_features import feature_change, pattern_features
from bodyschema.results import RunResult
from bodyschema.rng import RngStreams
from bodyschema.sensors.tactile_array import FRAME_RATE_HZ, TactileArray, TactileArraySpec

__all__ = ["CutaneoMotorConfig", "SPEC", "run"]


# ---------------------------------------------------------------------------------------------- config
class SensorConfig(Config):
    """The ARTS array (paper Fig. 8) and its electronics."""

    noise_std: float = param(
        0.005,
        unit="full scale",
        ge=0,
        lt=0.5,
        doc="additive Gaussian noise per site; paper silent: 0.5 % of full scale, a good FSR array",
    )
    dead_taxel_fraction: float = param(
        0.0, unit="", ge=0, lt=1, doc="fraction of sites reading zero before any damage"
    )
    gain_std: float = param(0.05, unit="", ge=0, lt=0.5, doc="per-site gain mismatch; paper silent: 5 %")
    saturation_kpa: float = param(
        200.0, unit="kPa", gt=0, doc="pressure scale of the piezoresistive saturation 1 - exp(-p/p_sat)"
    )
    threshold_kpa: float = param(
        2.0, unit="kPa", ge=0, doc="pressure below which a site is silent (0.1 N range end)"
    )
    spread_mm: float = param(0.6, unit="mm", ge=0, doc="elastomer pressure spread (Gaussian s.d.)")
    prefilter_sigma: float = param(
        0.7, unit="sites", ge=0, doc="the paper's Gaussian pre-filter; width not given: 0.7 sites"
    )
    adc_bits: int = param(10, unit="bit", ge=4, le=16, doc="converter resolution; paper silent")
    foundation_modulus: float = param(
        2.0e8,
        unit="Pa/m",
        gt=0,
        doc="the array's nominal Winkler modulus before calibration (the pad's own is "
        "contact.pad_modulus)",
    )
    calibrate: bool = param(True, doc="fit the foundation modulus to the force/torque sensor first")
    floor: float = param(0.02, unit="full scale", ge=0, doc="noise floor subtracted before features")


class ContactConfig(Config):
    """Pressing forces and the pad's contact."""

    model: Literal["foundation", "point"] = param(
        "foundation",
        doc="pad contact in the physics: 'foundation' = MuJoCo's point contact with the elastic "
        "foundation's stiffness at the current overlap (force = modulus x overlap volume); 'point' = "
        "MuJoCo's plain point contact, whose force ignores the contact area",
    )
    pad_modulus: float = param(
        2.5e8, unit="Pa/m", gt=0, doc="Winkler modulus E/t of the elastomer pad (0.75 MPa / 3 mm)"
    )

    force_n: float = param(
        13.0, unit="N", gt=0, le=20, symbol="F", paper=13.0, doc="pressure of the standard conditions"
    )
    force_limit_n: float = param(20.0, unit="N", gt=0, paper=20.0, doc="safety threshold of the F/T sensor")
    start_force_min_n: float = param(4.0, unit="N", gt=0, doc="smallest force of random starts")
    start_force_max_n: float = param(16.0, unit="N", gt=0, le=20, doc="largest force of random starts")


class MovementConfig(Config):
    """Random feature-enhancement micro-movements (paper silent on their size)."""

    angle_min_deg: float = param(0.5, unit="deg", gt=0, doc="smallest rotation along theta/alpha")
    angle_max_deg: float = param(
        2.0,
        unit="deg",
        gt=0,
        doc="largest rotation; above ~2 deg a rotation about the contact presses the curved pad in "
        "as much as the smallest z step lifts it",
    )
    z_min_mm: float = param(0.05, unit="mm", gt=0, doc="smallest shift along z")
    z_max_mm: float = param(0.3, unit="mm", gt=0, doc="largest shift along z")
    start_angle_deg: float = param(4.0, unit="deg", ge=0, doc="random offset of theta/alpha at a start")
    walk: int = param(8, ge=1, doc="movements chained from one random start")
    settle_s: float = param(0.06, unit="s", gt=0, doc="time a movement takes to settle (servo bandwidth)")


class MapsConfig(Config):
    """Feature and motor maps, eqs. (3)-(5)."""

    n_units: int = param(100, ge=2, symbol="N_x=N_y=N_p", paper=100, doc="units per feature map")
    sigma: float = param(1.0, gt=0, symbol="sigma", paper=1.0, doc="tuning width, map units")
    amplitude: float = param(1.0, gt=0, symbol="A", paper=1.0, doc="tuning amplitude")
    centroid_unit_mm: float = param(0.1, unit="mm", gt=0, doc="one map unit of x^c, y^c (0.1 mm)")
    centroid_range: float = param(50.0, gt=0, doc="x_sup = -x_inf, y_sup = -y_inf in map units (+-5 mm)")
    intensity_unit: float = param(0.03, gt=0, doc="one map unit of p = log(p_t+1/p_t)")
    intensity_range: float = param(50.0, gt=0, doc="p_sup = -p_inf in map units (+-1.5)")
    tau: float = param(0.5, gt=0, symbol="tau", doc="output threshold; paper gives no value")
    init_scale: float = param(0.5, ge=0, doc="initial weights uniform in [-s, s] (Fig. 6 left)")


class TrainingConfig(Config):
    """Circular reaction."""

    iterations: int = param(4000, ge=1, paper=4000, doc="learning movements")
    epsilon: float = param(0.05, gt=0, le=1, symbol="epsilon", paper=0.05, doc="learning rate, eq. (6)")
    eval_every: int = param(100, ge=1, doc="movements between learning-curve points")
    n_test: int = param(300, ge=10, doc="fixed test movements of the learning curve (Fig. 11)")
    n_eval: int = param(1000, ge=10, doc="fresh movements of Table I")


class CurvatureConfig(Config):
    """Curvature classification."""

    n_classes: int = param(10, ge=2, paper=10, doc="classes over the radius range")
    r_min_mm: float = param(10.0, unit="mm", gt=0, paper=10.0, doc="smallest radius")
    r_max_mm: float = param(30.0, unit="mm", gt=0, paper=30.0, doc="largest radius")
    train_per_class: int = param(60, ge=2, doc="training patterns per class (random heights)")
    frames_per_pattern: int = param(
        8,
        ge=1,
        doc="frames averaged into one pattern of a still press (noise / sqrt(frames)); the paper "
        "gives only its spatial pre-filter",
    )
    test_per_class: int = param(30, ge=1, doc="held-out patterns per class (other random heights)")
    l2: float = param(
        3.0,
        ge=0,
        doc="L2 penalty of the 256-8-5-10 network, chosen by 5-fold cross-validation on training "
        "patterns (0.3: 0.85-0.97, one fold stuck; 1: 0.96-0.97; 3: 0.96-0.98)",
    )
    restarts: int = param(
        5, ge=1, doc="initial weights tried until the network learns (L-BFGS can stop at zero weights)"
    )


class ServoConfig(Config):
    """Tactile servoing (Fig. 14)."""

    trials: int = param(100, ge=1, doc="servo trials from random poses")
    link_trials: int = param(100, ge=1, doc="linking trials (two poses, same curvature)")
    max_moves: int = param(30, ge=1, doc="largest number of movements of one servo run")
    distance_threshold: float = param(
        0.3,
        gt=0,
        unit="full scale",
        paper=2.0,
        doc="stop distance; the paper's 2 is in unknown units, ours is in full-scale units over 256 sites",
    )
    angle_step_deg: float = param(1.0, unit="deg", gt=0, doc="first rotation step")
    z_step_mm: float = param(0.1, unit="mm", gt=0, doc="first z step")
    start_angle_deg: float = param(4.0, unit="deg", ge=0, doc="random theta/alpha offset of a start")
    reselect: bool = param(
        True, doc="choose the most similar prototype after every move (paper: once, at the start)"
    )
    restore_force: bool = param(
        True,
        doc="after the tactile servo, bring the pressure back to contact.force_n with the wrist "
        "force loop before classifying: a pattern's intensity confounds force with curvature, so "
        "matching a prototype's intensity alone can settle at the wrong force",
    )
    rounds: int = param(
        3,
        ge=1,
        doc="servo-and-press rounds (with restore_force): after the force is restored the tactile servo "
        "centres the contact again with the rotations only (to refine_threshold, or until the maps "
        "can resolve no further change), then the force is restored once more",
    )
    refine_tau: float = param(
        0.15,
        gt=0,
        doc="output threshold the later rounds act on (below the maps' tau: centring needs the "
        "small changes the maps call undetermined; the shrinking steps stop oscillation)",
    )
    refine_threshold: float = param(
        0.02, gt=0, unit="full scale", doc="stop distance of the later rounds (small: run to the maps' limit)"
    )
    start_force_min_n: float = param(7.0, unit="N", gt=0, doc="smallest force of a start")
    start_force_max_n: float = param(18.0, unit="N", gt=0, le=20, doc="largest force of a start")


class EstimationConfig(Config):
    """Active curvature estimation (Fig. 15)."""

    target_shift_mm: float = param(2.0, unit="mm", gt=0, doc="prefixed centroid shift along y")
    step_deg: float = param(0.5, unit="deg", gt=0, doc="rotation step along theta")
    max_steps: int = param(80, ge=1, doc="largest number of steps")
    n_calibration: int = param(6, ge=2, doc="known cone radii fitting rotation-per-shift to curvature")
    high_force_n: float = param(
        18.0, unit="N", gt=0, le=20, doc="start force of the second series (Fig. 15's force-stopped case)"
    )
    n_test: int = param(20, ge=1, doc="radii estimated")


class AdaptationConfig(Config):
    """Damage after learning and renewed circular reaction."""

    iterations: int = param(3000, ge=1, doc="learning movements after the damage")
    dead_fraction: float = param(0.15, ge=0, lt=1, doc="sites dead after the damage")
    mount_rotation_deg: float = param(180.0, unit="deg", doc="array remounted rotated about the pad normal")
    gain_drift: float = param(-0.2, gt=-1, doc="common gain drift of all sites (aging)")
    recovery_fraction: float = param(
        0.95, gt=0, le=1, doc="recovered when every DoF's correct rate reaches this fraction of before"
    )


class RobustnessConfig(Config):
    """Degraded sensors (no relearning): how far Table I and classification hold up."""

    noise_levels: list[float] = param(
        [0.005, 0.01, 0.02, 0.04, 0.08], unit="full scale", doc="noise_std values"
    )
    dead_levels: list[float] = param([0.0, 0.1, 0.2, 0.3, 0.5], doc="dead-site fractions")
    n_movements: int = param(300, ge=10, doc="recorded movements re-sensed per condition")


class CutaneoMotorConfig(Config):
    """Paper 001: Rucci & Dario, development of cutaneo-motor coordination."""

    sensor: SensorConfig = Field(default_factory=SensorConfig)
    contact: ContactConfig = Field(default_factory=ContactConfig)
    movement: MovementConfig = Field(default_factory=MovementConfig)
    maps: MapsConfig = Field(default_factory=MapsConfig)
    training: TrainingConfig = Field(default_factory=TrainingConfig)
    curvature: CurvatureConfig = Field(default_factory=CurvatureConfig)
    servo: ServoConfig = Field(default_factory=ServoConfig)
    estimation: EstimationConfig = Field(default_factory=EstimationConfig)
    adaptation: AdaptationConfig = Field(default_factory=AdaptationConfig)
    robustness: RobustnessConfig = Field(default_factory=RobustnessConfig)


# ---------------------------------------------------------------------------------------------- parts
def _array_spec(s: SensorConfig, modulus: float | None = None) -> TactileArraySpec:
    return TactileArraySpec(
        foundation_modulus=modulus or s.foundation_modulus,
        spread=s.spread_mm * 1e-3,
        p_sat=s.saturation_kpa * 1e3,
        p_min=s.threshold_kpa * 1e3,
        gain_std=s.gain_std,
        noise_std=s.noise_std,
        dead_fraction=s.dead_taxel_fraction,
        adc_bits=s.adc_bits,
        prefilter_sigma=s.prefilter_sigma,
    )


def _maps(c: MapsConfig) -> tuple[GaussianFeatureMap, GaussianFeatureMap, GaussianFeatureMap]:
    cu = c.centroid_unit_mm * 1e-3
    mk = lambda rng_, unit: GaussianFeatureMap(c.n_units, -rng_, rng_, c.sigma, c.amplitude, unit)  # noqa: E731
    return (mk(c.centroid_range, cu), mk(c.centroid_range, cu), mk(c.intensity_range, c.intensity_unit))


def _calibrate(rig: TouchRig, radii: np.ndarray, forces: np.ndarray) -> dict[str, np.ndarray]:
    """Least-squares foundation modulus from presses: F_ft = k_w * integral(delta) dA."""
    integ, fft = [], []
    for r in radii:
        for f in forces:
            t = rig.start(float(r), 0.0, 0.0, float(f))
            integ.append(rig.finger.penetration_field().sum() * rig.array.cell_area)
            fft.append(t.force_ft)
    i, ff = np.array(integ), np.array(fft)
    k = float(i @ ff / (i @ i))
    return {"integral": i, "force_ft": ff, "modulus": np.array(k)}


def _standard_patterns(
    rig: TouchRig, rng: np.random.Generator, edges: np.ndarray, per_class: int, force: float, frames: int
) -> dict[str, np.ndarray]:
    """Patterns at the standard conditions at random heights within each class."""
    pats, labels, radii, fields = [], [], [], []
    for k in range(len(edges) - 1):
        lo, hi = edges[k], edges[k + 1]
        for _ in range(per_class):
            r = float(rng.uniform(lo + 1e-6, hi - 1e-6))
            t = rig.start(r, 0.0, 0.0, force, frames)
            pats.append(t.pattern)
            labels.append(k)
            radii.append(r)
            fields.append(rig.finger.penetration_field())
    return {
        "patterns": np.array(pats),
        "labels": np.array(labels),
        "radii": np.array(radii),
        "fields": np.array(fields),
    }


def _resense(array: TactileArray, fields: np.ndarray, frames: int) -> np.ndarray:
    """Still presses sensed again: the mean of ``frames`` frames of each recorded field."""
    return np.array([array.frames(f, frames).mean(axis=0) for f in fields])


def _score_resensed(
    rig: TouchRig, array: TactileArray, coord: CutaneoMotorCoordination, rec: dict[str, np.ndarray]
) -> dict[str, np.ndarray]:
    """Table I for recorded movements sensed again through ``array``; no contact = undetermined."""
    est = np.zeros_like(rec["teacher"])
    for n, (fb, fa) in enumerate(zip(rec["field_before"], rec["field_after"], strict=True)):
        a = pattern_features(array.frame(fb), rig.site_x, rig.site_y, rig.floor, weights=rig.weights)
        b = pattern_features(array.frame(fa), rig.site_x, rig.site_y, rig.floor, weights=rig.weights)
        c = feature_change(a, b)
        if c is not None:
            est[n] = coord.directions(c.as_array())
    s = rec["teacher"]
    return {
        "correct": np.mean(est == s, axis=0),
        "uncertain": np.mean(est == 0, axis=0),
        "wrong": np.mean((est != 0) & (est != s), axis=0),
    }


def _by_dof(values: np.ndarray) -> dict[str, float]:
    order = {"alpha": 0, "theta": 1, "z": 2}
    return {
        "z": float(values[order["z"]]),
        "theta": float(values[order["theta"]]),
        "alpha": float(values[order["alpha"]]),
    }


# ---------------------------------------------------------------------------------------------- run
def run(cfg: CutaneoMotorConfig, seed: int, ctx: RunContext) -> RunResult:
    """Execute the protocol of the module docstring; see :class:`CutaneoMotorConfig`.

    BLAS runs single-threaded: the arrays are small, and on a shared machine threaded BLAS made the
    classifier's training 7x slower.
    """
    cpu0 = time.process_time()
    with threadpool_limits(1):
        result = _run(cfg, seed, ctx)
    cpu = time.process_time() - cpu0
    # wall time depends on what else the machine runs; CPU time is what the run itself costs
    # (kept out of the metrics, which must be the same bit for bit for the same seed and config)
    result.timings["cpu_s"] = cpu
    result.timings["speedup_cpu"] = result.sim_time_s / cpu if cpu > 0 else None
    return result


def _run(cfg: CutaneoMotorConfig, seed: int, ctx: RunContext) -> RunResult:
    streams = RngStreams(seed)
    finger = Fingertip(
        pad=PadSpec(modulus=cfg.contact.pad_modulus, contact=cfg.contact.model),
        settle_s=cfg.movement.settle_s,
    )
    array = TactileArray(finger.grid_u, finger.grid_v, _array_spec(cfg.sensor), streams["sensor"])
    rig = TouchRig(finger, array, floor=cfg.sensor.floor, max_force=cfg.contact.force_limit_n)
    series: dict[str, Any] = {}
    metrics: dict[str, Any] = {}
    moves = MovementRanges(
        math.radians(cfg.movement.angle_min_deg),
        math.radians(cfg.movement.angle_max_deg),
        cfg.movement.z_min_mm * 1e-3,
        cfg.movement.z_max_mm * 1e-3,
    )
    r_lo, r_hi = cfg.curvature.r_min_mm * 1e-3, cfg.curvature.r_max_mm * 1e-3
    starts = StartRanges(
        r_min=r_lo + 2e-4,
        r_max=r_hi - 2e-4,
        angle=math.radians(cfg.movement.start_angle_deg),
        f_min=cfg.contact.start_force_min_n,
        f_max=cfg.contact.start_force_max_n,
        walk=cfg.movement.walk,
    )

    # 0. calibration of the array against the wrist force/torque sensor
    with ctx.phase("calibration", 1) as ph:
        cal = _calibrate(rig, np.linspace(r_lo + 1e-3, r_hi - 1e-3, 5), np.array([3.0, 8.0, 13.0, 18.0]))
        if cfg.sensor.calibrate:
            array.calibrate(float(cal["modulus"]))
        series["calibration"] = cal
        rig.force_log.clear()
        ph.advance()

    # 1. circular reaction
    coord = CutaneoMotorCoordination(
        _maps(cfg.maps), streams["model"], cfg.maps.init_scale, cfg.maps.tau, cfg.training.epsilon
    )
    series["weights_before"] = coord.weights()
    with ctx.phase("test set", cfg.training.n_test) as ph:
        test = collect_movements(rig, streams["test"], cfg.training.n_test, moves, starts, ph.advance)

    def with_video(advance: Any, every: int) -> Any:
        count = [0]

        def step() -> None:
            advance()
            count[0] += 1
            if ctx.video and count[0] % every == 0:
                ctx.add_frame(finger.camera_frame())

        return step

    with ctx.phase("circular reaction", cfg.training.iterations) as ph:
        curve = train_coordination(
            coord,
            rig,
            streams["protocol"],
            cfg.training.iterations,
            test,
            cfg.training.eval_every,
            moves,
            starts,
            with_video(ph.advance, 40),
        )
    series["learning_curve"] = curve
    series["weights_after"] = coord.weights()
    with ctx.phase("table I", cfg.training.n_eval) as ph:
        ev = collect_movements(rig, streams["eval"], cfg.training.n_eval, moves, starts, ph.advance)
    sc = coord.score(ev["change"], ev["teacher"])
    metrics["direction_correct"] = _by_dof(sc["correct"])
    metrics["direction_uncertain"] = _by_dof(sc["uncertain"])
    metrics["direction_wrong"] = _by_dof(sc["wrong"])
    series["table1"] = {
        "change": ev["change"],
        "teacher": ev["teacher"],
        "delta": ev["delta"],
        "estimate": coord.directions(ev["change"]),
        "outputs": coord.outputs(ev["change"]),
    }

    # 2. curvature classification at the standard conditions
    edges = class_edges(r_lo, r_hi, cfg.curvature.n_classes)
    with ctx.phase("curvature patterns", 1) as ph:
        n_avg = cfg.curvature.frames_per_pattern
        tr = _standard_patterns(
            rig, streams["curv_train"], edges, cfg.curvature.train_per_class, cfg.contact.force_n, n_avg
        )
        te = _standard_patterns(
            rig, streams["curv_test"], edges, cfg.curvature.test_per_class, cfg.contact.force_n, n_avg
        )
        ph.advance()
    clf = CurvatureClassifier(
        seed=int(streams["classifier"].integers(2**31 - 1)),
        l2=cfg.curvature.l2,
        restarts=cfg.curvature.restarts,
    )
    clf.fit(tr["patterns"], tr["labels"])
    pred = clf.predict(te["patterns"])
    metrics["curvature_accuracy"] = float(np.mean(pred == te["labels"]))
    metrics["classifier_initialisations"] = int(clf.attempts)
    series["curvature"] = {
        "radii": te["radii"],
        "labels": te["labels"],
        "predicted": pred,
        "example_patterns": tr["patterns"][:: cfg.curvature.train_per_class],
    }

    # 3. tactile servoing towards prototypes, and linking
    protos = []
    for k in range(cfg.curvature.n_classes):
        members = tr["patterns"][tr["labels"] == k]
        mean = members.mean(axis=0)
        protos.append(members[int(np.argmin([pattern_distance(m, mean) for m in members]))])
    protos_arr = np.array(protos)
    proto_feats = [
        pattern_features(p, rig.site_x, rig.site_y, rig.floor, weights=rig.weights) for p in protos
    ]
    sv = cfg.servo
    srng = streams["servo"]

    def random_touch(radius: float) -> Any:
        th, al = srng.uniform(-1, 1, size=2) * math.radians(sv.start_angle_deg)
        return rig.start(
            radius,
            float(th),
            float(al),
            float(srng.uniform(sv.start_force_min_n, sv.start_force_max_n)),
            n_avg,
        )

    servo_kw: dict[str, Any] = dict(
        threshold=sv.distance_threshold,
        max_moves=sv.max_moves,
        angle_step=math.radians(sv.angle_step_deg),
        z_step=sv.z_step_mm * 1e-3,
    )
    ok, before_ok, chose_right, conv, dist_traces, moves_used = [], [], [], [], [], []
    tactile_ok: list[bool] = []
    with ctx.phase("tactile servoing", sv.trials) as ph:
        for _ in range(sv.trials):
            r = float(srng.uniform(r_lo + 2e-4, r_hi - 2e-4))
            label = int(radius_class(r, edges))
            t0 = random_touch(r)
            before_ok.append(int(clf.predict(t0.pattern[None])[0]) == label)
            k = int(np.argmin([pattern_distance(t0.pattern, p) for p in protos_arr]))
            chose_right.append(k == label)
            if sv.reselect:
                res = servo_to_pattern(
                    rig, coord, protos_arr, proto_feats, t0, select_by_shape=True, **servo_kw
                )
            else:
                res = servo_to_pattern(
                    rig, coord, protos_arr[k], [proto_feats[k]], t0, reselect=False, **servo_kw
                )
            # the finger rests at the best pose found (or at the start): judge a still press there
            final = rig.sense(n_avg)
            tactile_ok.append(int(clf.predict(final.pattern[None])[0]) == label)
            n_moves = res.moves
            if sv.restore_force:
                for rnd in range(sv.rounds):
                    rig.finger.press(cfg.contact.force_n)
                    final = rig.sense()
                    if rnd == sv.rounds - 1:
                        break
                    again = servo_to_pattern(
                        rig,
                        coord,
                        protos_arr,
                        proto_feats,
                        final,
                        select_by_shape=True,
                        move=(True, True, False),
                        tau=sv.refine_tau,
                        **{**servo_kw, "threshold": sv.refine_threshold},
                    )
                    n_moves += again.moves
                    if again.moves == 0 or again.final is None:
                        break
                    final = again.final
                final = rig.sense(n_avg)
            ok.append(int(clf.predict(final.pattern[None])[0]) == label)
            if ctx.video:
                ctx.add_frame(finger.camera_frame())
            conv.append(res.converged)
            moves_used.append(n_moves)
            trace = np.full(sv.max_moves + 1, np.nan)
            trace[: len(res.distances)] = res.distances
            dist_traces.append(trace)
            ph.advance()
    metrics["servo_success_rate"] = float(np.mean(ok))
    link_ok, link_traces = [], []
    with ctx.phase("linking", sv.link_trials) as ph:
        for _ in range(sv.link_trials):
            r = float(srng.uniform(r_lo + 2e-4, r_hi - 2e-4))
            target = random_touch(r)
            t0 = random_touch(r)
            res = servo_to_pattern(
                rig, coord, target.pattern, [target.features], t0, reselect=False, **servo_kw
            )
            link_ok.append(res.converged)
            trace = np.full(sv.max_moves + 1, np.nan)
            trace[: len(res.distances)] = res.distances
            link_traces.append(trace)
            ph.advance()
    metrics["linking_success_rate"] = float(np.mean(link_ok))
    series["servo"] = {
        "success": np.array(ok),
        "success_before": np.array(before_ok),
        "success_tactile_only": np.array(tactile_ok),
        "prototype_class_right": np.array(chose_right),
        "converged": np.array(conv),
        "moves": np.array(moves_used),
        "distances": np.array(dist_traces),
        "link_success": np.array(link_ok),
        "link_distances": np.array(link_traces),
        "prototypes": protos_arr,
    }
    metrics["servo_classification_before"] = float(np.mean(before_ok))
    metrics["servo_success_tactile_only"] = float(np.mean(tactile_ok))

    # 4. active curvature estimation
    es = cfg.estimation
    shift = es.target_shift_mm * 1e-3

    def measure(radius: float) -> Any:
        t = rig.start(radius, 0.0, 0.0, cfg.contact.force_n)
        return rotate_until_shift(
            rig, coord, t, shift, math.radians(es.step_deg), es.max_steps, cfg.contact.force_limit_n
        )

    cal_r = np.linspace(r_lo + 5e-4, r_hi - 5e-4, es.n_calibration)
    test_r = streams["estimation"].uniform(r_lo + 5e-4, r_hi - 5e-4, es.n_test)
    with ctx.phase("curvature estimation", es.n_calibration + es.n_test) as ph:
        cal_res = []
        for r in cal_r:
            cal_res.append(measure(float(r)))
            ph.advance()
        test_res = []
        for r in test_r:
            test_res.append(measure(float(r)))
            ph.advance()
    with ctx.phase("curvature estimation at high force", es.n_calibration) as ph:
        high = []
        for r in cal_r:
            t = rig.start(float(r), 0.0, 0.0, es.high_force_n)
            high.append(
                rotate_until_shift(
                    rig, coord, t, shift, math.radians(es.step_deg), es.max_steps, cfg.contact.force_limit_n
                )
            )
            ph.advance()
    q_cal = np.array([abs(m.rotation) / max(abs(m.shift), 1e-6) for m in cal_res])  # rad per m
    slope, icpt = np.polyfit(1.0 / cal_r, q_cal, 1)  # q = icpt + slope / R
    q_test = np.array([abs(m.rotation) / max(abs(m.shift), 1e-6) for m in test_res])
    with np.errstate(divide="ignore"):
        r_est = np.where(q_test > icpt, slope / np.maximum(q_test - icpt, 1e-9), np.inf)
    r_est = np.clip(r_est, 0.0, 0.1)
    metrics["curvature_estimate_error_mm"] = float(np.mean(np.abs(r_est - test_r)) * 1e3)
    series["estimation"] = {
        "radius": np.concatenate([cal_r, test_r]),
        "rotation_deg": np.degrees([abs(m.rotation) for m in cal_res + test_res]),
        "shift_mm": np.array([abs(m.shift) * 1e3 for m in cal_res + test_res]),
        "by_force": np.array([m.by_force for m in cal_res + test_res]),
        "force": np.array([m.force for m in cal_res + test_res]),
        "is_calibration": np.array([True] * len(cal_r) + [False] * len(test_r)),
        "high_force_rotation_deg": np.degrees([abs(m.rotation) for m in high]),
        "high_force_by_force": np.array([m.by_force for m in high]),
        "high_force_radius": cal_r,
        "estimate": r_est,
        "truth": test_r,
        "fit": np.array([icpt, slope]),
    }

    # 6. robustness (before the damage: the intact coordination and classifier)
    rb = cfg.robustness
    with ctx.phase("robustness", 1) as ph:
        rec = collect_movements(rig, streams["robust"], rb.n_movements, moves, starts, keep_fields=True)
        rows = []
        for kind, levels in (("noise", rb.noise_levels), ("dead", rb.dead_levels)):
            for lev in levels:
                spec = (
                    replace(array.spec, noise_std=lev)
                    if kind == "noise"
                    else replace(array.spec, dead_fraction=lev)
                )
                deg = TactileArray(finger.grid_u, finger.grid_v, spec, streams.fresh("sensor"))
                s = _score_resensed(rig, deg, coord, rec)
                acc = clf.accuracy(_resense(deg, te["fields"], n_avg), te["labels"])
                # the network adapted to the degraded sensor: training continues from its weights
                c2 = clf.adapted(_resense(deg, tr["fields"], n_avg), tr["labels"])
                acc2 = c2.accuracy(_resense(deg, te["fields"], n_avg), te["labels"])
                rows.append([0 if kind == "noise" else 1, lev, *s["correct"], *s["wrong"], acc, acc2])
        series["robustness"] = {
            "rows": np.array(rows),
            "columns": np.array(
                [
                    "kind",
                    "level",
                    "correct_alpha",
                    "correct_theta",
                    "correct_z",
                    "wrong_alpha",
                    "wrong_theta",
                    "wrong_z",
                    "curvature_accuracy",
                    "curvature_accuracy_adapted",
                ]
            ),
        }
        ph.advance()

    # 5. damage and re-adaptation
    ad = cfg.adaptation
    array.damage(
        dead_fraction=max(ad.dead_fraction, cfg.sensor.dead_taxel_fraction),
        mount_rotation_deg=ad.mount_rotation_deg,
        gain_drift=ad.gain_drift,
    )
    with ctx.phase("damaged test set", cfg.training.n_test) as ph:
        test_d = collect_movements(
            rig, streams["test_damaged"], cfg.training.n_test, moves, starts, ph.advance
        )
    with ctx.phase("re-adaptation", ad.iterations) as ph:
        curve_d = train_coordination(
            coord,
            rig,
            streams["adaptation"],
            ad.iterations,
            test_d,
            cfg.training.eval_every,
            moves,
            starts,
            ph.advance,
        )
    before_corr = sc["correct"]
    corr_d = 1.0 - curve_d["errors"]
    recovered = np.all(corr_d >= ad.recovery_fraction * before_corr, axis=1)
    idx = np.flatnonzero(recovered)
    metrics["readaptation_iterations"] = int(curve_d["iteration"][idx[0]]) if idx.size else None
    metrics["damaged_correct_at_start"] = _by_dof(corr_d[0])
    metrics["damaged_correct_at_end"] = _by_dof(corr_d[-1])
    series["adaptation"] = {**curve_d, "weights_end": coord.weights()}

    # force consistency: elastic-foundation integral versus force/torque sensor over every frame
    fl = np.array(rig.force_log)
    rel = np.abs(fl[:, 1] - fl[:, 0]) / fl[:, 0]
    metrics["force_consistency_error"] = float(np.median(rel))
    metrics["force_consistency_error_p90"] = float(np.percentile(rel, 90))
    metrics["force_consistency_error_max"] = float(np.max(rel))
    step = max(1, len(fl) // 2000)
    series["force"] = {"force_ft": fl[::step, 0], "force_ef": fl[::step, 1]}
    finger.close()
    metrics["foundation_modulus_pa_per_m"] = float(array.spec.foundation_modulus)
    metrics["calibration_modulus_error"] = float(
        abs(array.spec.foundation_modulus - cfg.contact.pad_modulus) / cfg.contact.pad_modulus
    )
    metrics["frames"] = int(array.frames_read)
    metrics["robot_time_per_movement_s"] = float(cfg.movement.settle_s + 1.0 / FRAME_RATE_HZ)
    return RunResult(
        experiment="cutaneo-motor",
        seed=seed,
        config={},
        metrics=metrics,
        series=series,
        sim_time_s=rig.robot_time,
    )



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
            Comparison("direction_correct.z", "Table I correct, z", paper=0.82, target=(">=", 0.95)),
            Comparison("direction_correct.theta", "Table I correct, theta", paper=0.94, target=(">=", 0.95)),
            Comparison("direction_correct.alpha", "Table I correct, alpha", paper=0.96, target=(">=", 0.95)),
            Comparison("direction_uncertain.z", "Table I uncertain, z", paper=0.10),
            Comparison("direction_uncertain.theta", "Table I uncertain, theta", paper=0.056),
            Comparison("direction_uncertain.alpha", "Table I uncertain, alpha", paper=0.036),
            Comparison("direction_wrong.z", "Table I wrong, z", paper=0.08, target=("<=", 0.01)),
            Comparison("direction_wrong.theta", "Table I wrong, theta", paper=0.004, target=("<=", 0.01)),
            Comparison("direction_wrong.alpha", "Table I wrong, alpha", paper=0.004, target=("<=", 0.01)),
            Comparison(
                "curvature_accuracy",
                "curvature classification (held out)",
                paper="> 0.90",
                target=(">=", 0.95),
            ),
            Comparison(
                "servo_success_rate", "classification after servoing", paper=0.74, target=(">=", 0.90)
            ),
            Comparison(
                "linking_success_rate",
                "linking two poses of one curvature",
                paper="> 0.96",
                target=(">=", 0.98),
            ),
            Comparison("curvature_estimate_error_mm", "active curvature estimate error", unit="mm"),
            Comparison(
                "force_consistency_error",
                "pressure integral vs F/T sensor (median rel.)",
                target=("<=", 0.02),
            ),
            Comparison("force_consistency_error_p90", "pressure integral vs F/T sensor (90th pct)"),
            Comparison("calibration_modulus_error", "calibrated vs pad modulus (rel.)"),
            Comparison("readaptation_iterations", "movements to re-adapt after damage"),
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
