"""Tests of the tool-use experiment's grading: ground truth is read there only, and only grades."""

from __future__ import annotations

import ast
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from bodyschema.behaviour.recording import run_commands
from bodyschema.behaviour.workspace import reach_zone
from bodyschema.config import apply_overrides
from bodyschema.embodiments.planar_arm_tools import end_axis_turn, tool_end_offset
from bodyschema.experiments.tool_use import grading
from bodyschema.experiments.tool_use.config import ToolUseConfig
from bodyschema.models import kinematics

SRC = Path(__file__).resolve().parents[3] / "src" / "bodyschema"
TRUTH_READINGS = {"true_positions", "contact_events", "segmentation", "true_jacobians"}


def _attributes(path: Path) -> set[str]:
    return {n.attr for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Attribute)}


TOOL_USE_LIBRARY = [
    f"{layer}/{m}.py"
    for layer, names in (
        ("behaviour", "babbling calibration effectors hit_judge paths poking profiles reaching recording"),
        ("behaviour", "workspace"),
        ("perception", "approach markers"),
        ("models", "coding gating_network jacobian_learner kinematics nonmonotone_network"),
        ("models", "rationalization visuotactile_memory posture_jacobian"),
        ("sensors", "delay touch"),
    )
    for m in names.split()
]


def test_only_grading_reads_the_simulators_truth():
    """No module the tool-use robot runs on (its protocol, metrics, behaviours, perception, models,
    sensors) reads true positions, contacts or segmentation: only grading.py does."""
    files = sorted((SRC / "experiments" / "tool_use").glob("*.py")) + [SRC / f for f in TOOL_USE_LIBRARY]
    readers = [p.relative_to(SRC).as_posix() for p in files if _attributes(p) & TRUTH_READINGS]
    assert readers == ["experiments/tool_use/grading.py"]


class _Body:
    """A body whose truth is its step count, with a contact on every third step."""

    def __init__(self) -> None:
        self.k, self.time, self.joint_limits = 0, 0.0, np.zeros((2, 2))

    def move(self, cmd, duration_s):
        self.k += 1
        self.time = round(self.time + duration_s, 10)

    def true_positions(self):
        return {"hand": np.array([self.k, 0.0]), "stick_tip": np.array([self.k, 1.0]), "target": np.zeros(2)}

    @property
    def contact_events(self):
        if self.k % 3:
            return []
        return [
            SimpleNamespace(geom="forearm_link", peak_normal_n=0.1, position=np.array([0.05, 0.0])),
            SimpleNamespace(geom="stick", peak_normal_n=1.0, position=np.array([0.2, 0.004])),
        ]

    def joint_angles(self):
        return np.zeros(2)

    measured_joint_angles = joint_angles

    def palm_switches(self):
        return np.zeros(2, bool)

    def switch_forces(self):
        return np.zeros(2)


def test_witness_aligns_a_record_with_its_moves():
    """The witness's truth for a record is that of the record's own steps, contact geom the hardest
    pressing one; a record added after further moves is a bug and raises."""
    witness = grading.Witness(_Body())
    run_commands(witness, [np.zeros(2)] * 4, control_dt=0.05)
    rec = run_commands(witness, [np.zeros(2)] * 5, control_dt=0.05)
    truth = witness.grade(rec)
    assert np.array_equal(truth.t, rec["t"])
    assert truth.positions["hand"][:, 0].tolist() == [5, 6, 7, 8, 9]
    assert truth.contact_geom.tolist() == ["", "stick", "", "", "stick"]
    # the stick's own contact point is noted where it touched, NaN elsewhere (not the forearm's)
    assert np.array_equal(np.isfinite(truth.stick_contact[:, 0]), [False, True, False, False, True])
    assert truth.stick_contact[1].tolist() == [0.2, 0.004]
    stale = run_commands(witness, [np.zeros(2)] * 2, control_dt=0.05)
    run_commands(witness, [np.zeros(2)], control_dt=0.05)
    with pytest.raises(AssertionError):
        witness.grade(stale)


def test_vision_errors_skip_unseen_markers():
    """Errors are kept per record and marker, NaN vision (no tracker) left out."""
    witness = grading.Witness(_Body())
    rec = run_commands(witness, [np.zeros(2)] * 3, control_dt=0.05)
    witness.grade(rec)
    assert len(witness.vision_errors()) == 0
    rec = run_commands(witness, [np.zeros(2)] * 2, control_dt=0.05)
    rec["vision"]["hand"] = np.array([[4.0, 0.0], [5.0, 3.0]])  # truth: (4, 0), (5, 0)
    witness.grade(rec)
    assert witness.vision_errors().tolist() == [0.0, 3.0]


