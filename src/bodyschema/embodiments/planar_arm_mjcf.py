"""The planar arm's parameters and the MJCF they fill (the body itself is :mod:`.planar_arm`).

:class:`PlanarArmConfig` holds every parameter of the robot and its scene; :func:`fill_template`
writes them into the template ``planar_arm.xml`` beside this file. The element names are listed
here (:data:`BODY_NAMES`, :data:`GEOM_NAMES`, ...) so a contract test can check that every element
of the MJCF is named, and :data:`MARKER_RGB` are the colours the markers are painted with.
"""

from __future__ import annotations

import math
import string
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, ValidationInfo, field_validator

from bodyschema.config import Config, param
from bodyschema.embodiments.planar_arm_tools import TOOL_GEOMS, tool_geoms_xml
from bodyschema.errors import ConfigError

__all__ = [
    "PlanarArmConfig",
    "fill_template",
    "MARKER_RGB",
    "BODY_NAMES",
    "GEOM_NAMES",
    "JOINT_NAMES",
    "ACTUATOR_NAMES",
    "SENSOR_NAMES",
    "SITE_NAMES",
    "ARM_Z",
    "MARKER_DZ",
    "BOARD_PATTERN",
    "BOARD_SQUARE_M",
    "geom_names",
]

TEMPLATE = Path(__file__).with_name("planar_arm.xml")

BODY_NAMES = ("upper_arm", "forearm", "palm", "target", "calibration", "board")
GEOM_NAMES = (
    "table",
    "torso",
    "shoulder_hub",
    "upper_arm_link",
    "elbow_hub",
    "forearm_link",
    "pad_a",
    "pad_b",
    "lever",
    "palm_plate",
    "fingertip",
    "hand_marker",
    "stick",
    "tip_marker",
    "target_body",
    "target_marker",
    "calibration_marker",
    "board",
)
JOINT_NAMES = ("shoulder", "elbow", "wrist_spring")
ACTUATOR_NAMES = ("shoulder_servo", "elbow_servo")


def geom_names(shape: str = "straight") -> tuple[str, ...]:
    """Every geom of the MJCF built with ``tool_shape=shape``: :data:`GEOM_NAMES` (the straight stick's
    robot) and the tool's other parts (:data:`~.planar_arm_tools.TOOL_GEOMS`)."""
    return GEOM_NAMES + tuple(g for g in TOOL_GEOMS[shape] if g not in GEOM_NAMES)


SENSOR_NAMES = ("touch_a", "touch_b", "shoulder_pos", "elbow_pos", "wrist_pos", "hand_pos", "tip_pos")
SITE_NAMES = ("switch_a", "switch_b", "hand", "stick_tip")

# Geometry of the palm module (m); fixed design constants, not experiment parameters.
_PALM_LEN = 0.03  # wrist pivot -> hand point
_LEVER_HALF = 0.02  # half-length of the lever, centred on the pivot
_PAD_ARM = 0.015  # distance of each pad from the pivot along the link
_LEVER_W = 0.002  # lever half-width
_PAD_HALF_W = 0.002  # pad half-thickness across the forearm
ARM_Z = 0.03  # m, height of the arm's mid-plane above the table
MARKER_DZ = 0.02  # m, markers sit 2 cm above the arm's mid-plane, all on one plane
_TARGET_HALF_H = 0.02


MARKER_RGB: dict[str, tuple[float, float, float]] = {
    "hand": (1.0, 0.0, 0.0),  # red
    "stick_tip": (0.0, 0.25, 1.0),  # blue
    "target": (0.0, 0.85, 0.0),  # green
    "calibration": (1.0, 0.0, 1.0),  # magenta
}
"""Rendered colours of the markers, RGB in [0, 1]; the MJCF paints exactly these (emissive material)."""


BOARD_PATTERN = (7, 5)
"""Inner corners (columns, rows) of the calibration checkerboard (8 x 6 squares)."""
BOARD_SQUARE_M = 0.03
"""Side of one square of the calibration checkerboard, m."""


def _rgba(name: str) -> str:
    r, g, b = MARKER_RGB[name]
    return f"{r} {g} {b} 1"


