"""End-to-end tests of the tool-use experiment on its --quick preset."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from bodyschema.behaviour import effectors
from bodyschema.behaviour.workspace import zones
from bodyschema.cli import main
from bodyschema.embodiments import planar_arm
from bodyschema.embodiments.planar_arm import PlanarArm
from bodyschema.experiments.tool_use import protocol
from bodyschema.experiments.tool_use.config import ToolUseConfig
from bodyschema.experiments.tool_use.grading import Witness, jc_theory
from bodyschema.experiments.tool_use.rig import Rig
from bodyschema.models import kinematics
from bodyschema.perception.tracking import MarkerTracks
from bodyschema.results import load_run
from bodyschema.runs import execute

REQUIRED = {
    "stick_incorporated",
    "incorporation_sim_time_s",
    "recall_correlation",
    "jc_learned",
    "jc_theory",
    "jc_relative_error",
    "hand_reach_success_rate",
    "tool_reach_success_rate",
    "tip_reach_success_rate",
    "incorporation_tip_precision",
    "reach_decision_accuracy",
    "decoy_rejection_rate",
    "vision_error_mm",
}


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    out = tmp_path_factory.mktemp("tool-use")
    code = main(["run", "tool-use", "--quick", "--seed", "0", "--out", str(out)])
    assert code == 0
    folder = next(out.glob("tool-use/**/seed-0"))  # the run's folder, whatever the config label
    return json.loads((folder / "metrics.json").read_text()), folder


def test_quick_run_writes_every_metric_and_figure(quick_run: tuple[dict, Path]) -> None:
    """The run writes the issue's metric keys, the paper's values beside them, and the figures."""
    doc, folder = quick_run
    assert REQUIRED <= set(doc["metrics"])
    assert doc["sim_time_s"] > 0 and doc["wall_time_s"] > 0
    names = {p.name for p in (folder / "figures").glob("*.png")}
    assert {
        "fig11_visuotactile_patterns.png",
        "fig12_recall.png",
        "fig13_jacobian.png",
        "fig15_tool_reaching.png",
        "timing_control.png",
    } <= names


def test_quick_run_incorporates_the_stick_by_timing(quick_run: tuple[dict, Path]) -> None:
    """With the robot's own timing the stick tip's hit is rationalized and the stick incorporated."""
    m = quick_run[0]["metrics"]
    assert m["stick_incorporated"] is True
    assert 0 < m["incorporation_sim_time_s"] <= 60
    assert m["recall_correlation"] >= 0.6  # r_min; two bare-hand targets average the recalled d (~0.66)
    assert m["vision_error_mm"] <= 3.0
    # the hits the robot took as tip hits touched with the stick's last centimetre (MuJoCo's contacts)
    assert m["incorporating_hit_at_tip"] is True and m["incorporation_tip_precision"] >= 0.95


def test_quick_run_learns_jc_and_reaches_with_the_stick(quick_run: tuple[dict, Path]) -> None:
    """The learned J_c agrees with J_h^-1 J_s, and the robot reaches with the stick what the hand cannot."""
    m = quick_run[0]["metrics"]
    assert m["jc_relative_error"] <= 0.03
    assert m["tool_reach_success_rate"] >= 0.9 and m["reach_decision_accuracy"] >= 0.9
    assert m["tip_reach_success_rate"] >= 0.9  # with the tip, not the shaft


def test_jc_theory_follows_stick_length(quick_run: tuple[dict, Path]) -> None:
    """J_c theory is [[1, 0], [k-1, k]] with k = (l2 + stick) / l2 for the configured stick."""
    doc = quick_run[0]
    l2, stick = doc["config"]["arm"]["l2"], doc["config"]["tool"]["length"]
    k = (l2 + stick) / l2
    assert np.allclose(doc["metrics"]["jc_theory"], [[1, 0], [k - 1, k]])
    assert np.allclose(kinematics.theoretical_jc(l2, stick), [[1, 0], [k - 1, k]])


def test_series_hold_the_figure_data(quick_run: tuple[dict, Path]) -> None:
    """series.h5 keeps the bare-hand patterns (Fig. 11) with a touch in each, and the delay sweep."""
    run = load_run(quick_run[1])
    fig11 = run.series["fig11"]
    assert fig11, "no bare-hand pattern stored"
    for pat in fig11.values():
        assert pat["touch"].any() and np.nanmin(pat["d"]) < 0.04
    assert len(run.series["delay_sweep"]["delay_s"]) == len(run.series["delay_sweep"]["incorporation_rate"])


def test_touch_delayed_behind_vision_is_not_incorporated(tmp_path: Path) -> None:
    """The paper's claim: with touch 1.5 s late against vision, no hit extends the body schema."""
    result, _ = execute(
        "tool-use",
        1,
        ["timing.visuotactile_delay_s=1.5", "protocol.swing_max_s=30", "protocol.delay_sweep_s=[1.5]"],
        quick=True,
        out=tmp_path,
        figures=False,
    )
    m = result.metrics
    assert m["stick_incorporated"] is False
    assert m["swing_hits_judged"] >= 1, "the arm never hit the target: the test would prove nothing"
    assert m["jc_learned"] is None and m["tool_reach_success_rate"] == 0.0


