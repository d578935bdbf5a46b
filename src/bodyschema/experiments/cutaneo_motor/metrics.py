"""Metrics and series of the cutaneo-motor experiment, from the protocol's records.

``metrics`` hold the numbers beside the paper's (Table I, classification, servoing, linking, the
active estimate) and our own checks (re-adaptation, force consistency, calibration); ``series`` hold
what the figures draw (``bodyschema.plots.cutaneo_motor``).  Graded numbers come from ``grading.py``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bodyschema.experiments.cutaneo_motor import grading
from bodyschema.experiments.cutaneo_motor.config import CutaneoMotorConfig
from bodyschema.experiments.cutaneo_motor.damage import readaptation_movements
from bodyschema.experiments.cutaneo_motor.records import Records
from bodyschema.models.feature_maps import (
    DOFS,
    direction_scores,
    direction_scores_where,
    uncertain_over_wrong,
)
from bodyschema.perception.tactile_force import relative_errors
from bodyschema.results import RunResult
from bodyschema.sensors.tactile_array import FRAME_RATE_HZ

__all__ = ["result", "by_dof", "ROBUSTNESS_COLUMNS"]

# a change is resolvable when its noise-free size is at least this many noise floors
RESOLVABLE_FLOORS = 2.0

ROBUSTNESS_COLUMNS = (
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
)


def by_dof(values: np.ndarray) -> dict[str, float]:
    """A (3,) array in DOFS order (alpha, theta, z) as ``{"z", "theta", "alpha"}``."""
    order = {name: k for k, name in enumerate(DOFS)}
    return {dof: float(values[order[dof]]) for dof in ("z", "theta", "alpha")}


def result(cfg: CutaneoMotorConfig, seed: int, rec: Records) -> RunResult:
    """The run's :class:`RunResult` (config and timings are filled in by the runner)."""
    metrics: dict[str, Any] = {}
    series: dict[str, Any] = dict(rec.series)
    correct_before = _table1(rec, metrics, series)
    _curvature(cfg, rec, metrics, series)
    _servo(cfg, rec, metrics, series)
    _estimation(rec, metrics, series)
    _robustness(rec, series)
    _adaptation(cfg, rec, correct_before, metrics, series)
    _force(rec, metrics, series)
    metrics["foundation_modulus_pa_per_m"] = rec.modulus
    metrics["calibration_modulus_error"] = grading.calibration_error(rec.modulus, cfg.finger.pad.modulus)
    metrics["frames"] = rec.frames
    metrics["robot_time_per_movement_s"] = float(cfg.finger.settle_s + 1.0 / FRAME_RATE_HZ)
    order = ["calibration", "weights_before", "learning_curve", "weights_after", "table1", "curvature"]
    order += ["servo", "estimation", "robustness", "adaptation", "force"]
    order += ["per_damage"] if "per_damage" in series else []
    return RunResult(
        experiment="cutaneo-motor",
        seed=seed,
        config={},
        metrics=metrics,
        series={k: series[k] for k in order},
        sim_time_s=rec.robot_time,
    )


def _table1(rec: Records, metrics: dict[str, Any], series: dict[str, Any]) -> np.ndarray:
    """Table I on fresh movements; returns the correct rates (alpha, theta, z) re-adaptation aims at."""
    t1 = rec.table1
    sc = direction_scores(t1["estimate"], t1["teacher"])
    metrics["direction_correct"] = by_dof(sc["correct"])
    metrics["direction_uncertain"] = by_dof(sc["uncertain"])
    metrics["direction_wrong"] = by_dof(sc["wrong"])
    series["table1"] = dict(t1)
    if rec.table1_fields is not None and rec.sensor_intact is not None and rec.features is not None:
        _resolvable(rec, metrics, series["table1"])
    return sc["correct"]