ServoDeg = Annotated[float, Field(ge=-360.0, le=360.0)]
"""A joint angle or servo travel end, deg: within one turn either way."""
TableXY = Annotated[float, Field(ge=-1.0, le=1.0)]
"""A table coordinate, m: within a metre of the shoulder."""


class PlanarArmConfig(Config):
    """Parameters of the planar-arm robot. The paper gives no dimensions: defaults are a small
    table-top robot (links of 10 cm, hobby-servo travel), chosen so that targets at 0.1-0.2 m are
    reachable by hand and targets out to ~0.3 m only with the stick.

    Build it through :func:`bodyschema.config.apply_overrides` or ``PlanarArm(**overrides)`` to get
    a :class:`~bodyschema.errors.ConfigError` for a bad value (direct construction raises pydantic's
    ``ValidationError``, a ``ValueError``)."""

    l1: float = param(
        0.10,
        unit="m",
        symbol="l_1",
        doc="upper-arm length (paper silent); at most 0.4 m: the arm and stick stay in the 0.72 m view",
        gt=0,
        le=0.4,
    )
    l2: float = param(
        0.10,
        unit="m",
        symbol="l_2",
        doc="forearm length, elbow to hand point (paper silent)"
        "; at most 0.4 m: the arm and stick stay in the 0.72 m view",
        gt=0,
        le=0.4,
    )
    stick_length: float = param(
        0.12,
        unit="m",
        doc="stick length from the hand point to the tip marker, collinear with the forearm "
        "(paper silent; extends the reach from 0.20 to 0.32 m)"
        "; as tool.length",
        gt=0,
        le=0.4,
    )
    stick_radius: float = param(0.004, unit="m", doc="stick radius (every part of the tool)", gt=0, le=0.02)
    tool_shape: Literal["straight", "bent", "rake"] = param(
        "straight",
        doc="the held tool (embodiments.planar_arm_tools): 'straight', a stick collinear with the forearm "
        "(the paper's); 'bent', a stick whose second half turns by tool_bend_deg; 'rake', a straight "
        "shaft with a crossbar head rake_width across, its working end the head's centre; as tool.shape",
    )
    tool_bend_deg: float = param(
        45.0,
        unit="deg",
        doc="turn of the bent tool's second half from its first, counter-clockwise seen from above "
        "(towards the forearm's left); as tool.bend_deg; -120..120 deg: beyond, the end folds back "
        "onto the shaft",
        ge=-120,
        le=120,
    )
    rake_width: float = param(
        0.05,
        unit="m",
        doc="length of the rake's crossbar head, across the shaft; as tool.rake_width; 1-15 cm",
        ge=0.01,
        le=0.15,
    )
    stick_density: float = param(
        400.0,
        unit="kg/m^3",
        doc="stick density (light wood); 10-20000 kg/m^3: balsa to tungsten",
        ge=10,
        le=20000,
    )
    shoulder_servo_deg: tuple[ServoDeg, ServoDeg] = param(
        (-45.0, 225.0),
        unit="deg",
        doc="shoulder servo travel; the joint limits must lie inside it; each within +-360 deg",
    )
    elbow_servo_deg: tuple[ServoDeg, ServoDeg] = param(
        (-160.0, 160.0),
        unit="deg",
        doc="elbow servo travel; the joint limits must lie inside it; each within +-360 deg",
    )
    shoulder_limits_deg: tuple[ServoDeg, ServoDeg] = param(
        (-30.0, 210.0),
        unit="deg",
        doc="shoulder joint limits (a 240 deg servo sweep in front of the torso); each within +-360 deg",
    )
    elbow_limits_deg: tuple[ServoDeg, ServoDeg] = param(
        (0.0, 150.0),
        unit="deg",
        doc="elbow joint limits: one elbow posture (bent to the left) and no straight-arm singularity "
        "beyond 0 deg"
        "; each within +-360 deg",
    )
    kp: float = param(
        6.0,
        unit="N m/rad",
        doc="servo position gain: a 10 deg step settles to 0.2 deg in 50 ms"
        "; 0.5-60 N m/rad: weaker servos sag under the stick, stiffer ones ring at the 2 ms step",
        ge=0.5,
        le=60,
    )
    kv: float = param(
        0.1,
        unit="N m s/rad",
        doc="servo velocity gain (near critical damping); at most 2 N m s/rad (about 20x critical damping)",
        ge=0,
        le=2,
    )
    max_torque: float = param(
        1.0,
        unit="N m",
        doc="servo torque limit (stall torque); 0.05-20 N m: hobby servo to large servo stall torque",
        ge=0.05,
        le=20,
    )
    joint_damping: float = param(
        0.002, unit="N m s/rad", doc="passive joint damping; at most 1 N m s/rad", ge=0, le=1
    )
    armature: float = param(
        2e-4, unit="kg m^2", doc="reflected rotor inertia of each servo; at most 0.01 kg m^2", ge=0, le=0.01
    )
    timestep: float = param(
        0.002,
        unit="s",
        doc="physics time step; at least 0.2 ms (finer steps only cost time)",
        ge=0.0002,
        le=0.01,
    )
    wrist_stiffness: float = param(
        0.6,
        unit="N m/rad",
        doc="palm spring hinge stiffness (sets the force that closes a switch)"
        "; 0.01-20 N m/rad: the pads must still close under a push",
        ge=0.01,
        le=20,
    )
    wrist_damping: float = param(
        0.006, unit="N m s/rad", doc="palm hinge damping; at most 1 N m s/rad", ge=0, le=1
    )
    wrist_range_deg: float = param(
        5.0, unit="deg", doc="hard stop of the palm hinge, beyond the pads", gt=0, le=20
    )
    switch_gap: float = param(
        0.0004, unit="m", doc="free travel of the lever before it touches a pad", gt=0, le=0.003
    )
    switch_threshold_n: float = param(
        0.05,
        unit="N",
        doc="pad force that closes a switch (above swinging-inertia forces)"
        "; 0.001-5 N: the servo's 1 N m pushes at most ~5 N at 0.2 m",
        ge=0.001,
        le=5,
    )
    switch_debounce: int = param(
        1,
        doc="samples (control steps) a switch change must persist; at most 20 samples (1 s at 20 Hz)",
        ge=1,
        le=20,
    )
    friction: float = param(
        0.3, doc="sliding friction of fingertip, stick and target; at most 2 (rubber on rubber)", ge=0, le=2
    )
    hand_radius: float = param(0.010, unit="m", doc="fingertip cylinder radius; at most 5 cm", gt=0, le=0.05)
    target_radius: float = param(
        0.018,
        unit="m",
        doc="target cylinder radius; 2 mm (seen as a marker) to 4 cm: a wider target covers the hand's "
        "marker in the camera's view when they touch, and the bare-hand reaches start 5 cm from its centre",
        ge=0.002,
        le=0.04,
    )
    target_xy: tuple[TableXY, TableXY] = param(
        (0.0, 0.12),
        unit="m",
        doc="initial target position on the table (the hand reaches it from "
        "all four of the paper's approach directions)"
        "; each within +-1 m",
    )
    initial_angles_deg: tuple[ServoDeg, ServoDeg] = param(
        (-20.0, 130.0),
        unit="deg",
        doc="rest posture (theta1, theta2): hand at (0.06, 0.06) m; each within +-360 deg",
    )
    lighting: Literal["flat", "lit"] = param(
        "lit",
        doc="how the scene looks. 'lit': matte (non-emissive) paint on the markers, a printed board and a "
        "cloth-grain table under a ceiling lamp (a directional light casting shadows, a 512 shadow map: "
        "enough for 320x240, DESIGN.md) with a dim headlight; 'flat': the earlier cartoon, emissive "
        "markers and board, even light, no shadows",
    )
    cam_width: int = param(320, unit="px", doc="camera image width", ge=32, le=2048)
    cam_height: int = param(240, unit="px", doc="camera image height", ge=24, le=2048)
    cam_height_m: float = param(
        0.8, unit="m", doc="camera height above the table; at most 5 m above the table", gt=0.2, le=5
    )
    cam_center: tuple[TableXY, TableXY] = param(
        (0.0, 0.15), unit="m", doc="table point under the camera centre; each within +-1 m"
    )
    cam_view_width_m: float = param(
        0.72,
        unit="m",
        doc="table width seen across the image (sets the field of view)"
        "; at most 4 m of table across the image",
        gt=0.1,
        le=4,
    )

    @field_validator("shoulder_limits_deg", "elbow_limits_deg")
    @classmethod
    def _limits_inside_servo(cls, lim: tuple[float, float], info: ValidationInfo) -> tuple[float, float]:
        joint = str(info.field_name).split("_")[0]
        servo = info.data.get(f"{joint}_servo_deg")
        if not lim[0] < lim[1]:
            raise ValueError("the lower limit must be below the upper one")
        if servo is not None and (lim[0] < servo[0] or lim[1] > servo[1]):
            raise ValueError(
                f"the joint limits lie outside the {joint} servo travel {list(servo)} deg; narrow "
                f"them or widen {joint}_servo_deg"
            )
        return lim

    @field_validator("initial_angles_deg")
    @classmethod
    def _rest_inside_limits(cls, q: tuple[float, float], info: ValidationInfo) -> tuple[float, float]:
        for j, name in enumerate(("shoulder_limits_deg", "elbow_limits_deg")):
            lim = info.data.get(name)
            if lim is not None and not lim[0] <= q[j] <= lim[1]:
                raise ValueError(f"angle {j + 1} is outside {name}={list(lim)}")
        return q

    @field_validator("hand_radius")
    @classmethod
    def _hand_wider_than_stick(cls, r: float, info: ValidationInfo) -> float:
        stick = info.data.get("stick_radius")
        if stick is not None and r <= stick:
            raise ValueError(f"the fingertip must be wider than the stick (stick_radius={stick})")
        return r


