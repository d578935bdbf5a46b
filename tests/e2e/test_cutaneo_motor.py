"""End-to-end `cutaneo-motor` run with the --quick preset: metrics, figures, config keys."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from bodyschema.config import apply_overrides
from bodyschema.errors import ConfigError
from bodyschema.experiments import registry
from bodyschema.runs import execute


@pytest.fixture(scope="module")
def quick_exec(tmp_path_factory: pytest.TempPathFactory) -> tuple[Any, Path]:
    out = tmp_path_factory.mktemp("cutaneo")
    return execute("cutaneo-motor", 0, quick=True, out=out)


@pytest.fixture(scope="module")
def quick_run(quick_exec: tuple[Any, Path]) -> tuple[dict, Path]:
    folder = quick_exec[1]
    return json.loads((folder / "metrics.json").read_text()), folder


def test_registered_with_the_paper_values() -> None:
    """The experiment is registered and sets Table I's values beside ours."""
    spec = registry.get("cutaneo-motor")
    assert spec.paper["direction_correct"] == {"z": 0.82, "theta": 0.94, "alpha": 0.96}
    assert spec.paper["servo_success_rate"] == 0.74
    keys = {c.key for c in spec.comparisons}
    assert {"direction_wrong.z", "curvature_accuracy", "linking_success_rate"} <= keys


def test_quick_run_writes_every_metric(quick_run: tuple[dict, Path]) -> None:
    """metrics.json holds every key of the issue, with values in range, and the paper's beside them."""
    doc, _ = quick_run
    m = doc["metrics"]
    table1 = ("direction_correct", "direction_uncertain", "direction_wrong")
    for key in table1 + tuple(f"{k}_resolvable" for k in table1) + ("uncertain_over_wrong_small",):
        assert set(m[key]) == {"z", "theta", "alpha"}
        assert all(0.0 <= v <= 1.0 for v in m[key].values()) or key == "uncertain_over_wrong_small"
    for dof in ("z", "theta", "alpha"):
        total = m["direction_correct"][dof] + m["direction_wrong"][dof] + m["direction_uncertain"][dof]
        assert total == pytest.approx(1.0)
    for key in (
        "curvature_accuracy",
        "curvature_accuracy_single_frame",
        "servo_success_rate",
        "servo_success_force_assisted",
        "linking_success_rate",
        "linking_false_match_rate",
    ):
        assert 0.0 <= m[key] <= 1.0
    assert m["servo_success_rate"] == m["servo_success_tactile_only"]  # the paper's servo: touch alone
    assert m["curvature_estimate_error_mm"] >= 0
    # the elastic-foundation contact: the array's pressure integral follows the F/T sensor, and the
    # calibration against that sensor finds the pad's own modulus
    # (a regression check of the contact's loop, true by construction: not a headline)
    assert 0.0 <= m["force_consistency_error"] < 0.02 and m["force_consistency_error_p90"] < 0.05
    # the check that can fail: the force from the 256 sites, calibrated on one cone, against the
    # F/T sensor on every later touch; after the damage it fails, as it should
    assert m["force_estimate_error"] < 0.05 and m["force_estimate_error_p90"] < 0.2
    assert m["force_estimate_error_damaged"] > 0.15
    # the pad's contact against the thin-layer (Winkler) formulas: width and peak pressure
    assert m["contact_model_error"]["width"] < 0.05 and m["contact_model_error"]["peak_pressure"] < 0.05
    assert m["calibration_modulus_error"] < 0.02
    assert "readaptation_iterations" in m
    assert doc["sim_time_s"] > 0 and doc["wall_time_s"] > 0
    assert doc["paper"]["direction_correct"]["z"] == 0.82


def test_quick_run_learns_the_rotations(quick_run: tuple[dict, Path]) -> None:
    """Even 500 movements from zero teach theta and alpha: above 85 % correct on the changes the sensor
    resolves, no more than 2 % wrong over all, and fewer wrong than undetermined on the smallest fifth."""
    m = quick_run[0]["metrics"]
    for dof in ("theta", "alpha"):
        assert m["direction_correct_resolvable"][dof] > 0.85
        assert m["direction_correct_resolvable"][dof] >= m["direction_correct"][dof]
        assert m["direction_wrong"][dof] <= 0.02
    for dof in ("z", "theta", "alpha"):
        assert m["uncertain_over_wrong_small"][dof] > 1
        assert 0.2 < m["resolvable_fraction"][dof] <= 1


def test_quick_run_draws_the_figures(quick_run: tuple[dict, Path]) -> None:
    """Figs. 6, 11, 13, 14, 15, Table I and its threshold trade-off, adaptation, robustness and the
    re-adaptation per damage are drawn from the saved run."""
    figs = {p.name for p in (quick_run[1] / "figures").glob("*.png")}
    expected = {
        "fig06_motor_maps.png",
        "fig11_learning_curve.png",
        "table1.png",
        "table1_threshold.png",
        "fig13_errors_vs_change.png",
        "fig14_servoing.png",
        "fig15_curvature_estimation.png",
        "adaptation.png",
        "robustness.png",
        "readaptation_per_damage.png",
        "rewiring_connectivity.png",
    }
    assert expected <= figs


