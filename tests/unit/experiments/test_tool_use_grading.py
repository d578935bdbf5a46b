"""Tests of the tool-use experiment's grading: ground truth is read there only, and only grades."""

from __future__ import annotations

import ast
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from bodyschema.behaviour.recording import run_commands
from bodyschema.experiments.tool_use import grading

SRC = Path(__file__).resolve().parents[3] / "src" / "bodyschema"
TRUTH_READINGS = {"true_positions", "contact_events", "segmentation"}


def _attributes(path: Path) -> set[str]:
    return {n.attr for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Attribute)}


TOOL_USE_LIBRARY = [
    f"{layer}/{m}.py"
    for layer, names in (
        ("behaviour", "babbling calibration effectors hit_judge paths poking profiles reaching recording"),
        ("behaviour", "workspace"),
        ("perception", "approach markers"),
        ("models", "coding gating_network jacobian_learner kinematics nonmonotone_network"),
        ("models", "rationalization visuotactile_memory"),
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
            SimpleNamespace(geom="forearm_link", peak_normal_n=0.1),
            SimpleNamespace(geom="stick", peak_normal_n=1.0),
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


def _truth(geoms, tip_target_m):
    n = len(geoms)
    tip = np.c_[np.asarray(tip_target_m, float), np.zeros(n)]
    return grading.Truth(
        t=np.arange(n) * 0.05,
        positions={"hand": np.zeros((n, 2)), "stick_tip": tip, "target": np.zeros((n, 2))},
        contact_geom=np.asarray(geoms, dtype=str),
    )


def test_tip_hit_needs_a_stick_contact_near_the_tip():
    """A hit is at the tip only if the stick touched within the window and its tip was within the
    tolerance of the target's rim; a shaft contact (tip far away) or a link contact is not."""
    near = [0.1, 0.08, 0.04, 0.03, 0.03]
    assert grading.tip_hit(_truth(["", "", "stick", "stick", ""], near), onset=3, tol_m=0.02)
    assert not grading.tip_hit(_truth(["", "", "stick", "stick", ""], [0.1] * 5), onset=3, tol_m=0.02)
    assert not grading.tip_hit(_truth(["", "", "forearm_link", "", ""], near), onset=3, tol_m=0.02)
    assert not grading.tip_hit(
        _truth(["stick", "", "", "", ""], near), onset=4, tol_m=0.02
    )  # before the window


def test_reach_succeeded_grades_by_the_touching_geom():
    """A hand reach succeeds by a fingertip touch, a stick reach by a stick touch, "none" by being right."""
    rec = {"touch_index": 2}
    fingertip = _truth(["", "", "fingertip"], [0.1] * 3)
    assert grading.reach_succeeded("hand", "hand", rec, fingertip)
    assert not grading.reach_succeeded("stick", "stick", rec, fingertip)
    assert not grading.reach_succeeded("hand", "hand", {"touch_index": -1}, fingertip)
    assert grading.reach_succeeded("none", "none", None, None)
    assert not grading.reach_succeeded("none", "stick", None, None)
