"""The tool-use robot: a two-link table-top arm with a switch palm, a removable stick and a camera.

The paper's robot (section 4.1, Figs. 4-6) is a small table-top humanoid with one colour camera, a
two-link manipulator moving in the horizontal plane, position-controlled servos and a palm module
with two touch switches A and B whose activation depends on the approach direction. This module
builds that robot in MuJoCo from :class:`PlanarArmConfig` (template ``planar_arm.xml`` beside this
file) and exposes its readings as methods. It knows nothing of learning.

Body frame (= MuJoCo world frame): origin on the shoulder axis at table level, x parallel to the
torso (the paper's "horizontal line parallel to the torso", Fig. 6), y forward, z up. Joint angles
follow the paper's eq. (9): ``theta1`` is the upper arm's angle from +x, ``theta2`` the forearm's
angle relative to the upper arm, both counter-clockwise seen from above, so the hand is at
``(l1 c1 + l2 c12, l1 s1 + l2 s12)``.

The palm (how touch reaches the switches). The palm plate, with the fingertip and the held stick,
hangs on the forearm through a stiff spring hinge ("wrist_spring", 0.6 N m/rad, a few degrees of
play) 3 cm behind the hand point. A lever through the hinge has two switch pads beside it on the
forearm, both on its right: pad A 1.5 cm behind the pivot, pad B 1.5 cm in front of it (staggered
so that neither pad's contact normal crosses the other's touch site). A contact force on the
fingertip or on the stick with a component across the forearm turns the palm about the hinge; once
the lever closes its 0.4 mm gap, the pad's MuJoCo ``touch`` sensor reads the pressing force and
:class:`~bodyschema.sensors.touch.TouchSwitches` thresholds it. A counter-clockwise turn (the hand
or stick pushed towards the forearm's left, i.e. the target on the forearm's right) presses A, a
clockwise turn presses B. Nothing is computed geometrically: a switch fires only when physics
presses it. Measured with the default body: arriving at the target along phi = 60 or 90 deg fires A,
along 240 or 270 deg fires B (paper Fig. 11), with the hand and with the stick's tip; the switch
closes in the control step after the first contact (the lever's travel). A push exactly along the
forearm makes no torque and fires neither switch; contacts of the links themselves (not the palm)
press nothing.

Observations (methods of :class:`PlanarArm`):

==========================  ============  ====  =================================================
reading                     shape         unit  meaning
==========================  ============  ====  =================================================
``joint_angles()``          (2,)          rad   commanded angles (efference copy, paper's theta)
``measured_joint_angles()`` (2,)          rad   actual joint positions (diagnostics)
``palm_switches()``         (2,) bool     -     switches A, B after threshold and debounce
``switch_forces()``         (2,)          N     peak pad force during the last ``step``
``camera_frame()``          (H, W, 3) u8  -     overhead RGB frame (default 320x240)
``true_positions()``        dict of (2,)  m     hand, stick tip, target (ground truth, errors only)
``contact_events``          list          -     target contacts during the last ``step``
``time``                    float         s     robot time
==========================  ============  ====  =================================================

Actions: ``step(command_angles (2,) rad, duration_s)`` sets the two servo targets (clipped to the
joint limits) and advances the physics ``round(duration_s / timestep)`` substeps. ``hold_stick(True
/False)`` places or removes the stick, ``set_target((x, y))`` moves the target.

Default body (the paper gives no dimensions; a small table-top robot): l1 = l2 = 0.10 m, stick
0.12 m beyond the hand point, shoulder -30..210 deg, elbow 0..150 deg (servo travel -45..225 deg and
-160..160 deg), 2 ms physics step, servos kp = 6 N m/rad, kv = 0.1 N m s/rad (a 10 deg step
settles to 0.2 deg within one 50 ms control period; a 1 rad/s ramp lags by 0.13 deg).

Usage (what the tool-use experiment does; ``rng`` from ``RngStreams(seed)["protocol"]``)::

    import numpy as np
    from bodyschema.behaviour import babbling, reaching
    from bodyschema.behaviour.recording import run_commands
    from bodyschema.embodiments.planar_arm import PlanarArm, calibrate_camera
    from bodyschema.perception.markers import MarkerTracker

    arm = PlanarArm(stick_length=0.12)
    tracker = MarkerTracker(calibrate_camera(arm))      # camera-to-body, once, before the runs
    l1, l2 = arm.config.l1, arm.config.l2
    hand = reaching.hand_effector(l1, l2)
    # (1) bare-hand reaches from the paper's four directions, recorded every 50 ms
    for phi in reaching.PAPER_PHIS_DEG:
        _, theta = reaching.find_start(l1, l2, (0.0, 0.12), phi, arm.joint_limits)
        arm.reset(theta, stick=False, target_xy=(0.0, 0.12))
        seen = tracker.positions(arm.camera_frame())
        plan = reaching.plan_paths(hand, arm.joint_angles(), seen["hand"], seen["target"],
                                   limits=arm.joint_limits, phis_deg=(phi,))[0]
        log = reaching.execute(arm, plan, tracker, hold_s=1.5)
        # log["t"], log["vision"]["hand" | "stick_tip" | "target"], log["theta_cmd"],
        # log["switches"], log["touch_index"], log["truth"][...] (errors only)
    # (2) hold the stick and swing until accidental hits
    arm.reset(np.radians([60.0, 60.0]), stick=True, target_xy=(-0.1, 0.25))
    swing = babbling.swing_until_hits(arm, tracker, rng, n_hits=3)   # swing["hit_indices"]
    # (3) joint babbling; (theta, dtheta, seen dr_s) every 500 ms
    cmds = babbling.joint_babbling(arm.joint_angles(), arm.joint_limits, rng)
    pairs = babbling.babbling_samples(run_commands(arm, cmds, tracker=tracker))
    # (4) hand or stick, decided by internal simulation with the learned J_c
    tool = reaching.tool_effector(l1, l2, learned_jc)         # (2, 2) array or callable
    arm.set_target((-0.22, 0.12))
    seen = tracker.positions(arm.camera_frame())
    d = reaching.decide([(hand, seen["hand"]), (tool, seen["stick_tip"])],
                        arm.joint_angles(), seen["target"], limits=arm.joint_limits)
    if d.chosen is not None:                                  # d.effector: "hand" | "stick_tip"
        log = reaching.execute(arm, d.chosen, tracker)
    arm.close()

Measured on the 2-core CPU machine (``python benchmarks/bench_planar_arm.py``): physics about
1.5e5 steps/s, rendering 800-1100 frames/s at 320x240, marker tracking 0.4 ms a frame; a reach with
vision at every 50 ms step runs 17-25x faster than robot time depending on the machine's load,
babbling with vision every 500 ms about 75x.
"""