def test_issue_config_keys_exist_and_bad_values_fail() -> None:
    """sensor.noise_std, sensor.dead_taxel_fraction, training.iterations, contact.force_n exist;
    a force above the 20 N range or an unknown key is a ConfigError naming the key; the pad's
    contact model is the fingertip's own setting (finger.pad.contact)."""
    cls = registry.get("cutaneo-motor").config_cls
    cfg = apply_overrides(
        cls(),
        {
            "sensor.noise_std": 0.02,
            "sensor.dead_taxel_fraction": 0.1,
            "training.iterations": 10,
            "contact.force_n": 10.0,
        },
    )
    assert cfg.contact.force_n == 10.0 and cfg.sensor.noise_std == 0.02
    with pytest.raises(ConfigError, match="contact.force_n"):
        apply_overrides(cls(), ["contact.force_n=25"])
    with pytest.raises(ConfigError, match="did you mean"):
        apply_overrides(cls(), ["sensor.noise=0.1"])
    issue_keys = {
        "movement.angle_min_deg": 0.0,
        "movement.angle_max_deg": 2.0,
        "movement.z_min_mm": 0.0,
        "movement.z_max_mm": 0.3,
        "sensor.crosstalk": 0.01,
        "sensor.hysteresis": 0.05,
        "ft.noise_std_n": 0.1,
        "pose.repeatability_mm": 0.05,
        "damage.remount_deg": 90.0,
    }
    assert apply_overrides(cls(), issue_keys).damage.remount_deg == 90.0
    with pytest.raises(ConfigError, match="adaptation.mount_rotation_deg"):  # one name for the remount
        apply_overrides(cls(), ["adaptation.mount_rotation_deg=90"])
    assert apply_overrides(cls(), ["finger.pad.contact=point"]).finger.pad.contact == "point"
    with pytest.raises(ConfigError, match="finger.pad.contact"):
        apply_overrides(cls(), ["finger.pad.contact=rigid"])


def test_the_two_moduli_are_named_apart() -> None:
    """The pad's true modulus and the array's nominal one (before calibration) are two settings with
    two owners; the nominal one is deliberately lower, so calibration has an error to find."""
    cfg = registry.get("cutaneo-motor").config_cls()
    assert cfg.sensor.nominal_modulus < cfg.finger.pad.modulus
    with pytest.raises(ConfigError, match="did you mean"):
        apply_overrides(cfg, ["sensor.foundation_modulu=1e8"])


def test_cli_rejects_a_bad_key_with_exit_code_2(tmp_path: Path) -> None:
    """`bodyschema run cutaneo-motor --set sensor.noise=1` exits 2 with one line."""
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "bodyschema",
            "run",
            "cutaneo-motor",
            "--set",
            "sensor.noise=1",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert "sensor.noise" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_each_damage_readapts_with_rewiring_maps(quick_exec: tuple[Any, Path]) -> None:
    """Step 7 (adaptation.per_damage, on by default): each damage alone, the connectivity recorded
    before and after; after a 90 degree remount F^y gains weight on alpha and F^x on theta (the maps
    rewire); each curve is measured against its own rate before the damage on the same movements."""
    result, folder = quick_exec
    moves = result.metrics["readaptation_movements"]
    assert set(moves) == {"dead_sites", "remount_180", "remount_90", "gain_drift"}
    r90 = result.series["per_damage"]["remount_90"]
    before, after = (np.asarray(r90[k]) for k in ("connectivity_before", "connectivity_after"))
    assert after[0, 1] > before[0, 1] + 0.05 and after[1, 0] > before[1, 0] + 0.05
    assert (folder / "figures" / "rewiring_connectivity.png").is_file()
    assert (folder / "figures" / "readaptation_per_damage.png").is_file()
    # servo traces hold the servo and its refinement (a start and max_moves moves each; linking also
    # the still press): sized for it, so a servo that refines cannot overflow them
    sv, moves_max = result.series["servo"], 15
    assert np.asarray(sv["distances"]).shape[1] == 2 * moves_max + 1
    assert (
        np.asarray(sv["link_distances"]).shape[1]
        == np.asarray(sv["decoy_distances"]).shape[1]
        == 2 * moves_max + 2
    )
    for kind in moves:
        before = np.asarray(result.series["per_damage"][kind]["correct_before"])
        assert before.shape == (3,) and np.all(before > 0.5)
    # the intact coordination reads the dead-site and gain-drift arrays well from the first movement
    assert moves["dead_sites"] is not None and moves["remount_180"] != 0
