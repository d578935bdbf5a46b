"""The cutaneo-motor protocol, one function per paper step in the paper's order (see ``__init__``).

Each step assembles library parts and returns plain records; nothing here is an algorithm, and
nothing here reads simulator ground truth to decide what the robot does.  The experimenter's own
knowledge enters where the paper's does: the finger is placed on cones of known height (the radius
of a press is the protocol's choice, as on the real setup), the classifier is trained with the classes
of those heights, and the 1/R fit is calibrated on known cones.  The true classes of *test* presses
and the pad's true modulus are used only by ``grading.py``.

The order of the steps is the order of the physics and of the sensor's noise stream: the
robustness step (paper step 6) runs on the intact sensor, before the damage of step 5.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from bodyschema.behaviour.circular_reaction import collect_movements, train_coordination
from bodyschema.behaviour.tactile_rotation import RotationResult, rotate_until_shift
from bodyschema.behaviour.tactile_servo import servo_to_prototype, servo_to_target
from bodyschema.behaviour.touch import Touch, Toucher
from bodyschema.embodiments.fingertip import Fingertip
from bodyschema.embodiments.touch_rig import TouchRig
from bodyschema.experiments.cutaneo_motor.config import (
    CALIBRATION_FORCES_N,
    CALIBRATION_RADII,
    CutaneoMotorConfig,
)
from bodyschema.experiments.cutaneo_motor.damage import readapt_each_damage, resense_still, resensed_changes
from bodyschema.experiments.cutaneo_motor.failures import step_failures
from bodyschema.experiments.cutaneo_motor.records import Records
from bodyschema.experiments.registry import RunContext
from bodyschema.models.active_curvature import InverseRadiusFit
from bodyschema.models.curvature_classifier import CurvatureClassifier, class_edges, class_prototypes
from bodyschema.models.feature_maps import CutaneoMotorCoordination, direction_scores
from bodyschema.rng import RngStreams
from bodyschema.sensors.ft_sensor import ForceTorqueSensor
from bodyschema.sensors.tactile_array import TactileArray, fit_modulus

__all__ = [
    "Setup",
    "Records",
    "build_setup",
    "calibrate_array",
    "learn_by_circular_reaction",
    "standard_patterns",
    "classify_curvature",
    "servo_to_prototypes",
    "link_poses",
    "estimate_curvature",
    "resense_degraded",
    "damage_and_readapt",
    "execute",
]

# starts of random movements and servo trials keep this far inside the classes' radius range, m
_START_MARGIN = 2e-4
# the active estimate's cones keep this far inside it, m
_ESTIMATION_MARGIN = 5e-4
# the step-0 reference cones keep this far inside it, m
_CALIBRATION_MARGIN = 1e-3
# a linking decoy lies at least this many classes from the true surface
DECOY_CLASSES = 3


@dataclass
class Setup:
    """The experimental setup: the body, its array, the touch primitives and the run's streams."""

    cfg: CutaneoMotorConfig
    streams: RngStreams
    finger: Fingertip
    array: TactileArray
    toucher: Toucher

    @property
    def start_radii(self) -> tuple[float, float]:
        """Radius range of random starts, m."""
        r_lo, r_hi = self.cfg.radius_range
        return r_lo + _START_MARGIN, r_hi - _START_MARGIN


def build_setup(cfg: CutaneoMotorConfig, seed: int) -> Setup:
    """The fingertip with its ARTS array and the touch primitives (paper section 5, Figs. 7-10)."""
    streams = RngStreams(seed)
    finger = Fingertip(cfg.finger)
    array = TactileArray(finger.grid_u, finger.grid_v, cfg.sensor, streams["sensor"])
    ft = ForceTorqueSensor(cfg.ft, streams["ft"])
    rig = TouchRig(finger, array, ft, cfg.pose, streams["pose"])
    return Setup(cfg, streams, finger, array, Toucher(rig))