from __future__ import annotations

import math
import string
import time as _time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from pydantic import ValidationInfo, field_validator

from bodyschema._mujoco import load_model, mujoco
from bodyschema.config import Config, apply_overrides, param
from bodyschema.errors import ConfigError, InputError, SensorError
from bodyschema.perception.markers import MARKER_RGB, Calibration, calibrate
from bodyschema.sensors import check_finite
from bodyschema.sensors.camera import Camera
from bodyschema.sensors.touch import TouchSwitches

__all__ = [
    "PlanarArmConfig",
    "PlanarArm",
    "ContactEvent",
    "calibrate_camera",
    "calibration_grid",
    "vision_error_survey",
    "BODY_NAMES",
    "GEOM_NAMES",
    "JOINT_NAMES",
    "ACTUATOR_NAMES",
    "SENSOR_NAMES",
    "SITE_NAMES",
]

TEMPLATE = Path(__file__).with_name("planar_arm.xml")

_BAD_STATE_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
)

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
_ARM_Z = 0.03  # height of the arm's mid-plane above the table
_MARKER_DZ = 0.02  # markers sit 2 cm above the arm's mid-plane, all on one plane
_TARGET_HALF_H = 0.02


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


@dataclass(frozen=True)
class ContactEvent:
    """A contact with the target during one ``step``.

    Attributes:
        geom: The arm geom touching the target (``fingertip``, ``stick``, ``forearm_link`` ...).
        t_first: Robot time of the first substep with this contact, s.
        peak_normal_n: Largest normal force during the step, N.
        position: Body-frame contact point at the peak, shape (2,), m.
    """

    geom: str
    t_first: float
    peak_normal_n: float
    position: np.ndarray


