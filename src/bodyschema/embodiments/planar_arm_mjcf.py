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

from pydantic import ValidationInfo, field_validator

from bodyschema.config import Config, param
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
]

TEMPLATE = Path(__file__).with_name("planar_arm.xml")

BODY_NAMES = ("upper_arm", "forearm", "palm", "target", "calibration")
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
)
JOINT_NAMES = ("shoulder", "elbow", "wrist_spring")
ACTUATOR_NAMES = ("shoulder_servo", "elbow_servo")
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


def _rgba(name: str) -> str:
    r, g, b = MARKER_RGB[name]
    return f"{r} {g} {b} 1"


class PlanarArmConfig(Config):
    """Parameters of the planar-arm robot. The paper gives no dimensions: defaults are a small
    table-top robot (links of 10 cm, hobby-servo travel), chosen so that targets at 0.1-0.2 m are
    reachable by hand and targets out to ~0.3 m only with the stick.

    Build it through :func:`bodyschema.config.apply_overrides` or ``PlanarArm(**overrides)`` to get
    a :class:`~bodyschema.errors.ConfigError` for a bad value (direct construction raises pydantic's
    ``ValidationError``, a ``ValueError``)."""

    l1: float = param(0.10, unit="m", symbol="l_1", doc="upper-arm length (paper silent)", gt=0)
    l2: float = param(
        0.10, unit="m", symbol="l_2", doc="forearm length, elbow to hand point (paper silent)", gt=0
    )
    stick_length: float = param(
        0.12,
        unit="m",
        doc="stick length from the hand point to the tip marker, collinear with the forearm "
        "(paper silent; extends the reach from 0.20 to 0.32 m)",
        gt=0,
    )
    stick_radius: float = param(0.004, unit="m", doc="stick radius", gt=0, le=0.02)
    stick_density: float = param(400.0, unit="kg/m^3", doc="stick density (light wood)", gt=0)
    shoulder_servo_deg: tuple[float, float] = param(
        (-45.0, 225.0), unit="deg", doc="shoulder servo travel; the joint limits must lie inside it"
    )
    elbow_servo_deg: tuple[float, float] = param(
        (-160.0, 160.0), unit="deg", doc="elbow servo travel; the joint limits must lie inside it"
    )
    shoulder_limits_deg: tuple[float, float] = param(
        (-30.0, 210.0), unit="deg", doc="shoulder joint limits (a 240 deg servo sweep in front of the torso)"
    )
    elbow_limits_deg: tuple[float, float] = param(
        (0.0, 150.0),
        unit="deg",
        doc="elbow joint limits: one elbow posture (bent to the left) and no straight-arm singularity "
        "beyond 0 deg",
    )
    kp: float = param(
        6.0, unit="N m/rad", doc="servo position gain: a 10 deg step settles to 0.2 deg in 50 ms", gt=0
    )
    kv: float = param(0.1, unit="N m s/rad", doc="servo velocity gain (near critical damping)", ge=0)
    max_torque: float = param(1.0, unit="N m", doc="servo torque limit (stall torque)", gt=0)
    joint_damping: float = param(0.002, unit="N m s/rad", doc="passive joint damping", ge=0)
    armature: float = param(2e-4, unit="kg m^2", doc="reflected rotor inertia of each servo", ge=0)
    timestep: float = param(0.002, unit="s", doc="physics time step", gt=0, le=0.01)
    wrist_stiffness: float = param(
        0.6,
        unit="N m/rad",
        doc="palm spring hinge stiffness (sets the force that closes a switch)",
        gt=0,
    )
    wrist_damping: float = param(0.006, unit="N m s/rad", doc="palm hinge damping", ge=0)
    wrist_range_deg: float = param(
        5.0, unit="deg", doc="hard stop of the palm hinge, beyond the pads", gt=0, le=20
    )
    switch_gap: float = param(
        0.0004, unit="m", doc="free travel of the lever before it touches a pad", gt=0, le=0.003
    )
    switch_threshold_n: float = param(
        0.05, unit="N", doc="pad force that closes a switch (above swinging-inertia forces)", gt=0
    )
    switch_debounce: int = param(1, doc="samples (control steps) a switch change must persist", ge=1)
    friction: float = param(0.3, doc="sliding friction of fingertip, stick and target", ge=0)
    hand_radius: float = param(0.010, unit="m", doc="fingertip cylinder radius", gt=0)
    target_radius: float = param(0.018, unit="m", doc="target cylinder radius", gt=0)
    target_xy: tuple[float, float] = param(
        (0.0, 0.12),
        unit="m",
        doc="initial target position on the table (the hand reaches it from "
        "all four of the paper's approach directions)",
    )
    initial_angles_deg: tuple[float, float] = param(
        (-20.0, 130.0), unit="deg", doc="rest posture (theta1, theta2): hand at (0.06, 0.06) m"
    )
    cam_width: int = param(320, unit="px", doc="camera image width", ge=32, le=2048)
    cam_height: int = param(240, unit="px", doc="camera image height", ge=24, le=2048)
    cam_height_m: float = param(0.8, unit="m", doc="camera height above the table", gt=0.2)
    cam_center: tuple[float, float] = param((0.0, 0.15), unit="m", doc="table point under the camera centre")
    cam_view_width_m: float = param(
        0.72, unit="m", doc="table width seen across the image (sets the field of view)", gt=0.1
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
        "tip_x": _PALM_LEN + cfg.stick_length,
        "stick_radius": cfg.stick_radius,
        "stick_density": cfg.stick_density,
        "tip_marker_radius": 0.005,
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
        "kp": cfg.kp,
        "kv": cfg.kv,
        "max_torque": cfg.max_torque,
    }
    return string.Template(TEMPLATE.read_text()).substitute(values)
