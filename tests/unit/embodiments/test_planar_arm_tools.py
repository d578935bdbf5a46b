"""Tests of the planar arm's tools: a straight stick, a bent stick and a rake built as MuJoCo bodies."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.embodiments import planar_arm as pa
from bodyschema.embodiments.planar_arm_mjcf import geom_names
from bodyschema.embodiments.planar_arm_tools import TOOL_GEOMS, TOOL_SHAPES, tool_end_offset
from bodyschema.models import kinematics

POSTURES = np.array([[0.3, 0.4], [1.0, 1.0], [2.0, 1.8], [1.4, 2.4]])


def _equivalent_stick(shape: str, length: float = 0.12, bend_deg: float = 45.0) -> tuple[float, float]:
    """The end as an angled stick from the hand, from the documented geometry (not from the code): the
    bent tool's second half turned counter-clockwise by bend_deg at its middle, the others straight."""
    half, b = 0.5 * length, np.radians(bend_deg)
    along, across = (half + half * np.cos(b), half * np.sin(b)) if shape == "bent" else (length, 0.0)
    return float(np.hypot(along, across)), float(np.arctan2(across, along))


@pytest.fixture(scope="module", params=TOOL_SHAPES)
def tool_arm(request):
    arm = pa.PlanarArm(tool_shape=request.param)
    yield request.param, arm
    arm.close()


def test_every_geom_of_each_tool_is_named(tool_arm):
    """Each tool's MJCF holds exactly the straight robot's geoms plus the tool's own parts."""
    shape, arm = tool_arm
    m, mj = arm.model, pa.mujoco
    names = {mj.mj_id2name(m, mj.mjtObj.mjOBJ_GEOM, i) for i in range(m.ngeom)}
    assert names == set(geom_names(shape)) and set(TOOL_GEOMS[shape]) <= names


def test_working_end_is_where_the_geometry_puts_it(tool_arm):
    """MuJoCo's stick_tip site lies at l1 u(t1) + (l2 + along) u(t12) + across u(t12 + 90 deg)."""
    shape, arm = tool_arm
    stick, angle = _equivalent_stick(shape)
    for th in POSTURES:
        arm.reset(th, stick=True)
        np.testing.assert_allclose(
            arm.true_positions()["stick_tip"], kinematics.tool_point(th, 0.1, 0.1, stick, angle), atol=2e-6
        )


def test_mujoco_jc_matches_the_kinematic_theory(tool_arm):
    """J_h^-1 J_s from mj_jacSite equals jc_at: constant for the straight stick and the rake, not bent."""
    shape, arm = tool_arm
    jh, js = arm.true_jacobians(POSTURES)
    jc = np.linalg.solve(jh, js)
    stick, angle = _equivalent_stick(shape)
    np.testing.assert_allclose(jc, kinematics.jc_at(POSTURES, 0.1, 0.1, stick, angle), atol=1e-4)
    spread = np.abs(jc - jc[1]).max()
    if shape == "bent":
        assert spread > 0.3
    else:
        assert spread < 1e-9
        np.testing.assert_allclose(jc[0], kinematics.theoretical_jc(0.1, 0.12), atol=1e-9)


def test_a_removed_tool_neither_collides_nor_shows(tool_arm):
    """hold_stick(False) clears contype/conaffinity and alpha of every part of the tool; True restores."""
    shape, arm = tool_arm
    ids = [pa.mujoco.mj_name2id(arm.model, pa.mujoco.mjtObj.mjOBJ_GEOM, g) for g in TOOL_GEOMS[shape]]
    arm.hold_stick(False)
    assert all(arm.model.geom_contype[g] == 0 and arm.model.geom_rgba[g, 3] == 0 for g in ids)
    arm.hold_stick(True)
    assert all(arm.model.geom_contype[g] == 1 and arm.model.geom_rgba[g, 3] == 1 for g in ids)


def test_tool_end_offset_refuses_an_unknown_shape():
    """A shape outside straight/bent/rake is a ValueError naming the choices."""
    with pytest.raises(ValueError, match="straight"):
        tool_end_offset("hook", 0.1)
