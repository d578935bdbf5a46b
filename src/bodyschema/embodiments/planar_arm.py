"""The tool-use robot: a two-link table-top arm with a switch palm, a removable stick and a camera.

The paper's robot (section 4.1, Figs. 4-6) is a small table-top humanoid with one colour camera, a
two-link manipulator moving in the horizontal plane, position-controlled servos and a palm module
with two touch switches A and B whose activation depends on the approach direction. This module
builds that robot in MuJoCo from :class:`~bodyschema.embodiments.planar_arm_mjcf.PlanarArmConfig`
(template ``planar_arm.xml`` beside this file, filled by
:func:`~bodyschema.embodiments.planar_arm_mjcf.fill_template`) and exposes its readings as methods.
It knows nothing of learning, of perception or of behaviour: the camera is an attached
:class:`~bodyschema.sensors.camera.Camera`, the switches a :class:`~bodyschema.sensors.touch.TouchSwitches`.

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
``marker_colours()``        dict of RGB   -     the colours the markers are painted with
``true_positions()``        dict of (2,)  m     hand, stick tip, target (ground truth, grading only)
``contact_events``          list          -     target contacts during the last ``step`` (grading)
``time``                    float         s     robot time
==========================  ============  ====  =================================================

Actions: ``move(command_angles (2,) rad, duration_s)`` sets the two servo targets (clipped to the
joint limits) and advances the physics ``steps_for(duration_s)`` steps; ``step(n)`` advances ``n``
physics steps with the current command (the :class:`~bodyschema.embodiments.base.Embodiment`
protocol), watching each for pad forces and target contacts, and takes one switch sample.
The scene (the experimenter's side): ``hold_stick(True/False)`` places or removes the stick,
``set_target((x, y))`` / ``hide_target()`` move the target, ``place_calibration_marker(xy)``
shows the calibration marker.

Default body (the paper gives no dimensions; a small table-top robot): l1 = l2 = 0.10 m, stick
0.12 m beyond the hand point, shoulder -30..210 deg, elbow 0..150 deg (servo travel -45..225 deg and
-160..160 deg), 2 ms physics step, servos kp = 6 N m/rad, kv = 0.1 N m s/rad (a 10 deg step
settles to 0.2 deg within one 50 ms control period; a 1 rad/s ramp lags by 0.13 deg).

Example (the tool-use experiment drives it through ``bodyschema.behaviour``)::

    import numpy as np
    from bodyschema.embodiments.planar_arm import PlanarArm

    with PlanarArm(stick_length=0.12) as arm:
        arm.reset(np.radians([60.0, 60.0]), stick=True, target_xy=(-0.1, 0.25))
        for k in range(40):                                   # 2 s of a shoulder sweep, 50 ms each
            arm.move(arm.joint_angles() + [0.02, 0.0], 0.05)
            touched = arm.palm_switches().any()
        frame = arm.camera_frame()                            # (240, 320, 3) uint8

Measured on the 2-core CPU machine (``python benchmarks/bench_planar_arm.py``, flat scene): physics
about 1.5e5 steps/s, rendering 800-1100 frames/s at 320x240, marker tracking 0.4 ms a frame; a reach
with vision at every 50 ms step runs 17-25x faster than robot time depending on the machine's load,
babbling with vision every 500 ms about 75x.  The lit scene (``lighting="lit"``, the default) renders
at 250-300 frames/s (the lamp's shadow pass), and a moving arm's exposed frame averages 1-8 renders.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from bodyschema._mujoco import load_model, mujoco
from bodyschema.config import apply_overrides
from bodyschema.embodiments.base import MujocoBody
from bodyschema.embodiments.planar_arm_mjcf import (
    ACTUATOR_NAMES,
    ARM_Z,
    BOARD_PATTERN,
    BOARD_SQUARE_M,
    BODY_NAMES,
    GEOM_NAMES,
    JOINT_NAMES,
    MARKER_DZ,
    MARKER_RGB,
    SENSOR_NAMES,
    SITE_NAMES,
    PlanarArmConfig,
    fill_template,
    geom_names,
)
from bodyschema.embodiments.planar_arm_tools import TOOL_GEOMS
from bodyschema.errors import InputError, SensorError
from bodyschema.sensors import check_finite
from bodyschema.sensors.camera import Camera
from bodyschema.sensors.exposure import Shutter
from bodyschema.sensors.lens import CameraConfig, Lens, LensConfig
from bodyschema.sensors.touch import TouchSwitches

__all__ = [
    "PlanarArmConfig",
    "PlanarArm",
    "BOARD_PATTERN",
    "BOARD_SQUARE_M",
    "ContactEvent",
    "BODY_NAMES",
    "GEOM_NAMES",
    "JOINT_NAMES",
    "ACTUATOR_NAMES",
    "SENSOR_NAMES",
    "SITE_NAMES",
]

_BAD_STATE_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
)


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


class PlanarArm(MujocoBody):
    """The simulated tool-use robot (see the module docstring for readings and actions).

    Args:
        config: Robot parameters (default :class:`PlanarArmConfig`).
        **overrides: Field overrides applied to ``config`` (validated; bad values raise
            :class:`~bodyschema.errors.ConfigError`), e.g. ``PlanarArm(stick_length=0.15)``.

    The simulation has no random element: the same commands give the same trajectory, bit for bit.
    """

    def __init__(
        self,
        config: PlanarArmConfig | None = None,
        *,
        lens: LensConfig | None = None,
        rng: np.random.Generator | None = None,
        **overrides: Any,
    ) -> None:
        cfg = config if config is not None else PlanarArmConfig()
        if overrides:
            cfg = apply_overrides(cfg, overrides)
        else:  # re-validate (a config made with model_construct skips validation)
            cfg = apply_overrides(cfg, {})
        self.config = cfg
        self.xml = fill_template(cfg)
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
        self._geom = {
            n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, n) for n in geom_names(cfg.tool_shape)
        }
        self._geom_name = {v: k for k, v in self._geom.items()}
        self._target_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "target")
        self._target_mocap = int(m.body_mocapid[self._target_body])
        self._calib_mocap = int(m.body_mocapid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "calibration")])
        self._board_mocap = int(m.body_mocapid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "board")])
        self._target_geoms = {self._geom["target_body"]}
        self._tool_geoms = [self._geom[g] for g in TOOL_GEOMS[cfg.tool_shape]]
        self._stick_bits = [(int(m.geom_contype[g]), int(m.geom_conaffinity[g])) for g in self._tool_geoms]
        self._stick_rgba = [m.geom_rgba[g].copy() for g in self._tool_geoms]
        self._tip_rgba = m.geom_rgba[self._geom["tip_marker"]].copy()
        self.joint_limits = np.array(
            [m.jnt_range[self._jnt["shoulder"]], m.jnt_range[self._jnt["elbow"]]], dtype=float
        )
        """Joint limits, shape (2, 2): rows shoulder, elbow; columns lower, upper; rad."""
        self.switches = TouchSwitches(cfg.switch_threshold_n, debounce=cfg.switch_debounce)
        self.camera = self.attach(Camera(self.model, "overhead", cfg.cam_width, cfg.cam_height))
        fovy = float(self.model.cam_fovy[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "overhead")])
        """The overhead camera (an attached sensor, closed with the body)."""
        ideal = LensConfig(distortion_k1=0.0, noise_std=0.0, lens_calibration="homography")
        self.lens = Lens(cfg.cam_width, cfg.cam_height, fovy, lens if lens is not None else ideal, rng)
        """The camera's lens and sensor applied to every frame (``lens=None``: an ideal pinhole camera)."""
        self.shutter = self._shutter(lens)
        self._has_stick = True
        self.physics_steps = 0
        self.physics_wall_s = 0.0
        self.reset()

    def _shutter(self, lens: LensConfig | None) -> Shutter:
        """The shutter of a :class:`CameraConfig` lens (its exposure), else an instantaneous one."""
        c, timed = self.config, isinstance(lens, CameraConfig)
        reach = c.l1 + c.l2 + c.stick_length  # the farthest marker from each joint's axis
        exp, sub = (lens.exposure_s, lens.exposure_max_subframes) if timed else (0.0, 1)  # type: ignore[union-attr]
        px = c.cam_view_width_m / c.cam_width
        return Shutter(exp, c.timestep, sub, px, self._qadr.tolist(), (reach, reach - c.l1))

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
        self.shutter.clear()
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

    def move(self, command_angles: ArrayLike, duration_s: float) -> None:
        """Command the servos and advance the physics for ``duration_s`` (one control period).

        Args:
            command_angles: Servo targets (theta1, theta2), rad; clipped to the joint limits (the
                clipped value is what :meth:`joint_angles` reports).
            duration_s: Robot time to advance, s (rounded to whole physics steps, at least one).

        Raises:
            InputError: If the command is not two finite angles.
            SensorError: If the simulation diverged (see :meth:`step`).
        """
        q = self._clip(np.asarray(command_angles, dtype=float))
        self._command = q
        self.data.ctrl[:] = q
        self.step(self.steps_for(duration_s))

    def step(self, n: int = 1) -> None:
        """Advance the physics ``n`` steps with the current command; one sample of the switches.

        Every physics step is watched: the pads' peak forces and the contacts with the target
        (:attr:`contact_events`) are those of these ``n`` steps, and the switches take one sample
        of the peak forces (debounce counts these samples).

        Raises:
            SensorError: If MuJoCo found the state non-finite (it resets it) or a reading is NaN.
        """
        n = int(n)
        m, d = self.model, self.data
        peak = np.zeros(2)
        events: dict[str, list[Any]] = {}
        tidx = self._touch_idx
        targets = self._target_geoms
        t0 = _time.perf_counter()
        exposed_from = n - self.shutter.keep_steps
        for k in range(n):
            mujoco.mj_step(m, d)
            if k >= exposed_from:
                self.shutter.note(d.time, d.qpos, d.mocap_pos)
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
        t = self._geom["tip_marker"]
        for g, bits, rgba in zip(self._tool_geoms, self._stick_bits, self._stick_rgba, strict=True):
            self.model.geom_contype[g], self.model.geom_conaffinity[g] = bits if held else (0, 0)
            self.model.geom_rgba[g] = rgba if held else (*rgba[:3], 0.0)
        self.model.geom_rgba[t] = self._tip_rgba if held else (*self._tip_rgba[:3], 0.0)
        self._has_stick = bool(held)
        self.shutter.clear()

    @property
    def has_stick(self) -> bool:
        """Whether the stick is in the hand."""
        return self._has_stick

    def set_target(self, xy: ArrayLike) -> None:
        """Move the target to table position ``xy`` (m, body frame)."""
        p = np.asarray(xy, dtype=float).reshape(-1)
        if p.shape != (2,) or not np.all(np.isfinite(p)):
            raise InputError(f"target position {xy!r}: expected two finite numbers (x, y) in m")
        self.data.mocap_pos[self._target_mocap] = (p[0], p[1], ARM_Z)
        self.shutter.clear()
        mujoco.mj_forward(self.model, self.data)

    def hide_target(self) -> None:
        """Move the target out of the scene (below the table, out of reach and of view)."""
        self.data.mocap_pos[self._target_mocap] = (0.0, 0.0, -1.0)
        mujoco.mj_forward(self.model, self.data)
        self.shutter.clear()

    def place_calibration_marker(self, xy: ArrayLike | None) -> None:
        """Show the calibration marker at ``xy`` (m) on the marker plane, or hide it (``None``)."""
        if xy is None:
            pos = (0.0, 0.0, -1.0)
        else:
            p = np.asarray(xy, dtype=float).reshape(2)
            pos = (float(p[0]), float(p[1]), ARM_Z + MARKER_DZ + 0.0005)
        self.data.mocap_pos[self._calib_mocap] = pos
        self.shutter.clear()
        mujoco.mj_forward(self.model, self.data)

    def target_placement(self) -> np.ndarray | None:
        """Where the target was put on the table, shape (2,), m, or ``None`` while it is hidden.

        The experimenter's own setting (what :meth:`set_target` was given), not a sensor reading.
        """
        pos = self.data.mocap_pos[self._target_mocap]
        return None if pos[2] < 0 else pos[:2].copy()

    # ------------------------------------------------------------------ readings
    def marker_colours(self) -> dict[str, tuple[float, float, float]]:
        """The colours the markers are painted with, ``{name: (r, g, b)}`` in [0, 1].

        ``hand``, ``stick_tip``, ``target`` and ``calibration``; perception turns them into
        colour bands (:func:`bodyschema.perception.markers.marker_specs`).
        """
        return dict(MARKER_RGB)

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
        """Contacts with the target during the last :meth:`step` (simulator truth: grading only)."""
        return list(self._events)

    def true_positions(self) -> dict[str, np.ndarray]:
        """Ground-truth table positions (m), ``{"hand", "stick_tip", "target"}`` each shape (2,).

        Simulator truth, for grading only; the robot perceives positions through the camera.
        """
        d = self.data
        return {
            "hand": d.sensordata[self._sensor["hand_pos"]][:2].copy(),
            "stick_tip": d.sensordata[self._sensor["tip_pos"]][:2].copy(),
            "target": d.mocap_pos[self._target_mocap][:2].copy(),
        }

    def true_jacobians(self, thetas: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """MuJoCo's Jacobians of the hand point and the tool's working end (``mj_jacSite``) at postures.

        Simulator truth, for grading only: the theory of a tool's ``J_c = J_h^-1 J_s`` from its
        geometry. Computed on a scratch copy of the state with the palm's spring at rest; the robot's
        own state is untouched.

        Args:
            thetas: Joint angles (theta1, theta2), shape (N, 2), rad.

        Returns:
            ``(J_h, J_s)``, each shape (N, 2, 2), m/rad: d(x, y) / d(theta1, theta2) of the sites
            ``hand`` and ``stick_tip``.
        """
        th = np.asarray(thetas, dtype=float).reshape(-1, 2)
        m, d = self.model, mujoco.MjData(self.model)
        sites = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, n) for n in ("hand", "stick_tip")]
        out = np.zeros((2, len(th), 2, 2))
        jacp = np.zeros((3, m.nv))
        for i, q in enumerate(th):
            d.qpos[:] = m.qpos0
            d.qpos[self._qadr] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            for k, sid in enumerate(sites):
                mujoco.mj_jacSite(m, d, jacp, None, sid)
                out[k, i] = jacp[:2][:, self._dadr]
        return out[0], out[1]

    def camera_frame(self) -> np.ndarray:
        """The overhead camera's RGB frame through its lens and shutter (the last ``exposure_s`` of motion
        integrated; instantaneous right after the scene was rearranged), (cam_height, cam_width, 3) u8."""
        states = self.shutter.states(float(self.data.time))
        raw = self.camera.exposed_frame(self.data, states) if states else self.camera.frame(self.data)
        return self.lens.apply(raw)

    def place_board(self, pos: ArrayLike | None, quat: ArrayLike = (1.0, 0.0, 0.0, 0.0)) -> None:
        """Hold the calibration checkerboard (8 x 6 squares of :data:`BOARD_SQUARE_M`, so
        :data:`BOARD_PATTERN` inner corners) with its centre at ``pos`` (x, y, z), m, and orientation
        ``quat`` (w, x, y, z), or put it away below the table (``None``)."""
        self.data.mocap_pos[self._board_mocap] = (0.0, 0.0, -1.0) if pos is None else np.asarray(pos, float)
        self.shutter.clear()
        self.data.mocap_quat[self._board_mocap] = np.asarray(quat, dtype=float)
        mujoco.mj_forward(self.model, self.data)