def _fill_template(cfg: PlanarArmConfig) -> str:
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
    fovy = 2 * math.degrees(math.atan(0.5 * view_h / (cfg.cam_height_m - _ARM_Z - _MARKER_DZ)))
    rad = math.radians
    values = {
        "timestep": cfg.timestep,
        "cam_width": cfg.cam_width,
        "cam_height": cfg.cam_height,
        "cam_x": cfg.cam_center[0],
        "cam_y": cfg.cam_center[1],
        "cam_z": cfg.cam_height_m,
        "cam_fovy": f"{fovy:.6f}",
        "arm_z": _ARM_Z,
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
        "marker_dz": _MARKER_DZ,
        "hand_marker_radius": 0.7 * cfg.hand_radius,
        "hand_rgba": _rgba("hand"),
        "tip_x": _PALM_LEN + cfg.stick_length,
        "stick_radius": cfg.stick_radius,
        "stick_density": cfg.stick_density,
        "tip_marker_radius": 0.005,
        "tip_rgba": _rgba("stick_tip"),
        "target_x": cfg.target_xy[0],
        "target_y": cfg.target_xy[1],
        "target_z": _ARM_Z,
        "target_radius": cfg.target_radius,
        "target_half_height": _TARGET_HALF_H,
        "target_marker_dz": _MARKER_DZ,
        "target_marker_radius": 0.65 * cfg.target_radius,
        "target_rgba": _rgba("target"),
        "calib_marker_radius": 0.007,
        "calib_rgba": _rgba("calibration"),
        "kp": cfg.kp,
        "kv": cfg.kv,
        "max_torque": cfg.max_torque,
    }
    return string.Template(TEMPLATE.read_text()).substitute(values)


