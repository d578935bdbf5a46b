"""A fingertip with a compliant pad on a servoed six-degree-of-freedom wrist.

The body of the cutaneo-motor experiment (paper 001, Figs. 2, 7, 10).  A rigid core carries an
ellipsoidal elastomer pad; the wrist is a chain of three slides and three hinges, each driven by a
position servo (a full PUMA arm is not needed: the experiment only uses the pose of the wrist, and a
servoed six-joint wrist reproduces it without the arm's inverse kinematics).  A six-axis force/torque
sensor sits between the wrist and the finger, as the paper's Lord 30-100.  The scene holds a set of
lying aluminium-like cones with a 3 degree generatrix; any extra MJCF object can be added.

Pose and encoders (all in the world frame, SI units)::

    index  name   joint                      meaning
    0      x      slide along world x        position of the pad's pivot point (m)
    1      y      slide along world y        (m)
    2      z      slide along world z        height of the pivot point (m)
    3      gamma  hinge about world z        rotation of the finger in the table plane (rad)
    4      theta  hinge about the finger's lateral axis x_f (parallel to the cone axis) (rad)
    5      alpha  hinge about the finger's major axis y_f (rad)

The pivot is the lowest point of the undeformed pad, so theta and alpha turn the pad about its
contact point (the paper's frame "centered on the centroid of the contact", Fig. 2).  With theta =
alpha = gamma = 0 the finger's major axis y_f is along world y, perpendicular to the cones' axes.

Readings:

* :meth:`Fingertip.encoders` -- the six joint positions (the teacher of circular reaction).
* :meth:`Fingertip.wrist_wrench` -- force (N) and torque (N m) at the wrist sensor in the finger
  frame, with the finger's own weight removed (a tared sensor).
* :meth:`Fingertip.normal_force` -- the pressing force along the pad normal, N (positive pressing).
* :meth:`Fingertip.penetration_field` -- how deep the touched objects intrude into the undeformed pad
  at every point of a regular grid over the pad, m, shape ``(len(grid_v), len(grid_u))``
  (:class:`~bodyschema.embodiments.fingertip_pad.PadField`).  This is the raw input of a tactile
  array mounted on the pad.  Computed once per simulation state.
* :meth:`Fingertip.foundation_force` -- the normal force the elastomer carries with a penetration
  field (modulus times overlap volume), N; :meth:`Fingertip.contact_force` -- the force of MuJoCo's
  pad contact along the pad normal, N.
* :meth:`Fingertip.camera_frame` -- the side camera (an attached
  :class:`~bodyschema.sensors.camera.Camera` showing geom group 3, the finger's), RGB (240, 320, 3).

Commands and time (the :class:`~bodyschema.embodiments.base.Embodiment` protocol):
:meth:`Fingertip.move` servoes the wrist to a pose and lets it settle (``settle_s``);
:meth:`Fingertip.press` lowers it to a normal force; ``step(n)`` advances the physics with the
current set-points; ``time`` is the robot time since the last :meth:`Fingertip.reset`.

The pad's contact is an elastic foundation (see
:class:`~bodyschema.embodiments.fingertip_pad.PadConfig`): after every movement MuJoCo's point
contact takes the stiffness at which its force equals the foundation's over the current overlap, so
the wrist sensor feels what the pad's pressure integrates to.  A tactile array is mounted on the pad
by :class:`~bodyschema.embodiments.touch_rig.TouchRig`.

The embodiment knows nothing of learning: it moves when commanded and returns readings.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from string import Template

import numpy as np
from pydantic import Field

from bodyschema._mujoco import load_model, mujoco
from bodyschema.config import Config, param
from bodyschema.embodiments.base import MujocoBody
from bodyschema.embodiments.fingertip_pad import PadConfig, PadField
from bodyschema.errors import ConfigError, InputError, SensorError
from bodyschema.sensors.camera import Camera

__all__ = ["ConeSpec", "FingertipConfig", "PadConfig", "Fingertip", "default_cones", "JOINTS"]

JOINTS: tuple[str, ...] = ("x", "y", "z", "gamma", "theta", "alpha")
_XML = Path(__file__).with_name("fingertip.xml")
_GRAVITY = 9.81  # m/s^2


@dataclass(frozen=True)
class ConeSpec:
    """A lying truncated cone (its axis along world x).

    Attributes:
        name: Geom name.
        r_small: Radius at the narrow end, m.
        length: Length along the axis, m.
        y: World y of the axis, m.
        z: World height of the axis, m.
        x_start: World x of the narrow end, m.
        half_angle_deg: Generatrix angle (the paper's 3 degrees), degrees.
        segments: Facets around the circumference of the mesh.
    """

    name: str
    r_small: float
    length: float = 0.23
    y: float = 0.0
    z: float = 0.045
    x_start: float = -0.115
    half_angle_deg: float = 3.0
    segments: int = 128

    @property
    def r_large(self) -> float:
        """Radius at the wide end, m."""
        return self.r_small + self.length * math.tan(math.radians(self.half_angle_deg))

    def x_of_radius(self, radius: float) -> float:
        """World x where the cone has ``radius`` (m)."""
        return self.x_start + (radius - self.r_small) / math.tan(math.radians(self.half_angle_deg))

    def vertices(self) -> np.ndarray:
        """Mesh vertices in the geom frame, shape (2 * segments, 3), m."""
        phi = np.linspace(0.0, 2.0 * np.pi, self.segments, endpoint=False)
        out = []
        for x, r in ((0.0, self.r_small), (self.length, self.r_large)):
            out.append(np.stack([np.full_like(phi, x), r * np.cos(phi), r * np.sin(phi)], axis=1))
        return np.concatenate(out)


def default_cones() -> tuple[ConeSpec, ...]:
    """Two cones covering local radii 9.5-31 mm (paper Fig. 10: 10-30 mm), 3 degree generatrix."""
    return (
        ConeSpec("cone_small", r_small=0.0095, y=-0.07),
        ConeSpec("cone_large", r_small=0.0190, y=0.07),
    )


class FingertipConfig(Config):
    """The servoed wrist, its force/torque sensor and the pad (paper silent on all but the 20 N)."""

    timestep: float = param(
        0.002,
        unit="s",
        ge=2.5e-4,
        le=0.005,
        doc="physics step (stiff servos need <= 5 ms; below 0.25 ms a run takes 8x as long for nothing)",
    )
    kp_lin: float = param(
        5.0e4,
        unit="N/m",
        ge=5.0e3,
        le=2.0e5,
        doc="stiffness of the three slide servos; from 5e3 (20 N sags the wrist 4 mm, beyond the micro-"
        "movements' range) to 2e5 (omega dt = 0.7 on the 1.6 kg chain at a 2 ms step: still stable)",
    )
    kp_rot: float = param(
        200.0,
        unit="N m/rad",
        ge=20.0,
        le=1000.0,
        doc="stiffness of the three hinge servos; from 20 (the pad's torque at 20 N turns the finger "
        "by degrees) to 1000 (omega dt = 0.6 with the hinges' 0.01 kg m^2 armature at 2 ms)",
    )
    settle_s: float = param(
        0.06,
        unit="s",
        ge=0.01,
        le=1.0,
        doc="time a movement takes to settle (servo bandwidth); 10 ms is five steps of the servo's "
        "time constant at the default stiffness, 1 s is far beyond any settling and makes a paper "
        "run last 10 robot hours",
    )
    force_limit_n: float = param(
        20.0,
        unit="N",
        ge=2.0,
        le=20.0,
        paper=20.0,
        doc="safety threshold of the wrist F/T sensor (paper: 20 N, also the top of the ARTS array's "
        "0.1-20 N range); at least 2 N so that the walks' 1.5 N contact-lost limit lies below it",
    )
    pad: PadConfig = Field(default_factory=PadConfig)


class Fingertip(MujocoBody):
    """The fingertip embodiment (see the module docstring for poses and readings).

    Args:
        config: Wrist, sensor and pad (:class:`FingertipConfig`).
        cones: The cones of the scene (default: :func:`default_cones`).
        objects_xml: Extra MJCF placed in the worldbody (any static or moving objects; geoms in
            groups 0-2 are touchable; the model's compiler reads angles in radians).
    """

    def __init__(
        self,
        config: FingertipConfig | None = None,
        *,
        cones: tuple[ConeSpec, ...] | None = None,
        objects_xml: str = "",
    ) -> None:
        self.config = config or FingertipConfig()
        self.pad = self.config.pad
        self.settle_s = self.config.settle_s
        self.cones = default_cones() if cones is None else tuple(cones)
        self.objects_xml = objects_xml
        self.model = load_model(self._xml())
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._pad_gid = m.geom("pad").id
        self._finger_bid = m.body("finger").id
        self._qadr = np.array([m.joint(j).qposadr[0] for j in JOINTS])
        self._ft_force = m.sensor("wrist_force").adr[0]
        self._ft_torque = m.sensor("wrist_torque").adr[0]
        self._site = m.site("ft_sensor").id
        # mass hanging below the sensor, for taring (kg) and its centre of mass in the site frame
        self._tool_mass = float(m.body_mass[self._finger_bid])
        self.field = PadField(self.model, self.data, self.pad)
        self.grid_u, self.grid_v = self.field.grid_u, self.field.grid_v
        self.cell_area = self.field.cell_area
        # lumped foundation contact: MuJoCo's point-contact stiffness times ``contact_scale``
        tc, zeta = self.pad.solref
        self._stiffness0, self._damping0 = 1.0 / (tc * zeta) ** 2, 2.0 / tc
        self.contact_scale = 1.0
        if self.pad.contact == "foundation":
            self._set_contact_scale(1.0)
        self._state = 0  # bumped whenever the simulation state changes (keys the field cache)
        self._field_cache: tuple[int, np.ndarray] | None = None
        # the side camera; the finger's geoms are in group 3 (kept out of the touch rays): show them
        option = mujoco.MjvOption()
        option.geomgroup[3] = 1
        self.camera = self.attach(Camera(self.model, "side", 320, 240, scene_option=option))
        self.reset()

    # ------------------------------------------------------------------ model
    def _xml(self) -> str:
        assets, geoms = [], []
        for c in self.cones:
            if c.r_small <= 0 or c.length <= 0:
                raise ConfigError(f"cone {c.name!r}: radius and length must be positive")
            verts = " ".join(f"{v:.7g}" for v in c.vertices().ravel())
            assets.append(f'    <mesh name="{c.name}" vertex="{verts}"/>')
            geoms.append(
                f'    <geom name="{c.name}" class="object" type="mesh" mesh="{c.name}" '
                f'pos="{c.x_start} {c.y} {c.z}"/>'
            )
        ax, ay, az = self.pad.semi_axes
        return Template(_XML.read_text(encoding="utf-8")).substitute(
            timestep=repr(self.config.timestep),
            cone_assets="\n".join(assets),
            cone_geoms="\n".join(geoms),
            objects=self.objects_xml,
            pad_size=f"{ax:.6g} {ay:.6g} {az:.6g}",
            pad_az=f"{az:.6g}",
            pad_solref=" ".join(f"{v:g}" for v in self.pad.solref),
            pad_solimp=" ".join(f"{v:g}" for v in self.pad.solimp),
            kp_lin=f"{self.config.kp_lin:g}",
            kp_rot=f"{self.config.kp_rot:g}",
        )

    # ------------------------------------------------------------------ motion
    def reset(self, pose: np.ndarray | None = None) -> None:
        """Put the wrist at ``pose`` (default: 10 cm above the table centre) at rest.

        The state afterwards does not depend on what happened before the reset.
        """
        mujoco.mj_resetData(self.model, self.data)
        p = np.array([0.0, 0.0, 0.12, 0.0, 0.0, 0.0]) if pose is None else np.asarray(pose, float)
        self._check_pose(p)
        self.data.qpos[self._qadr] = p
        self.data.ctrl[:] = p
        if self.pad.contact == "foundation":
            self._set_contact_scale(1.0)  # a reset forgets the last contact
        mujoco.mj_forward(self.model, self.data)
        self._state += 1

    def step(self, n: int = 1) -> None:
        """Advance the physics ``n`` steps with the current set-points.

        The pad's foundation stiffness is refreshed by :meth:`move`, once per movement, not here.
        """
        super().step(n)
        self._state += 1

    def _check_pose(self, pose: np.ndarray) -> None:
        if pose.shape != (6,) or not np.all(np.isfinite(pose)):
            raise InputError(f"pose must be 6 finite numbers (x, y, z, gamma, theta, alpha), got {pose!r}")
        lo, hi = self.model.jnt_range[:6, 0], self.model.jnt_range[:6, 1]
        bad = np.flatnonzero((pose < lo) | (pose > hi))
        if bad.size:
            j = bad[0]
            raise InputError(
                f"pose {JOINTS[j]}={pose[j]:.4g} outside the wrist's range [{lo[j]:g}, {hi[j]:g}]"
            )

    def command(self) -> np.ndarray:
        """The current servo set-points, shape (6,)."""
        return self.data.ctrl[:6].copy()

    def move(self, pose: np.ndarray, duration_s: float | None = None) -> None:
        """Servo the wrist to ``pose`` and let it settle for ``duration_s`` (default ``settle_s``).

        With the foundation contact the pad's stiffness is refreshed once at the end of the movement.

        Raises:
            InputError: For a pose outside the wrist's range.
            SensorError: If the simulation diverged.
        """
        pose = np.asarray(pose, dtype=float)
        self._check_pose(pose)
        self.data.ctrl[:6] = pose
        self.step(self.steps_for(self.settle_s if duration_s is None else duration_s))
        if not np.all(np.isfinite(self.data.qpos)):
            raise SensorError("the fingertip simulation diverged (non-finite joint positions)")
        if self.pad.contact == "foundation":
            self._refresh_contact()

    # ------------------------------------------------------------------ elastic-foundation contact
    def _set_contact_scale(self, scale: float) -> None:
        # negative solref = (-stiffness, -damping): the force at a given depth scales with the
        # stiffness; damping keeps its ratio
        self.contact_scale = float(scale)
        self.model.geom_solref[self._pad_gid] = (
            -self._stiffness0 * scale,
            -self._damping0 * math.sqrt(scale),
        )

    def _refresh_contact(self) -> None:
        """Scale the point contact's stiffness to the foundation's force at the current overlap."""
        f_point = self.contact_force()
        if f_point < 0.05:
            return
        f_found = self.foundation_force(self.penetration_field())
        if f_found <= 0.0:
            return
        self._set_contact_scale(float(np.clip(self.contact_scale * f_found / f_point, 0.2, 5.0)))

    def foundation_force(self, penetration: np.ndarray) -> float:
        """Normal force an elastic foundation carries with this penetration field, N."""
        return float(self.pad.modulus * np.sum(penetration) * self.cell_area)

    def contact_force(self) -> float:
        """Force of MuJoCo's pad contacts along the pad normal (finger z), N; 0 without contact.

        The physics' own value, read from the contact solver rather than from the wrist sensor.
        """
        total = 0.0
        out = np.zeros(6)
        z_f = self.data.xmat[self._finger_bid].reshape(3, 3)[:, 2]
        for i in range(self.data.ncon):
            c = self.data.contact[i]
            if self._pad_gid in (int(c.geom[0]), int(c.geom[1])) and c.efc_address >= 0:
                mujoco.mj_contactForce(self.model, self.data, i, out)
                total += abs(float((c.frame.reshape(3, 3).T @ out[:3]) @ z_f))
        return total

    def encoders(self) -> np.ndarray:
        """Joint positions (x, y, z, gamma, theta, alpha), shape (6,), m and rad."""
        return self.data.qpos[self._qadr].copy()

    # ------------------------------------------------------------------ force/torque sensor
    def wrist_wrench(self) -> np.ndarray:
        """Tared force (N) and torque (N m) at the wrist sensor in the finger frame, shape (6,).

        The sign is that of the force the touched world exerts on the finger; the finger's own weight
        (known tool mass) is removed.
        """
        f = self.data.sensordata[self._ft_force : self._ft_force + 3]
        t = self.data.sensordata[self._ft_torque : self._ft_torque + 3]
        rot = self.data.site_xmat[self._site].reshape(3, 3)
        weight = rot.T @ np.array([0.0, 0.0, -self._tool_mass * _GRAVITY])
        # MuJoCo reports the force the parent (wrist) exerts on the child (finger); in equilibrium the
        # touched world exerts the opposite plus the weight.
        force = -(np.asarray(f) + weight)
        return np.concatenate([force, -np.asarray(t)])

    def normal_force(self) -> float:
        """Pressing force along the pad normal (finger +z), N; positive when pressing."""
        return float(self.wrist_wrench()[2])

    # ------------------------------------------------------------------ cones
    def cone_for_radius(self, radius: float) -> ConeSpec:
        """The cone of the scene whose surface has local ``radius`` (m) away from its ends.

        Raises:
            InputError: If no cone holds that radius.
        """
        margin = 0.008 * math.tan(math.radians(3.0))  # keep the pad 8 mm from the cone's ends
        for c in self.cones:
            if c.r_small + margin <= radius <= c.r_large - margin:
                return c
        spans = ", ".join(
            f"{1e3 * (c.r_small + margin):.1f}-{1e3 * (c.r_large - margin):.1f}" for c in self.cones
        )
        raise InputError(f"cone radius {1e3 * radius:.2f} mm is not in the scene (cones hold {spans} mm)")

    def standard_pose(self, radius: float, clearance: float = 0.001) -> np.ndarray:
        """Pose just above the cone point of local ``radius`` (m), pad following the generatrix.

        The finger's major axis is perpendicular to the cone axis and the pad is inclined by the
        generatrix angle (3 degrees) about its major axis, the paper's standard condition.
        """
        c = self.cone_for_radius(radius)
        beta = math.radians(c.half_angle_deg)
        x = c.x_of_radius(radius)
        # the top generatrix rises along +x by beta; a point on it at x has height z + r(x)
        return np.array([x, c.y, c.z + radius + clearance, 0.0, 0.0, -beta])

    def press(
        self,
        force: float,
        tol: float = 0.05,
        max_iter: int = 12,
        read_force: Callable[[], float] | None = None,
        touch_n: float = 0.05,
    ) -> float:
        """Lower the wrist along z until the normal force is ``force`` N (within ``tol`` N).

        Starts from the current set-point, which must be above or on the surface.  The z servo is
        a position servo, so this is an outer force loop with secant steps on the z set-point.

        Args:
            force: Target normal force, N.
            tol: Accepted force error, N.
            max_iter: Largest number of force steps.
            read_force: The force the loop acts on, N (a wrist sensor's reading); by default the
                physics' :meth:`normal_force`.
            touch_n: Force that counts as touching while descending, N (above the sensor's noise).

        Returns:
            The achieved normal force as ``read_force`` reports it, N.

        Raises:
            InputError: If ``force`` is not positive.
        """
        if not force > 0:
            raise InputError(f"press force {force} N: expected a positive force")
        normal = self.normal_force if read_force is None else read_force
        cmd = self.command()
        stiff = 1.5e4  # N/m, first guess of the series stiffness of servo and pad
        f = normal()
        if f < touch_n:  # descend in 0.5 mm steps until touching
            for _ in range(40):
                cmd[2] -= 0.0005
                self.move(cmd)
                f = normal()
                if f >= touch_n:
                    break
            else:
                raise InputError("press: no contact within 20 mm below the start pose")
        for _ in range(max_iter):
            err = force - f
            if abs(err) <= tol:
                break
            dz = float(np.clip(err / stiff, -0.0008, 0.0008))
            cmd[2] -= dz
            self.move(cmd)
            f_new = normal()
            if abs(f_new - f) > 1e-3 and abs(dz) > 1e-7:
                stiff = float(np.clip((f_new - f) / dz, 2e3, 1e5))
            f = f_new
        return f

    # ------------------------------------------------------------------ penetration field
    def grid_points_world(self) -> tuple[np.ndarray, np.ndarray]:
        """Pad grid points and inward normals in the world frame, each shape (nv * nu, 3)."""
        return self.field.points_world()

    def penetration_field(self) -> np.ndarray:
        """Depth by which touched objects intrude into the undeformed pad, shape (nv, nu), m.

        Measured along the pad's inward normal at each grid point.  Convex meshes and boxes are
        handled as intersections of half-spaces, planes as half-spaces, spheres analytically; other
        geom types by MuJoCo ray casts.  Zero where there is no contact.  The field is computed once
        per simulation state (the returned array is a fresh copy).
        """
        if self._field_cache is not None and self._field_cache[0] == self._state:
            return self._field_cache[1].copy()
        out = self.field.compute()
        self._field_cache = (self._state, out)
        return out.copy()

    # ------------------------------------------------------------------ camera
    def camera_frame(self) -> np.ndarray:
        """RGB frame of the side camera, shape (240, 320, 3), uint8 (for videos and ``render``)."""
        return self.camera.frame(self.data)

    # ------------------------------------------------------------------ ground truth
    def contact_depth(self) -> float:
        """MuJoCo's deepest pad contact penetration, m (0 without contact); ground truth only."""
        best = 0.0
        for i in range(self.data.ncon):
            c = self.data.contact[i]
            if self._pad_gid in (int(c.geom[0]), int(c.geom[1])):
                best = max(best, -float(c.dist))
        return best
