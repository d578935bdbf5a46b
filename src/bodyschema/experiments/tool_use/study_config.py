"""Settings of the held tool (``tool``) and of the study of the other tool shapes in the same run (``study``).

The paper's tool is a stick collinear with the forearm (``tool.shape=straight``, the run's headline
and the paper's protocol).  Beyond the paper, the run then hands the robot each shape of
``study.shapes`` in turn (:mod:`.study`): the same bare-hand memory must incorporate it by the timing
of sight and touch, must not incorporate it when touch comes ``study.delays_s`` late, learns its
``J_c`` (as a function of posture unless it is straight) and reaches targets only it reaches.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from bodyschema.config import Config, param

__all__ = ["Shape", "ToolConfig", "StudyConfig"]

Shape = Literal["straight", "bent", "rake"]
"""A tool shape (:mod:`bodyschema.embodiments.planar_arm_tools`)."""
Deg = Annotated[float, Field(ge=-360.0, le=360.0)]
"""A direction from the shoulder, deg: within one turn either way."""
LateS = Annotated[float, Field(ge=0.5, le=5.0)]
"""A delay of touch behind vision that must not incorporate a tool, s (the issue's ">= 0.5 s")."""


class ToolConfig(Config):
    """The tool in the hand for the paper's protocol (steps 2-4)."""

    length: float = param(
        0.12,
        unit="m",
        doc="tool length along its shaft from the hand point (paper silent; the straight stick extends "
        "the reach from 0.20 to 0.32 m)",
        gt=0,
        le=0.4,
    )
    shape: Shape = param(
        "straight",
        doc="the tool: 'straight', a stick collinear with the forearm (the paper's); 'bent', its second "
        "half turned by bend_deg; 'rake', a straight shaft with a crossbar head rake_width across, "
        "working at the head's centre (embodiments.planar_arm_tools). A tool other than straight "
        "learns J_c as a function of posture (models.posture_jacobian)",
    )
    bend_deg: float = param(
        45.0,
        unit="deg",
        doc="turn of the bent tool's second half, counter-clockwise seen from above (ours; a hockey-stick "
        "bend: J_c changes by ~20 % over the workspace); -120..120 deg",
        ge=-120,
        le=120,
    )
    rake_width: float = param(
        0.05,
        unit="m",
        doc="length of the rake's crossbar head across its shaft (ours: wider than the 3.6 cm target); "
        "1-15 cm",
        ge=0.01,
        le=0.15,
    )


class StudyConfig(Config):
    """The other tool shapes, studied after the paper's protocol in the same run (beyond the paper)."""

    shapes: tuple[Shape, ...] = param(
        ("bent", "rake"),
        doc="tool shapes handed to the robot after the paper's protocol, in order (a shape equal to "
        "tool.shape is skipped: it is the headline); () for the paper's protocol alone; at most 3",
        max_length=3,
        allow_empty=True,
    )
    jacobian_episodes: int = param(
        50,
        doc="joint-babbling episodes of 25 s per studied tool (the paper's 50 for its stick); 1-1000",
        ge=1,
        le=1000,
    )
    babble_centre_deg: tuple[Deg, Deg] = param(
        (0.0, 180.0),
        unit="deg",
        doc="directions from the shoulder of the working end at each babbling episode's centre, for a "
        "studied tool (protocol.babble_centre_deg, 50-130 deg, is the paper's stick's): the whole "
        "half-plane the test targets are drawn over, so J_c(theta) is learned where it is used; "
        "each within [-360, 360] deg",
    )
    n_test_targets: int = param(
        16,
        doc="test targets per studied tool, uniform over the table only that tool reaches (the hand "
        "cannot), near the edges of its reach too; 1-500",
        ge=1,
        le=500,
    )
    delays_s: tuple[LateS, ...] = param(
        (0.5, 1.0),
        unit="s",
        doc="touch delays behind vision at which each studied tool must not be incorporated; each "
        "0.5-5 s; at most 10",
        max_length=10,
    )
    hits_per_delay: int = param(2, doc="hits judged at each late delay per studied tool; 1-50", ge=1, le=50)
    eval_postures: int = param(
        200,
        doc="postures (the working end uniform over the tool's zone) at which J_c is compared with "
        "MuJoCo's J_h^-1 J_s; 10-5000",
        ge=10,
        le=5000,
    )

    @model_validator(mode="after")
    def _distinct(self) -> StudyConfig:
        if self.babble_centre_deg[0] > self.babble_centre_deg[1]:
            raise ValueError(f"study.babble_centre_deg: lo <= hi, got {list(self.babble_centre_deg)}")
        if len(set(self.shapes)) != len(self.shapes):
            raise ValueError(f"study.shapes: each shape at most once, got {list(self.shapes)}")
        return self