def _resolvable(rec: Records, metrics: dict[str, Any], table1: dict[str, Any]) -> None:
    """Table I over the changes the sensor can resolve, and the smallest fifth's uncertain/wrong ratio.

    A change is resolvable for a degree of freedom when its noise-free size is at least twice the
    sensor's noise floor of that pathway's feature (``grading.noise_free_changes``, ``noise_floor``).
    """
    t1 = rec.table1
    assert rec.table1_fields is not None and rec.sensor_intact is not None and rec.features is not None
    ideal = grading.noise_free_changes(rec.sensor_intact, rec.features, *rec.table1_fields)
    floor = grading.noise_floor(t1["change"], ideal)
    mag = np.abs(ideal)
    with np.errstate(invalid="ignore"):
        resolvable = mag >= RESOLVABLE_FLOORS * floor
    rs = direction_scores_where(t1["estimate"], t1["teacher"], resolvable)
    metrics["direction_correct_resolvable"] = by_dof(rs["correct"])
    metrics["direction_uncertain_resolvable"] = by_dof(rs["uncertain"])
    metrics["direction_wrong_resolvable"] = by_dof(rs["wrong"])
    metrics["resolvable_fraction"] = by_dof(rs["count"] / len(mag))
    small = uncertain_over_wrong(t1["estimate"], t1["teacher"], mag)
    metrics["uncertain_over_wrong_small"] = by_dof(small["ratio"])
    table1.update(noise_free_change=ideal, noise_floor=floor, resolvable=resolvable)


def _curvature(
    cfg: CutaneoMotorConfig, rec: Records, metrics: dict[str, Any], series: dict[str, Any]
) -> None:
    cv = rec.curvature
    metrics["curvature_accuracy"] = grading.curvature_accuracy(cv)
    if "predicted_single" in cv:
        metrics["curvature_accuracy_single_frame"] = grading.accuracy(
            cv["predicted_single"], cv["test"]["labels"]
        )
    metrics["classifier_initialisations"] = cv["attempts"]
    if rec.pad_grid is not None and "forces" in cv["test"]:
        pad = cfg.finger.pad
        grid_u, grid_v = rec.pad_grid
        metrics["contact_model_error"] = grading.contact_model_errors(
            cv["test"], grid_u, grid_v, pad.modulus, (pad.radius_x, pad.radius_y)
        )
    series["curvature"] = {
        "radii": cv["test"]["radii"],
        "labels": cv["test"]["labels"],
        "predicted": cv["predicted"],
        "example_patterns": cv["train"]["patterns"][:: cfg.curvature.train_per_class],
    }


def _servo(cfg: CutaneoMotorConfig, rec: Records, metrics: dict[str, Any], series: dict[str, Any]) -> None:
    sv = rec.servo
    grades = grading.servo_grades(sv, *cfg.radius_range, cfg.curvature.n_classes)
    # the paper's servo (Fig. 14) is tactile only; the wrist force loop's rounds are reported apart
    metrics["servo_success_rate"] = float(np.mean(grades["success_tactile_only"]))
    metrics["servo_success_force_assisted"] = float(np.mean(grades["success"]))
    metrics["linking_success_rate"] = float(np.mean(sv["link_success"]))
    fm = sv.get("link_false_match", np.zeros(0, dtype=bool))
    metrics["linking_false_match_rate"] = float(np.mean(fm)) if len(fm) else None
    series["servo"] = {
        **grades,
        "converged": sv["converged"],
        "moves": sv["moves"],
        "distances": sv["distances"],
        "link_success": sv["link_success"],
        "link_false_match": sv.get("link_false_match", np.zeros(0, dtype=bool)),
        "link_distances": sv["link_distances"],
        "decoy_distances": sv.get("decoy_distances", np.zeros((0, 0))),
        "prototypes": sv["prototypes"],
    }
    metrics["servo_classification_before"] = float(np.mean(grades["success_before"]))
    metrics["servo_success_tactile_only"] = float(np.mean(grades["success_tactile_only"]))