def _truth(geoms, contact_x=None):
    """A stick along +x from the hand point (0, 0) to its end (0.22, 0); stick contacts at ``contact_x``."""
    n = len(geoms)
    tip = np.tile([0.22, 0.0], (n, 1))
    xs = np.full(n, np.nan) if contact_x is None else np.asarray(contact_x, float)
    on_stick = np.isin(np.asarray(geoms, dtype=str), grading.STICK_GEOMS)
    contact = np.where(on_stick[:, None], np.c_[xs, np.full(n, 0.004)], np.nan)
    return grading.Truth(
        t=np.arange(n) * 0.05,
        positions={"hand": np.zeros((n, 2)), "stick_tip": tip, "target": np.zeros((n, 2))},
        contact_geom=np.asarray(geoms, dtype=str),
        stick_contact=contact,
    )


def test_tip_hit_needs_a_stick_contact_on_its_last_centimetre():
    """A hit is at the tip only if MuJoCo's stick contact point, within the window before the onset,
    lies at most tol behind the stick's end along the stick; a shaft contact 2 cm back, a link contact
    or a contact before the window is not."""
    at_end = [np.nan, np.nan, 0.215, 0.222, np.nan]  # 5 mm behind the end, then on the end cap
    stick = ["", "", "stick", "stick", ""]
    assert grading.tip_hit(_truth(stick, at_end), onset=3, tol_m=0.01)
    assert not grading.tip_hit(_truth(stick, [0.20] * 5), onset=3, tol_m=0.01)  # shaft, 2 cm back
    assert grading.tip_hit(_truth(stick, [0.20] * 5), onset=3, tol_m=0.03)  # a looser tip takes it
    assert not grading.tip_hit(_truth(["", "", "forearm_link", "", ""], at_end), onset=3, tol_m=0.01)
    assert not grading.tip_hit(_truth(["stick", "", "", "", ""], [0.22] * 5), onset=4, tol_m=0.01)
    steps = grading.tip_steps(_truth(stick, [0.1, 0.1, 0.1, 0.215, 0.1]), 0.01)
    assert steps.tolist() == [False, False, False, True, False]


def test_reach_succeeded_grades_by_the_touching_geom():
    """A hand reach succeeds by a fingertip touch, a stick reach by a stick touch, "none" by being right."""
    rec = {"touch_index": 2}
    fingertip = _truth(["", "", "fingertip"])
    assert grading.reach_succeeded("hand", "hand", rec, fingertip)
    assert not grading.reach_succeeded("stick", "stick", rec, fingertip)
    assert not grading.reach_succeeded("hand", "hand", {"touch_index": -1}, fingertip)
    assert grading.reach_succeeded("none", "none", None, None)
    assert not grading.reach_succeeded("none", "stick", None, None)


def test_a_bent_tools_tip_is_its_second_halfs_last_centimetre():
    """For a stick bent 45 deg, "behind the end" is measured along its second half: a contact 5 mm
    back along it is a tip hit, 10.5 mm back or at the knee is not (measured along the hand-to-end
    line instead, the 10.5 mm one would pass: 9.7 mm)."""
    end = np.array(tool_end_offset("bent", 0.12, 45.0))  # the forearm along +x, the hand at (0, 0)
    u = np.array([np.cos(np.pi / 4), np.sin(np.pi / 4)])
    truth = grading.Truth(
        t=np.arange(3) * 0.05,
        positions={"hand": np.zeros((3, 2)), "stick_tip": np.tile(end, (3, 1)), "target": np.zeros((3, 2))},
        contact_geom=np.array(["stick_end", "stick_end", "stick"]),
        stick_contact=np.stack([end - 0.005 * u, end - 0.0105 * u, [0.06, 0.0]]),
        end_turn_rad=end_axis_turn("bent", 0.12, 45.0),
    )
    assert grading.tip_steps(truth, 0.01).tolist() == [True, False, False]
    straight = grading.Truth(**{**truth.__dict__, "end_turn_rad": 0.0})  # measured along hand -> end
    assert grading.tip_steps(straight, 0.01).tolist() == [True, True, False]


def test_tool_zone_is_the_straight_sticks_reach_zone_and_tool_posture_puts_the_end_there():
    """tool_zone equals workspace.reach_zone for the straight stick; for a bent stick, tool_posture's
    joint angles put its end on the point (kinematics.tool_point)."""
    rng = np.random.default_rng(3)
    limits = np.radians([[-30.0, 210.0], [0.0, 150.0]])
    straight = ToolUseConfig()
    bent = apply_overrides(straight, {"tool.shape": "bent"})
    along, across = tool_end_offset("bent", 0.12, 45.0)
    points = rng.uniform([-0.33, -0.05], [0.33, 0.35], (300, 2))
    for p in points:
        assert grading.tool_zone(p, straight, limits) == reach_zone(p, 0.1, 0.1, 0.12, limits)
    reached = 0
    for p in points:
        th = grading.tool_posture(p, bent, limits)
        if th is not None:
            reached += 1
            assert np.all(th >= limits[:, 0] - 1e-9) and np.all(th <= limits[:, 1] + 1e-9)
            stick, angle = float(np.hypot(along, across)), float(np.arctan2(across, along))
            np.testing.assert_allclose(kinematics.tool_point(th, 0.1, 0.1, stick, angle), p, atol=1e-9)
    assert reached > 50