_LAMP = (
    '    <light name="lamp" directional="true" pos="0.3 -0.2 1.5" dir="-0.35 0.3 -1" '
    'diffuse="0.75 0.73 0.68" specular="0.15 0.15 0.15" castshadow="true"/>\n'
)


def _look(lighting: str) -> dict[str, str]:
    """The template's lighting and material fields of the ``lighting`` setting."""
    if lighting == "flat":
        return {
            "shadowsize": "0",
            "head_ambient": "0.55 0.55 0.55",
            "head_diffuse": "0.45 0.45 0.45",
            "lights": "",
            "marker_material": "flat",
            "table_material": "table",
            "board_material": "board",
        }
    return {
        "shadowsize": "512",
        "head_ambient": "0.3 0.3 0.3",
        "head_diffuse": "0.12 0.12 0.12",
        "lights": _LAMP,
        "marker_material": "paint",
        "table_material": "table_cloth",
        "board_material": "board_print",
    }


def _tool(cfg: PlanarArmConfig) -> dict[str, object]:
    """The template's tool fields: the tool's geoms and its working end in the palm frame."""
    xml, tip_x, tip_y = tool_geoms_xml(
        cfg.tool_shape,
        hand_x=_PALM_LEN,
        length=cfg.stick_length,
        bend_deg=cfg.tool_bend_deg,
        rake_width=cfg.rake_width,
        radius=cfg.stick_radius,
        density=cfg.stick_density,
        friction=cfg.friction,
    )
    return {"tool_geoms": xml, "tip_x": f"{tip_x:.6f}", "tip_y": f"{tip_y:.6f}"}