class PlanarArm:
    """The simulated tool-use robot (see the module docstring for readings and actions).

    Args:
        config: Robot parameters (default :class:`PlanarArmConfig`).
        **overrides: Field overrides applied to ``config`` (validated; bad values raise
            :class:`~bodyschema.errors.ConfigError`), e.g. ``PlanarArm(stick_length=0.15)``.

    The simulation has no random element: the same commands give the same trajectory, bit for bit.
    """

    def __init__(self, config: PlanarArmConfig | None = None, **overrides: Any) -> None:
        cfg = config if config is not None else PlanarArmConfig()
        if overrides:
            cfg = apply_overrides(cfg, overrides)
        else:  # re-validate (a config made with model_construct skips validation)
            cfg = apply_overrides(cfg, {})
        self.config = cfg
        self.xml = _fill_template(cfg)
        self.model = load_model(self.xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._jnt = {n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in JOINT_NAMES}
        self._qadr = np.array([m.jnt_qposadr[self._jnt[n]] for n in ("shoulder", "elbow")])
        self._dadr = np.array([m.jnt_dofadr[self._jnt[n]] for n in ("shoulder", "elbow")])
        self._wrist_q = int(m.jnt_qposadr[self._jnt["wrist_spring"]])
        self._sensor = {}
        for n in SENSOR_NAMES:
            sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, n)
            self._sensor[n] = slice(m.sensor_adr[sid], m.sensor_adr[sid] + m.sensor_dim[sid])
        self._touch_idx = np.array(
            [
                m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, n)]
                for n in ("touch_a", "touch_b")
            ]
        )
        self._geom = {n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, n) for n in GEOM_NAMES}
        self._geom_name = {v: k for k, v in self._geom.items()}
        self._target_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "target")
        self._target_mocap = int(m.body_mocapid[self._target_body])
        self._calib_mocap = int(m.body_mocapid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "calibration")])
        self._target_geoms = {self._geom["target_body"]}
        self._stick_bits = (
            int(m.geom_contype[self._geom["stick"]]),
            int(m.geom_conaffinity[self._geom["stick"]]),
        )
        self._stick_rgba = m.geom_rgba[self._geom["stick"]].copy()
        self._tip_rgba = m.geom_rgba[self._geom["tip_marker"]].copy()
        self.joint_limits = np.array(
            [m.jnt_range[self._jnt["shoulder"]], m.jnt_range[self._jnt["elbow"]]], dtype=float
        )
        """Joint limits, shape (2, 2): rows shoulder, elbow; columns lower, upper; rad."""
        self.switches = TouchSwitches(cfg.switch_threshold_n, debounce=cfg.switch_debounce)
        self._camera: Camera | None = None
        self._has_stick = True
        self.physics_steps = 0
        self.physics_wall_s = 0.0
        self.reset()

    # ------------------------------------------------------------------ state and actions
    def reset(
        self,
        angles: ArrayLike | None = None,
        *,
        stick: bool | None = None,
        target_xy: ArrayLike | None = None,
    ) -> None:
        """Put the robot at rest.

        Args:
            angles: Joint angles (theta1, theta2), rad (default the config's rest posture).
            stick: Hold the stick (True), remove it (False) or keep the current state (None).
            target_xy: Target position, m (default the config's ``target_xy``).
        """
        mujoco.mj_resetData(self.model, self.data)
        q = (
            np.radians(self.config.initial_angles_deg)
            if angles is None
            else self._clip(np.asarray(angles, dtype=float))
        )
        self.data.qpos[self._qadr] = q
        self.data.ctrl[:] = q
        self._command = q.copy()
        self.set_target(self.config.target_xy if target_xy is None else target_xy)
        self.data.mocap_pos[self._calib_mocap] = (0.0, 0.0, -1.0)
        if stick is not None:
            self.hold_stick(stick)
        mujoco.mj_forward(self.model, self.data)
        self.switches.reset()
        self._forces = np.zeros(2)
        self._events: list[ContactEvent] = []
        self._step_count = 0
        self._bad_state_warnings = sum(int(self.data.warning[w].number) for w in _BAD_STATE_WARNINGS)

    def _clip(self, q: np.ndarray) -> np.ndarray:
        if q.shape != (2,):
            raise InputError(f"joint command has shape {q.shape}; expected (2,) radians")
        if not np.all(np.isfinite(q)):
            raise InputError(f"joint command {q.tolist()} is not finite")
        return np.clip(q, self.joint_limits[:, 0], self.joint_limits[:, 1])

    def step(self, command_angles: ArrayLike, duration_s: float = 0.05) -> None:
        """Command the servos and advance the physics.

        Args:
            command_angles: Servo targets (theta1, theta2), rad; clipped to the joint limits (the
                clipped value is what :meth:`joint_angles` reports).
            duration_s: Robot time to advance, s (rounded to whole physics steps, at least one).
        """
        q = self._clip(np.asarray(command_angles, dtype=float))
        n = max(1, int(round(duration_s / self.model.opt.timestep)))
        self._command = q
        self.data.ctrl[:] = q
        m, d = self.model, self.data
        peak = np.zeros(2)
        events: dict[str, list[Any]] = {}
        tidx = self._touch_idx
        targets = self._target_geoms
        t0 = _time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(m, d)
            np.maximum(peak, d.sensordata[tidx], out=peak)
            for i in range(d.ncon):
                c = d.contact[i]
                g1, g2 = int(c.geom1), int(c.geom2)
                if g1 in targets:
                    other = g2
                elif g2 in targets:
                    other = g1
                else:
                    continue
                if c.dist > 0:
                    continue
                f6 = np.zeros(6)
                mujoco.mj_contactForce(m, d, i, f6)
                name = self._geom_name.get(other, str(other))
                ev = events.get(name)
                if ev is None:
                    events[name] = [d.time, f6[0], np.array(c.pos[:2])]
                elif f6[0] > ev[1]:
                    ev[1], ev[2] = f6[0], np.array(c.pos[:2])
        self.physics_wall_s += _time.perf_counter() - t0
        self.physics_steps += n
        self._step_count += 1
        bad = sum(int(d.warning[w].number) for w in _BAD_STATE_WARNINGS)
        if bad > self._bad_state_warnings:
            # MuJoCo found NaN/inf or huge values in the state and reset it: the stream is broken
            raise SensorError(
                f"sensor 'joint_positions' returned non-finite or huge values at step {self._step_count}; "
                "the simulation diverged (MuJoCo reset its state)"
            )
        check_finite("joint_positions", self._step_count, d.qpos)
        check_finite("switch_forces", self._step_count, peak)
        self._forces = peak
        self.switches.update(peak)
        self._events = [
            ContactEvent(geom=k, t_first=float(v[0]), peak_normal_n=float(v[1]), position=v[2])
            for k, v in events.items()
        ]

    def hold_stick(self, held: bool) -> None:
        """Place the stick in the hand (``True``) or remove it (``False``).

        A removed stick neither collides nor renders (its small mass stays on the palm).
        """
        g, t = self._geom["stick"], self._geom["tip_marker"]
        if held:
            self.model.geom_contype[g], self.model.geom_conaffinity[g] = self._stick_bits
            self.model.geom_rgba[g] = self._stick_rgba
            self.model.geom_rgba[t] = self._tip_rgba
        else:
            self.model.geom_contype[g] = 0
            self.model.geom_conaffinity[g] = 0
            self.model.geom_rgba[g, 3] = 0.0
            self.model.geom_rgba[t, 3] = 0.0
        self._has_stick = bool(held)

    @property
    def has_stick(self) -> bool:
        """Whether the stick is in the hand."""
        return self._has_stick

    def set_target(self, xy: ArrayLike) -> None:
        """Move the target to table position ``xy`` (m, body frame)."""
        p = np.asarray(xy, dtype=float).reshape(-1)
        if p.shape != (2,) or not np.all(np.isfinite(p)):
            raise InputError(f"target position {xy!r}: expected two finite numbers (x, y) in m")
        self.data.mocap_pos[self._target_mocap] = (p[0], p[1], _ARM_Z)
        mujoco.mj_forward(self.model, self.data)

    def hide_target(self) -> None:
        """Move the target out of the scene (below the table, out of reach and of view)."""
        self.data.mocap_pos[self._target_mocap] = (0.0, 0.0, -1.0)
        mujoco.mj_forward(self.model, self.data)

    def place_calibration_marker(self, xy: ArrayLike | None) -> None:
        """Show the calibration marker at ``xy`` (m) on the marker plane, or hide it (``None``)."""
        if xy is None:
            pos = (0.0, 0.0, -1.0)
        else:
            p = np.asarray(xy, dtype=float).reshape(2)
            pos = (float(p[0]), float(p[1]), _ARM_Z + _MARKER_DZ + 0.0005)
        self.data.mocap_pos[self._calib_mocap] = pos
        mujoco.mj_forward(self.model, self.data)

    # ------------------------------------------------------------------ readings
    @property
    def time(self) -> float:
        """Robot time since the last reset, s."""
        return float(self.data.time)

    def joint_angles(self) -> np.ndarray:
        """Commanded joint angles (efference copy), shape (2,), rad."""
        return self._command.copy()

    def measured_joint_angles(self) -> np.ndarray:
        """Actual joint positions from the simulation, shape (2,), rad (diagnostics only)."""
        return self.data.qpos[self._qadr].copy()

    def wrist_deflection(self) -> float:
        """Angle of the palm's spring hinge, rad (diagnostics)."""
        return float(self.data.qpos[self._wrist_q])

    def switch_forces(self) -> np.ndarray:
        """Peak normal force on pads A and B during the last :meth:`step`, shape (2,), N."""
        return self._forces.copy()

    def palm_switches(self) -> np.ndarray:
        """Switch outputs A, B after threshold and debounce, shape (2,), bool."""
        return self.switches.state

    @property
    def contact_events(self) -> list[ContactEvent]:
        """Contacts with the target during the last :meth:`step` (diagnostics)."""
        return list(self._events)

    def true_positions(self) -> dict[str, np.ndarray]:
        """Ground-truth table positions (m), ``{"hand", "stick_tip", "target"}`` each shape (2,).

        For measuring vision errors only; the robot perceives positions through the camera.
        """
        d = self.data
        return {
            "hand": d.sensordata[self._sensor["hand_pos"]][:2].copy(),
            "stick_tip": d.sensordata[self._sensor["tip_pos"]][:2].copy(),
            "target": d.mocap_pos[self._target_mocap][:2].copy(),
        }

    @property
    def camera(self) -> Camera:
        """The overhead camera (created on first use)."""
        if self._camera is None:
            self._camera = Camera(self.model, "overhead", self.config.cam_width, self.config.cam_height)
        return self._camera

    def camera_frame(self) -> np.ndarray:
        """The overhead camera's RGB frame, shape (cam_height, cam_width, 3), uint8."""
        frame = self.camera.frame(self.data)
        return frame

    def close(self) -> None:
        """Free the renderer."""
        if self._camera is not None:
            self._camera.close()
            self._camera = None

    def __enter__(self) -> PlanarArm:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def calibration_grid(
    n: int = 7,
    x_range: tuple[float, float] = (-0.30, 0.30),
    y_range: tuple[float, float] = (-0.02, 0.34),
) -> np.ndarray:
    """An ``n`` x ``n`` grid of table positions covering the workspace, shape (n*n, 2), m."""
    if n < 2:
        raise ConfigError(f"calibration grid n={n}: need n >= 2 (at least 4 points)")
    xs = np.linspace(*x_range, n)
    ys = np.linspace(*y_range, n)
    return np.array([(x, y) for y in ys for x in xs])