def _estimation(rec: Records, metrics: dict[str, Any], series: dict[str, Any]) -> None:
    es = rec.estimation
    both = es["calibration"] + es["test"]
    metrics["curvature_estimate_error_mm"] = grading.estimate_error_mm(es["estimate"], es["truth"])
    series["estimation"] = {
        "radius": np.concatenate([es["calibration_radius"], es["truth"]]),
        "rotation_deg": np.degrees([abs(m.rotation) for m in both]),
        "shift_mm": np.array([abs(m.shift) * 1e3 for m in both]),
        "by_force": np.array([m.by_force for m in both]),
        "force": np.array([m.force for m in both]),
        "is_calibration": np.array([True] * len(es["calibration"]) + [False] * len(es["test"])),
        "high_force_rotation_deg": np.degrees([abs(m.rotation) for m in es["high"]]),
        "high_force_by_force": np.array([m.by_force for m in es["high"]]),
        "high_force_radius": es["calibration_radius"],
        "estimate": es["estimate"],
        "truth": es["truth"],
        "fit": es["fit"],
    }


def _robustness(rec: Records, series: dict[str, Any]) -> None:
    rows = rec.robustness["rows"]
    accs = grading.robustness_accuracies(rows, rec.curvature["test"]["labels"])
    table = [
        [kind, lev, *s["correct"], *s["wrong"], acc, acc2]
        for (kind, lev, s, _, _), (acc, acc2) in zip(rows, accs, strict=True)
    ]
    series["robustness"] = {"rows": np.array(table), "columns": np.array(ROBUSTNESS_COLUMNS)}


def _adaptation(
    cfg: CutaneoMotorConfig,
    rec: Records,
    correct_before: np.ndarray,
    metrics: dict[str, Any],
    series: dict[str, Any],
) -> None:
    """Movements until every degree of freedom is back to ``recovery_fraction`` of its Table I rate."""
    ad = rec.adaptation
    before = correct_before
    corr = 1.0 - ad["errors"]
    recovered = np.all(corr >= cfg.adaptation.recovery_fraction * before, axis=1)
    idx = np.flatnonzero(recovered)
    metrics["readaptation_iterations"] = int(ad["iteration"][idx[0]]) if idx.size else None
    metrics["damaged_correct_at_start"] = by_dof(corr[0])
    metrics["damaged_correct_at_end"] = by_dof(corr[-1])
    series["adaptation"] = ad
    if rec.per_damage:
        moves = readaptation_movements(rec.per_damage, cfg.adaptation.recovery_fraction)
        metrics["readaptation_movements"] = moves
        series["per_damage"] = rec.per_damage


def _force(rec: Records, metrics: dict[str, Any], series: dict[str, Any]) -> None:
    """Two force checks against the F/T sensor's readings.

    ``force_consistency_error``: the elastic-foundation pressure integral over every frame, a
    regression check of the contact's feedback loop (true by construction: the contact stiffness is
    set from that integral).  ``force_estimate_error``: the force estimated from the 256 site
    readings after the whole sensor model, calibrated on one cone, over every later touch of the
    intact sensor; this one can fail (median and 90th percentile of the relative error), and after
    the damage of step 5 it does (``force_estimate_error_damaged``: the gain drift and dead sites).
    """
    fl = rec.force_log
    rel = np.abs(fl[:, 1] - fl[:, 0]) / fl[:, 0]
    metrics["force_consistency_error"] = float(np.median(rel))
    metrics["force_consistency_error_p90"] = float(np.percentile(rel, 90))
    metrics["force_consistency_error_max"] = float(np.max(rel))
    step = max(1, len(fl) // 2000)
    series["force"] = {"force_ft": fl[::step, 0], "force_ef": fl[::step, 1]}
    fc = rec.force_checks
    if len(fc) and np.isfinite(rec.force_scale):
        cut = len(fc) if rec.force_checks_intact is None else rec.force_checks_intact
        err = relative_errors(rec.force_scale * fc[:, 1] ** rec.force_gamma, fc[:, 0])
        metrics["force_estimate_error"] = float(np.median(err[:cut]))
        metrics["force_estimate_error_p90"] = float(np.percentile(err[:cut], 90))
        if cut < len(fc):  # after the damage: the check sees the gain drift and the dead sites
            metrics["force_estimate_error_damaged"] = float(np.median(err[cut:]))
        step_c = max(1, len(fc) // 2000)
        series["force"].update(
            check_ft=fc[::step_c, 0],
            check_array=rec.force_scale * fc[::step_c, 1] ** rec.force_gamma,
            check_damaged=np.arange(len(fc))[::step_c] >= cut,
        )