@pytest.mark.parametrize(
    "override",
    [
        "tool.length=0",
        "tool.length=-0.1",
        "arm.shoulder_limits_deg=[-90,210]",
        "arm.stick_length=0.2",
        "timing.visuotactile_delay_s=-1",
        "tool.lenght=0.1",
    ],
)
def test_bad_config_exits_2_with_one_line(
    override: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A stick length <= 0, a joint limit outside the servo range, an unknown key: one line, exit 2."""
    code = main(["run", "tool-use", "--quick", "--set", override, "--out", str(tmp_path)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "Traceback" not in err
    assert not any(tmp_path.iterdir())


def test_non_finite_sensor_stream_names_step_and_sensor(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """A NaN in a sensor stream stops the run with one line naming the sensor and the step (exit 2)."""
    original = planar_arm.PlanarArm.step

    def corrupt(self: planar_arm.PlanarArm, n: int = 1) -> None:
        if self.time > 3.0:
            self.data.qpos[0] = np.nan  # a diverged simulation / a broken encoder
        original(self, n)

    monkeypatch.setattr(planar_arm.PlanarArm, "step", corrupt)
    monkeypatch.chdir(tmp_path)  # MuJoCo logs its warning to ./MUJOCO_LOG.TXT
    code = main(["run", "tool-use", "--quick", "--out", str(tmp_path)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "joint_positions" in err and "step" in err


def test_a_setting_that_keeps_the_hand_from_touching_names_the_step_and_settings(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Bare-hand targets beyond the arm: hand learning fails in one line naming the settings, exit 2."""
    over = "protocol.hand_target_rho=[0.5,0.6]"
    code = main(["run", "tool-use", "--quick", "--set", over, "--out", str(tmp_path)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "Traceback" not in err
    assert "hand learning: no bare-hand reach touched the target" in err and "protocol.hand_target_rho" in err


@pytest.mark.parametrize(("rho", "zone"), [(0.19, "hand"), (0.21, "stick"), (0.31, "stick"), (0.335, "none")])
def test_a_rendered_target_1cm_from_a_zone_boundary_is_decided_right(rho: float, zone: str) -> None:
    """Targets 1 cm inside and outside the hand's reach (0.20 m) and the stick's (0.32 m), seen by the
    run's camera (the lit scene, lens distortion calibrated from the board, sensor noise, 30 ms exposure,
    Kalman tracks) and decided by internal simulation (the true J_c for the stick), get their true
    zone: the run's >= 0.98 beyond 1 cm, asked where it is hardest."""
    cfg = ToolUseConfig()
    arm_cfg = cfg.arm.replace(stick_length=cfg.tool.length)
    with PlanarArm(arm_cfg, lens=cfg.camera, rng=np.random.default_rng(0)) as body:
        arm = Witness(body)
        z = zones(arm_cfg.l1, arm_cfg.l2, cfg.tool.length, elbow_max_deg=arm_cfg.elbow_limits_deg[1])
        tracker = MarkerTracks(
            protocol.calibrate(arm, cfg.camera.lens_calibration), lambda: arm.time, cfg.tracking
        )
        rig = Rig(arm, tracker, cfg, z)
        stick = effectors.tool_effector(arm_cfg.l1, arm_cfg.l2, jc_theory(arm_cfg.l2, cfg.tool.length))
        target = rho * np.array([np.cos(np.radians(100)), np.sin(np.radians(100))])
        trial = protocol._test_reach(rig, target, zone, stick)
    assert trial.seen and trial.choice == zone


def test_quick_run_studies_the_bent_stick_and_the_rake(quick_run: tuple[dict, Path]) -> None:
    """One default run reports every tool: each incorporated by timing and never by touch >= 0.5 s
    late, its J_c learned (the bent stick's posture-dependent J_c well within the constant
    perceptron's error), and a figure each."""
    doc, folder = quick_run
    m = doc["metrics"]
    assert m["tools_studied"] == ["straight", "bent", "rake"]
    for shape in m["tools_studied"]:
        assert m["stick_incorporated_by_tool"][shape] is True
        assert m["incorporation_tip_precision_by_tool"][shape] >= 0.95
        assert m["late_touch_hits_judged_by_tool"][shape] >= 1, "no late hit judged: the check proves nothing"
        assert m["late_touch_incorporated_by_tool"][shape] == 0
        assert m["tool_test_targets_by_tool"][shape] >= 1
    assert m["jc_relative_error_by_tool"]["bent"] < 0.5 * m["jc_constant_relative_error_by_tool"]["bent"]
    names = {p.name for p in (folder / "figures").glob("*.png")}
    assert {"tool_straight.png", "tool_bent.png", "tool_rake.png"} <= names