def calibrate_array(setup: Setup, ctx: RunContext) -> dict[str, np.ndarray]:
    """Step 0: press reference cones at several forces; fit the array's modulus to the F/T sensor."""
    r_lo, r_hi = setup.cfg.radius_range
    radii = np.linspace(r_lo + _CALIBRATION_MARGIN, r_hi - _CALIBRATION_MARGIN, CALIBRATION_RADII)
    with ctx.phase("calibration", 1) as ph:
        volume, force = [], []
        for r in radii:
            for f in CALIBRATION_FORCES_N:
                t = setup.toucher.start(float(r), 0.0, 0.0, float(f))
                volume.append(setup.array.overlap_volume(setup.finger.penetration_field()))
                force.append(t.force_ft)
        cal = {"integral": np.array(volume), "force_ft": np.array(force)}
        cal["modulus"] = np.array(fit_modulus(cal["integral"], cal["force_ft"]))
        if setup.cfg.sensor.calibrate:
            setup.array.calibrate(float(cal["modulus"]))
        # the array's own force estimate, calibrated on ONE cone (the middle radius) only, read out
        # through the calibrated array; every later touch checks it against the F/T sensor
        r_one = float(radii[len(radii) // 2])
        one = [setup.toucher.start(r_one, 0.0, 0.0, float(f)) for f in CALIBRATION_FORCES_N]
        setup.toucher.force_estimator.calibrate(
            np.array([t.pattern for t in one]), np.array([t.force_ft for t in one])
        )
        cal["force_scale"] = np.array(setup.toucher.force_estimator.scale)
        cal["force_gamma"] = np.array(setup.toucher.force_estimator.gamma)
        cal["force_radius"] = np.array(r_one)
        setup.toucher.rig.force_log.clear()  # the consistency check covers the calibrated frames
        setup.toucher.force_checks.clear()  # the force check covers every later touch
        ph.advance()
    return cal


def learn_by_circular_reaction(setup: Setup, ctx: RunContext, records: Records) -> CutaneoMotorCoordination:
    """Step 1 (section 4, Figs. 6, 11, Table I): random micro-movements teach the motor maps, eq. (6)."""
    cfg, s, tr = setup.cfg, setup.streams, setup.cfg.training
    coord = CutaneoMotorCoordination.from_config(cfg.maps, s["model"])
    records.series["weights_before"] = coord.weights()
    with ctx.phase("test set", tr.n_test) as ph:
        test = _movements(setup, s["test"], tr.n_test, ph.advance)
    with ctx.phase("circular reaction", tr.iterations) as ph:
        curve = train_coordination(
            coord,
            setup.toucher,
            s["protocol"],
            tr.iterations,
            test,
            cfg.movement,
            setup.start_radii,
            tr.eval_every,
            _with_video(setup, ctx, ph.advance, 40),
        )
    records.series["learning_curve"] = curve
    records.series["weights_after"] = coord.weights()
    with ctx.phase("table I", tr.n_eval) as ph:
        ev = _movements(setup, s["eval"], tr.n_eval, ph.advance, keep_fields=True)
    records.table1 = {
        "change": ev["change"],
        "teacher": ev["teacher"],
        "delta": ev["delta"],
        "estimate": coord.directions(ev["change"]),
        "outputs": coord.outputs(ev["change"]),
    }
    # for grading only: the raw fields of each movement and the intact array (before any damage),
    # so that grading.py can say how large each change was without the sensor's noise
    records.table1_fields = (ev["field_before"], ev["field_after"])
    records.sensor_intact = copy.deepcopy(setup.array)
    return coord


def standard_patterns(setup: Setup, stream: str, per_class: int) -> dict[str, np.ndarray]:
    """Step 2a: still presses at the standard conditions at random heights within each class.

    The standard conditions (section 5): major axis perpendicular to the cone's, the pad inclined by
    the 3 degree generatrix, 13 N; each pattern the mean of ``curvature.frames_per_pattern`` frames,
    ``single`` the first of them.  ``labels`` are the classes of the heights the experimenter chose.
    """
    cfg = setup.cfg
    rng = setup.streams[stream]
    edges = class_edges(*cfg.radius_range, cfg.curvature.n_classes)
    pats, single, labels, radii, fields, forces = [], [], [], [], [], []
    n = cfg.curvature.frames_per_pattern
    for k in range(len(edges) - 1):
        lo, hi = edges[k], edges[k + 1]
        for _ in range(per_class):
            r = float(rng.uniform(lo + 1e-6, hi - 1e-6))
            t = setup.toucher.start(r, 0.0, 0.0, cfg.contact.force_n)  # the press's first frame, live
            single.append(t.pattern)
            pats.append((t.pattern + (n - 1) * setup.toucher.sense(max(n - 1, 1)).pattern) / n)
            labels.append(k)
            radii.append(r)
            fields.append(setup.finger.penetration_field())
            forces.append(t.force_ft)
    return {
        "patterns": np.array(pats),
        "single": np.array(single),
        "labels": np.array(labels),
        "radii": np.array(radii),
        "forces": np.array(forces),
        "fields": np.array(fields),
    }


def classify_curvature(setup: Setup, ctx: RunContext, records: Records) -> CurvatureClassifier:
    """Step 2 (section 5): train the 256-8-5-10 network on standard patterns; predict held-out ones."""
    cv = setup.cfg.curvature
    with ctx.phase("curvature patterns", 1) as ph:
        train = standard_patterns(setup, "curv_train", cv.train_per_class)
        test = standard_patterns(setup, "curv_test", cv.test_per_class)
        ph.advance()
    clf = CurvatureClassifier(setup.cfg.classifier, seed=int(setup.streams["classifier"].integers(2**31 - 1)))
    clf.fit(train["patterns"], train["labels"])
    records.curvature = {"train": train, "test": test, "predicted": clf.predict(test["patterns"])}
    # the same held-out presses from their first frame alone (the patterns above average several)
    records.curvature["predicted_single"] = clf.predict(test["single"])
    records.curvature["attempts"] = int(clf.attempts)
    return clf


def servo_to_prototypes(
    setup: Setup, ctx: RunContext, records: Records, coord: CutaneoMotorCoordination, clf: CurvatureClassifier
) -> None:
    """Step 3a (Fig. 14): from random poses and forces, servo towards the most similar class prototype.

    The prototypes are training patterns of each class (the one nearest its class mean).  Recorded
    per trial: the radius the experimenter chose, the classifier's answers before servoing, after
    the tactile servo and after the force was restored, and the first prototype chosen.
    """
    sv, cv = setup.cfg.servo, setup.cfg.curvature
    train = records.curvature["train"]
    protos = class_prototypes(train["patterns"], train["labels"], cv.n_classes)
    feats = [setup.toucher.features(p) for p in protos]
    rec: dict[str, list[Any]] = {k: [] for k in ("radius", "before", "choice", "tactile", "final")}
    rec.update(converged=[], moves=[], distances=[])
    with ctx.phase("tactile servoing", sv.trials) as ph:
        for _ in range(sv.trials):
            r = _trial_radius(setup)
            t0 = _random_touch(setup, r)
            run = servo_to_prototype(
                setup.toucher, coord, protos, feats, t0, sv, setup.cfg.contact.force_n, cv.frames_per_pattern
            )
            rec["radius"].append(r)
            rec["before"].append(int(clf.predict(t0.pattern[None])[0]))
            rec["choice"].append(run.first_choice)
            rec["tactile"].append(int(clf.predict(run.tactile_pattern[None])[0]))
            rec["final"].append(int(clf.predict(run.final.pattern[None])[0]))
            if ctx.video:
                ctx.add_frame(setup.finger.camera_frame())
            rec["converged"].append(run.servo.converged)
            rec["moves"].append(run.moves)
            rec["distances"].append(_trace(run.servo.distances, 2 * sv.max_moves))
            ph.advance()
    records.servo = {k: np.array(v) for k, v in rec.items()}
    records.servo["prototypes"] = protos


def link_poses(setup: Setup, ctx: RunContext, records: Records, coord: CutaneoMotorCoordination) -> None:
    """Step 3b (section 5): servo a touch onto another touch of the same surface at another pose.

    Each trial also servoes a fresh touch of that surface onto a touch of a surface at least
    ``DECOY_CLASSES`` classes away (the decoy): reaching it within the stop distance is a false match,
    a link the patterns do not justify (``linking_false_match_rate``).  Both are judged by the
    linking stop rule (``servo.link_threshold`` on a still press; see
    :func:`~bodyschema.behaviour.tactile_servo.servo_to_target`).
    """
    sv, frames = setup.cfg.servo, setup.cfg.curvature.frames_per_pattern
    ok, traces, false_match, decoy_traces = [], [], [], []
    with ctx.phase("linking", sv.link_trials) as ph:
        for _ in range(sv.link_trials):
            r = _trial_radius(setup)
            target = _random_touch(setup, r)
            start = _random_touch(setup, r)
            res = servo_to_target(setup.toucher, coord, target, start, sv, frames)
            ok.append(res.converged)
            traces.append(_trace(res.distances, 2 * sv.max_moves + 1))
            r_decoy = _decoy_radius(setup, r)
            if r_decoy is not None:
                decoy = _random_touch(setup, r_decoy, "decoy")
                again = _random_touch(setup, r, "decoy")
                res = servo_to_target(setup.toucher, coord, decoy, again, sv, frames)
                false_match.append(res.converged)
                decoy_traces.append(_trace(res.distances, 2 * sv.max_moves + 1))
            ph.advance()
    records.servo["link_success"] = np.array(ok)
    records.servo["link_distances"] = np.array(traces)
    records.servo["link_false_match"] = np.array(false_match, dtype=bool)
    records.servo["decoy_distances"] = np.array(decoy_traces).reshape(len(false_match), -1)


def _decoy_radius(setup: Setup, radius: float) -> float | None:
    """A radius at least DECOY_CLASSES classes from ``radius`` (None if the range has none)."""
    lo, hi = setup.start_radii
    gap = (
        DECOY_CLASSES
        * (setup.cfg.radius_range[1] - setup.cfg.radius_range[0])
        / setup.cfg.curvature.n_classes
    )
    spans = [(lo, radius - gap), (radius + gap, hi)]
    spans = [(a, b) for a, b in spans if b > a]
    if not spans:
        return None
    widths = np.array([b - a for a, b in spans])
    rng = setup.streams["decoy"]
    k = int(rng.choice(len(spans), p=widths / widths.sum()))
    return float(rng.uniform(*spans[k]))


def estimate_curvature(
    setup: Setup, ctx: RunContext, records: Records, coord: CutaneoMotorCoordination
) -> None:
    """Step 4 (Fig. 15): rotate along theta until a centroid shift; 1/R from rotation per shift.

    The fit is calibrated on cones of known radius, then estimates the radii of other cones; a
    second series starts at a high force so that the rotation stops at the F/T threshold.
    """
    es = setup.cfg.estimation
    r_lo, r_hi = setup.cfg.radius_range
    lo, hi = r_lo + _ESTIMATION_MARGIN, r_hi - _ESTIMATION_MARGIN
    cal_r = np.linspace(lo, hi, es.n_calibration)
    test_r = setup.streams["estimation"].uniform(lo, hi, es.n_test)
    with ctx.phase("curvature estimation", es.n_calibration + es.n_test) as ph:
        cal = [_rotate(setup, coord, float(r), setup.cfg.contact.force_n, ph.advance) for r in cal_r]
        test = [_rotate(setup, coord, float(r), setup.cfg.contact.force_n, ph.advance) for r in test_r]
    with ctx.phase("curvature estimation at high force", es.n_calibration) as ph:
        high = [_rotate(setup, coord, float(r), es.high_force_n, ph.advance) for r in cal_r]
    fit = InverseRadiusFit().fit(cal_r, *_rotation_and_shift(cal))
    records.estimation = {
        "calibration": cal,
        "test": test,
        "high": high,
        "calibration_radius": cal_r,
        "truth": test_r,
        "estimate": fit.radius(*_rotation_and_shift(test)),
        "fit": fit.as_array(),
    }


def resense_degraded(
    setup: Setup, ctx: RunContext, records: Records, coord: CutaneoMotorCoordination, clf: CurvatureClassifier
) -> None:
    """Step 6: recorded movements and patterns sensed again through noisier or partly dead arrays.

    No relearning for Table I; the classifier is also adapted (training continues from its weights).
    Runs before the damage of step 5, on the intact coordination and classifier.
    """
    rb, n_avg = setup.cfg.robustness, setup.cfg.curvature.frames_per_pattern
    train, test = records.curvature["train"], records.curvature["test"]
    with ctx.phase("robustness", 1) as ph:
        rec = _movements(setup, setup.streams["robust"], rb.n_movements, keep_fields=True)
        rows = []
        for kind, levels in (("noise", rb.noise_levels), ("dead", rb.dead_levels)):
            for lev in levels:
                key = "noise_std" if kind == "noise" else "dead_taxel_fraction"
                deg = setup.array.another(setup.streams.fresh("sensor"), **{key: lev})
                scores = _resensed_scores(setup, deg, coord, rec)
                predicted = clf.predict(resense_still(deg, test["fields"], n_avg))
                adapted = clf.adapted(resense_still(deg, train["fields"], n_avg), train["labels"])
                predicted_adapted = adapted.predict(resense_still(deg, test["fields"], n_avg))
                rows.append((0 if kind == "noise" else 1, lev, scores, predicted, predicted_adapted))
        records.robustness = {"rows": rows}
        ph.advance()


def damage_and_readapt(
    setup: Setup, ctx: RunContext, records: Records, coord: CutaneoMotorCoordination
) -> None:
    """Step 5: dead sites, a mounting rotated by 180 degrees, a gain drift; circular reaction adapts."""
    ad, dm, tr = setup.cfg.adaptation, setup.cfg.damage, setup.cfg.training
    records.force_checks_intact = len(setup.toucher.force_checks)  # force checks before the damage
    setup.array.damage(
        dead_fraction=max(dm.dead_fraction, setup.cfg.sensor.dead_taxel_fraction),
        mount_rotation_deg=dm.remount_deg,
        gain_drift=dm.gain_drift,
    )
    with ctx.phase("damaged test set", tr.n_test) as ph:
        test = _movements(setup, setup.streams["test_damaged"], tr.n_test, ph.advance)
    with ctx.phase("re-adaptation", ad.iterations) as ph:
        curve = train_coordination(
            coord,
            setup.toucher,
            setup.streams["adaptation"],
            ad.iterations,
            test,
            setup.cfg.movement,
            setup.start_radii,
            tr.eval_every,
            ph.advance,
        )
    records.adaptation = {**curve, "weights_end": coord.weights()}


def execute(cfg: CutaneoMotorConfig, seed: int, ctx: RunContext) -> Records:
    """Run every step in order on one setup (closed at the end, also on error).

    Raises:
        ProtocolError: A step could not do its work with these settings (the line names them).
    """
    setup = build_setup(cfg, seed)
    records = Records()
    try:
        with step_failures("calibration"):
            records.series["calibration"] = calibrate_array(setup, ctx)
        with step_failures("circular reaction"):
            coord = learn_by_circular_reaction(setup, ctx, records)
        with step_failures("curvature classification"):
            clf = classify_curvature(setup, ctx, records)
        with step_failures("tactile servoing"):
            servo_to_prototypes(setup, ctx, records, coord, clf)
        with step_failures("linking"):
            link_poses(setup, ctx, records, coord)
        with step_failures("curvature estimation"):
            estimate_curvature(setup, ctx, records, coord)
        with step_failures("robustness"):
            resense_degraded(setup, ctx, records, coord, clf)
        learned = copy.deepcopy(coord) if cfg.adaptation.per_damage else None
        with step_failures("re-adaptation"):
            damage_and_readapt(setup, ctx, records, coord)
        if learned is not None:
            with step_failures("re-adaptation"):
                readapt_each_damage(setup, ctx, records, learned)
        records.force_log = np.array(setup.toucher.rig.force_log)
        records.force_checks = np.array(setup.toucher.force_checks).reshape(-1, 2)
        records.force_scale = float(setup.toucher.force_estimator.scale)
        records.force_gamma = float(setup.toucher.force_estimator.gamma)
    finally:
        setup.finger.close()
    records.features = setup.toucher.features
    records.pad_grid = (setup.finger.grid_u, setup.finger.grid_v)
    records.modulus = float(setup.array.modulus)
    records.frames += int(setup.array.frames_read)
    records.robot_time = setup.toucher.rig.robot_time
    return records


# ---------------------------------------------------------------------------------------------- parts
def _movements(
    setup: Setup,
    rng: np.random.Generator,
    n: int,
    on_step: Callable[[], None] | None = None,
    keep_fields: bool = False,
) -> dict[str, np.ndarray]:
    return collect_movements(
        setup.toucher, rng, n, setup.cfg.movement, setup.start_radii, on_step, keep_fields
    )


def _with_video(setup: Setup, ctx: RunContext, advance: Callable[[], None], every: int) -> Callable[[], None]:
    count = [0]

    def step() -> None:
        advance()
        count[0] += 1
        if ctx.video and count[0] % every == 0:
            ctx.add_frame(setup.finger.camera_frame())

    return step


def _trial_radius(setup: Setup) -> float:
    lo, hi = setup.start_radii
    return float(setup.streams["servo"].uniform(lo, hi))


def _random_touch(setup: Setup, radius: float, stream: str = "servo") -> Touch:
    """A still press at a random theta/alpha offset and force (the servo trials' starts)."""
    sv, srng = setup.cfg.servo, setup.streams[stream]
    th, al = srng.uniform(-1, 1, size=2) * math.radians(sv.start_angle_deg)
    force = float(srng.uniform(sv.start_force_min_n, sv.start_force_max_n))
    return setup.toucher.start(radius, float(th), float(al), force, setup.cfg.curvature.frames_per_pattern)


def _trace(distances: list[float], max_moves: int) -> np.ndarray:
    trace = np.full(max_moves + 1, np.nan)
    trace[: len(distances)] = distances
    return trace


def _rotate(
    setup: Setup, coord: CutaneoMotorCoordination, radius: float, force: float, advance: Callable[[], None]
) -> RotationResult:
    start = setup.toucher.start(radius, 0.0, 0.0, force)
    out = rotate_until_shift(setup.toucher, coord, start, setup.cfg.estimation)
    advance()
    return out


def _rotation_and_shift(results: list[RotationResult]) -> tuple[np.ndarray, np.ndarray]:
    return np.array([m.rotation for m in results]), np.array([m.shift for m in results])


def _resensed_scores(
    setup: Setup, array: TactileArray, coord: CutaneoMotorCoordination, rec: dict[str, np.ndarray]
) -> dict[str, np.ndarray]:
    """Table I for recorded movements sensed again through ``array``; no contact = undetermined."""
    n, feats = setup.cfg.movement.frames_per_reading, setup.toucher.features
    change = resensed_changes(array, feats, rec["field_before"], rec["field_after"], frames=n)
    est = np.zeros_like(rec["teacher"])
    ok = np.all(np.isfinite(change), axis=1)
    if np.any(ok):
        est[ok] = coord.directions(change[ok])
    return direction_scores(est, rec["teacher"])