def calibration_frames(arm: PlanarArm, grid: np.ndarray) -> Iterator[np.ndarray]:
    """Frames of the calibration marker shown at each grid point (target hidden meanwhile)."""
    target = arm.true_positions()["target"]
    arm.hide_target()
    try:
        for xy in grid:
            arm.place_calibration_marker(xy)
            yield arm.camera_frame()
    finally:
        arm.place_calibration_marker(None)
        arm.set_target(target)


def calibrate_camera(arm: PlanarArm, n: int = 7) -> Calibration:
    """Pre-calibrate the camera once: show the calibration marker on an ``n`` x ``n`` grid and fit
    the pixel -> body homography (:func:`bodyschema.perception.markers.calibrate`).

    The calibration marker lies 0.5 mm above the marker plane, so the arm never hides it, and the
    target is hidden while the grid is shown.
    """
    grid = calibration_grid(n)
    return calibrate(calibration_frames(arm, grid), grid)


def vision_error_survey(
    arm: PlanarArm, tracker: Any, rng: np.random.Generator, n: int = 40
) -> dict[str, np.ndarray]:
    """Vision error of each marker over random postures and target positions in the workspace.

    The arm is reset to postures drawn uniformly within the joint limits (stick held) and the target
    to positions drawn within the stick's reach; a sample is kept when all three markers lie in the
    calibrated workspace (the :func:`calibration_grid` rectangle) and the target does not overlap
    the hand or the tip (a pose only penetration could produce). Each kept frame's marker positions
    are compared with MuJoCo's ground truth. The arm is left reset to its rest posture afterwards.

    Args:
        arm: The embodiment.
        tracker: A :class:`~bodyschema.perception.markers.MarkerTracker`.
        rng: Draws the postures and targets.
        n: Number of frames.

    Returns:
        ``{"hand", "stick_tip", "target"}`` -> errors, shape (n,), m (NaN where a marker was not
        seen, e.g. covered by the target).
    """
    lim = arm.joint_limits
    had = arm.has_stick
    cfg = arm.config
    reach = cfg.l1 + cfg.l2 + cfg.stick_length
    grid = calibration_grid(2)
    lo, hi = grid.min(axis=0), grid.max(axis=0)
    clear = cfg.target_radius + cfg.hand_radius + 0.005
    out: dict[str, list[float]] = {"hand": [], "stick_tip": [], "target": []}
    while len(out["hand"]) < int(n):
        theta = rng.uniform(lim[:, 0], lim[:, 1])
        r = rng.uniform(0.2, 1.0) * reach
        a = rng.uniform(0.0, np.pi)
        target = np.array([r * np.cos(a), r * np.sin(a)])
        arm.reset(theta, stick=True, target_xy=target)
        truth = arm.true_positions()
        pts = np.stack([truth["hand"], truth["stick_tip"], target])
        if np.any(pts < lo) or np.any(pts > hi):
            continue  # outside the calibrated workspace
        if min(np.linalg.norm(pts[:2] - target, axis=1)) < clear:
            continue  # a marker pressed into the target (only reachable by penetration)
        seen = tracker.positions(arm.camera_frame())
        for k in out:
            out[k].append(float(np.linalg.norm(seen[k] - truth[k])))
    arm.reset(stick=had)
    return {k: np.asarray(v) for k, v in out.items()}