TIP_MARKER_RADIUS = 0.005  # m: the disc on the stick's tip, and the half-width of the rake's bar


def _tip_marker(cfg: PlanarArmConfig) -> str:
    """The tip marker's type and size: a disc on the working end; on the rake a bar painted along
    its whole crossbar, so the camera sees where the head reaches, not only its centre (the bar's
    centroid is still the head's centre, the working end)."""
    if cfg.tool_shape != "rake":
        return f'type="cylinder" size="{TIP_MARKER_RADIUS} 0.0005"'
    return f'type="box" size="{TIP_MARKER_RADIUS} {0.5 * cfg.rake_width:.6f} 0.0005"'


def fill_template(cfg: PlanarArmConfig) -> str:
    """The MJCF of the robot and its scene: ``planar_arm.xml`` with ``cfg``'s values filled in.

    Raises:
        ConfigError: If the forearm is too short to hold the palm module.
    """
    l2 = cfg.l2
    pivot_x = l2 - _PALM_LEN
    if pivot_x <= _LEVER_HALF + 0.01:
        raise ConfigError(
            f"l2={l2}: the forearm must be longer than {(_PALM_LEN + _LEVER_HALF + 0.01):.3f} m "
            "to hold the palm module"
        )
    pad_y = _LEVER_W + cfg.switch_gap + _PAD_HALF_W
    aspect = cfg.cam_width / cfg.cam_height
    view_h = cfg.cam_view_width_m / aspect
    fovy = 2 * math.degrees(math.atan(0.5 * view_h / (cfg.cam_height_m - ARM_Z - MARKER_DZ)))
    rad = math.radians
    values = {
        "timestep": cfg.timestep,
        "cam_width": cfg.cam_width,
        "cam_height": cfg.cam_height,
        "cam_x": cfg.cam_center[0],
        "cam_y": cfg.cam_center[1],
        "cam_z": cfg.cam_height_m,
        "cam_fovy": f"{fovy:.6f}",
        "arm_z": ARM_Z,
        "shoulder_lo": rad(cfg.shoulder_limits_deg[0]),
        "shoulder_hi": rad(cfg.shoulder_limits_deg[1]),
        "elbow_lo": rad(cfg.elbow_limits_deg[0]),
        "elbow_hi": rad(cfg.elbow_limits_deg[1]),
        "shoulder_servo_lo": rad(cfg.shoulder_servo_deg[0]),
        "shoulder_servo_hi": rad(cfg.shoulder_servo_deg[1]),
        "elbow_servo_lo": rad(cfg.elbow_servo_deg[0]),
        "elbow_servo_hi": rad(cfg.elbow_servo_deg[1]),
        "joint_damping": cfg.joint_damping,
        "armature": cfg.armature,
        "l1": cfg.l1,
        "l1_half": cfg.l1 / 2,
        "fl_half": pivot_x / 2,
        "pad_a_x": pivot_x - _PAD_ARM,
        "pad_b_x": pivot_x + _PAD_ARM,
        "pad_y": pad_y,
        "pad_half_w": _PAD_HALF_W,
        "pivot_x": pivot_x,
        "wrist_range": rad(cfg.wrist_range_deg),
        "wrist_stiffness": cfg.wrist_stiffness,
        "wrist_damping": cfg.wrist_damping,
        "lever_half": _LEVER_HALF,
        "lever_w": _LEVER_W,
        "palm_half": _PALM_LEN / 2,
        "palm_len": _PALM_LEN,
        "hand_radius": cfg.hand_radius,
        "friction": cfg.friction,
        "marker_dz": MARKER_DZ,
        "hand_marker_radius": 0.7 * cfg.hand_radius,
        "hand_rgba": _rgba("hand"),
        **_tool(cfg),
        "tip_marker_shape": _tip_marker(cfg),
        "tip_rgba": _rgba("stick_tip"),
        "target_x": cfg.target_xy[0],
        "target_y": cfg.target_xy[1],
        "target_z": ARM_Z,
        "target_radius": cfg.target_radius,
        "target_half_height": _TARGET_HALF_H,
        "target_marker_dz": MARKER_DZ,
        "target_marker_radius": 0.65 * cfg.target_radius,
        "target_rgba": _rgba("target"),
        "calib_marker_radius": 0.007,
        "calib_rgba": _rgba("calibration"),
        "board_half_x": 4 * BOARD_SQUARE_M,
        "board_half_y": 3 * BOARD_SQUARE_M,
        "kp": cfg.kp,
        "kv": cfg.kv,
        "max_torque": cfg.max_torque,
        **_look(cfg.lighting),
    }
    return string.Template(TEMPLATE.read_text()).substitute(values)
