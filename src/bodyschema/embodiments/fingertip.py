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
  at every point of a regular grid over the pad, m, shape ``(len(grid_v), len(grid_u))``.  This is
  the raw input of the tactile array (MuJoCo's ``touch_grid`` bins contact *points*; a convex cone
  on a pad would light a single taxel, so the field is computed from the contacted geoms' geometry
  at the pose MuJoCo's contact solver settled to).  Computed once per simulation state.
* :meth:`Fingertip.foundation_force` -- the normal force the elastomer carries with a penetration
  field (modulus times overlap volume), N; :meth:`Fingertip.contact_force` -- the force of MuJoCo's
  pad contact along the pad normal, N.

The pad's contact is an elastic foundation (see :class:`PadSpec`): after every movement MuJoCo's
point contact takes the stiffness at which its force equals the foundation's over the current
overlap, so the wrist sensor feels what the pad's pressure integrates to.

The embodiment knows nothing of learning: it moves when commanded and returns readings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from string import Template

import numpy as np
from scipy.spatial import ConvexHull

from bodyschema._mujoco import load_model, mujoco
from bodyschema.errors import ConfigError, InputError, SensorError

__all__ = ["ConeSpec", "PadSpec", "Fingertip", "default_cones", "JOINTS"]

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


@dataclass(frozen=True)
class PadSpec:
    """The elastomer pad and its contact.

    The pad is an ellipsoid whose lowest point is the wrist pivot.  Near that point its surface is a
    paraboloid with radii ``radius_x`` across the finger and ``radius_y`` along it (a fingertip is
    flatter along its axis).

    The elastomer is an elastic (Winkler) foundation: the pressure at a pad point is ``modulus``
    times the depth by which the touched surface intrudes there, so the force it carries is the
    modulus times the overlap volume, which depends on the depth *and* on the shape of the contact
    (a 10 mm cone pressed 0.9 mm deep carries 30 % less than a 30 mm one).  MuJoCo resolves the
    contact as one soft point whose force depends on its depth only; with ``contact="foundation"``
    (default) the point's stiffness is the foundation's: after every movement the overlap volume is
    integrated over the pad grid and the stiffness scaled so that MuJoCo's contact force equals
    ``modulus`` times that volume (a lumped elastic-foundation contact; the depth law of ``solimp``
    is close to the foundation's square law, so the scale is nearly independent of depth and one
    refresh per movement keeps them together: over the experiment's frames the wrist sensor and
    the pressure integral differ by 0.02 % (median), at most 2 %).  ``contact="point"`` keeps
    MuJoCo's fixed point contact, whose force differs from the foundation's by 11 % (median) and
    up to about 40 % across the cones.
    The friction and torques of the contact remain those of the point contact.  One scale serves
    every object the pad touches at once (their total force is matched), and it is kept within
    0.2-5 times the point law; a contact beyond that shows in the force-consistency check.

    Attributes:
        radius_x: Pad curvature radius across the finger (along x_f), m.
        radius_y: Pad curvature radius along the finger's major axis (y_f), m.
        depth: Ellipsoid semi-axis along the pad normal, m.
        modulus: Winkler modulus of the elastomer (Young's modulus over thickness), Pa/m.
        contact: ``"foundation"`` or ``"point"`` (see above).
        solref: MuJoCo contact ``solref`` (time constant, damping ratio) of the pad at unit scale;
            the pad has contact priority, so its values are used unmixed.
        solimp: MuJoCo contact ``solimp`` of the pad: force grows about as the square of the
            penetration over 1-20 N and 13 N gives about 0.9 mm.
        grid_pitch: Pitch of the penetration grid over the pad, m.
        grid_half_u: Half extent of the grid across the finger, m.
        grid_half_v: Half extent of the grid along the finger, m.
    """

    radius_x: float = 0.025
    radius_y: float = 0.060
    depth: float = 0.020
    modulus: float = 2.5e8
    contact: str = "foundation"
    solref: tuple[float, float] = (0.004, 1.0)
    solimp: tuple[float, float, float, float, float] = (0.1, 0.95, 0.005, 0.5, 1.0)
    grid_pitch: float = 0.0007
    grid_half_u: float = 0.0160
    grid_half_v: float = 0.0165

    def __post_init__(self) -> None:
        if self.contact not in ("foundation", "point"):
            raise ConfigError(f"pad contact {self.contact!r}: expected 'foundation' or 'point'")
        if not self.modulus > 0:
            raise ConfigError(f"pad modulus {self.modulus} Pa/m: expected a positive value")

    @property
    def semi_axes(self) -> tuple[float, float, float]:
        """Ellipsoid semi-axes (a_x, a_y, a_z), m."""
        return (
            math.sqrt(self.radius_x * self.depth),
            math.sqrt(self.radius_y * self.depth),
            self.depth,
        )


@dataclass
class _Halfspaces:
    """A convex geom as intersection of half-spaces a . x + b <= 0 in its own frame."""

    a: np.ndarray  # (F, 3)
    b: np.ndarray  # (F,)


@dataclass
class Fingertip:
    """The fingertip embodiment (see the module docstring for poses and readings).

    Args:
        cones: The cones of the scene.
        objects_xml: Extra MJCF placed in the worldbody (any static or moving objects; geoms in
            groups 0-2 are touchable; the model's compiler reads angles in radians).
        pad: Pad geometry and its contact.
        timestep: Physics step, s.
        kp_lin: Stiffness of the three slide servos, N/m.
        kp_rot: Stiffness of the three hinge servos, N m/rad.
        settle_s: Time a movement is given to settle, s.
    """

    cones: tuple[ConeSpec, ...] = field(default_factory=default_cones)
    objects_xml: str = ""
    pad: PadSpec = field(default_factory=PadSpec)
    timestep: float = 0.002
    kp_lin: float = 5.0e4
    kp_rot: float = 200.0
    settle_s: float = 0.06

    def __post_init__(self) -> None:
        if self.timestep <= 0 or self.timestep > 0.005:
            raise ConfigError(
                f"timestep={self.timestep}: expected 0 < timestep <= 0.005 s (stiff servos need it)"
            )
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
        ax, ay, az = self.pad.semi_axes
        self._axes = np.array([ax, ay, az])
        self.grid_u = np.arange(-self.pad.grid_half_u, self.pad.grid_half_u + 1e-12, self.pad.grid_pitch)
        self.grid_v = np.arange(-self.pad.grid_half_v, self.pad.grid_half_v + 1e-12, self.pad.grid_pitch)
        uu, vv = np.meshgrid(self.grid_u, self.grid_v)  # (nv, nu)
        inside = 1.0 - (uu / ax) ** 2 - (vv / ay) ** 2
        if np.any(inside <= 0.05):
            raise ConfigError(
                "pad grid extends beyond the pad ellipsoid; enlarge pad.radius_x/radius_y or shrink the grid"
            )
        zz = az - az * np.sqrt(inside)  # pad surface height above the pivot, in the finger frame
        self._grid_pts = np.stack([uu, vv, zz], axis=-1).reshape(-1, 3)
        nrm = np.stack([uu / ax**2, vv / ay**2, (zz - az) / az**2], axis=-1).reshape(-1, 3)
        self._grid_nin = -nrm / np.linalg.norm(nrm, axis=1, keepdims=True)  # into the finger
        self._grid_pts_t = np.ascontiguousarray(self._grid_pts.T)
        self._hulls: dict[int, _Halfspaces | None] = {}
        self._pad_centre = np.array([0.0, 0.0, az])
        self.cell_area = float(self.pad.grid_pitch**2)
        # lumped foundation contact: MuJoCo's point-contact stiffness times ``contact_scale``
        tc, zeta = self.pad.solref
        self._stiffness0, self._damping0 = 1.0 / (tc * zeta) ** 2, 2.0 / tc
        self.contact_scale = 1.0
        if self.pad.contact == "foundation":
            self._set_contact_scale(1.0)
        self._state = 0  # bumped whenever the simulation state changes (keys the field cache)
        self._field_cache: tuple[int, np.ndarray] | None = None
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
            timestep=repr(self.timestep),
            cone_assets="\n".join(assets),
            cone_geoms="\n".join(geoms),
            objects=self.objects_xml,
            pad_size=f"{ax:.6g} {ay:.6g} {az:.6g}",
            pad_az=f"{az:.6g}",
            pad_solref=" ".join(f"{v:g}" for v in self.pad.solref),
            pad_solimp=" ".join(f"{v:g}" for v in self.pad.solimp),
            kp_lin=f"{self.kp_lin:g}",
            kp_rot=f"{self.kp_rot:g}",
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

    @property
    def sim_time(self) -> float:
        """Simulated robot time since the last reset, s."""
        return float(self.data.time)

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

    def move(self, pose: np.ndarray, duration: float | None = None) -> None:
        """Servo the wrist to ``pose`` and let it settle for ``duration`` s (default ``settle_s``)."""
        pose = np.asarray(pose, dtype=float)
        self._check_pose(pose)
        self.data.ctrl[:6] = pose
        n = max(1, int(round((self.settle_s if duration is None else duration) / self.timestep)))
        mujoco.mj_step(self.model, self.data, n)
        self._state += 1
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

    def press(self, force: float, tol: float = 0.05, max_iter: int = 12) -> float:
        """Lower the wrist along z until the normal force is ``force`` N (within ``tol`` N).

        Starts from the current set-point, which must be above or on the surface.  The z servo is
        a position servo, so this is an outer force loop with secant steps on the z set-point.

        Returns:
            The achieved normal force, N.

        Raises:
            InputError: If ``force`` is not positive.
        """
        if not force > 0:
            raise InputError(f"press force {force} N: expected a positive force")
        cmd = self.command()
        stiff = 1.5e4  # N/m, first guess of the series stiffness of servo and pad
        f = self.normal_force()
        if f < 0.05:  # descend in 0.5 mm steps until touching
            for _ in range(40):
                cmd[2] -= 0.0005
                self.move(cmd)
                f = self.normal_force()
                if f >= 0.05:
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
            f_new = self.normal_force()
            if abs(f_new - f) > 1e-3 and abs(dz) > 1e-7:
                stiff = float(np.clip((f_new - f) / dz, 2e3, 1e5))
            f = f_new
        return f

    # ------------------------------------------------------------------ penetration field
    def grid_points_world(self) -> tuple[np.ndarray, np.ndarray]:
        """Pad grid points and inward normals in the world frame, each shape (nv * nu, 3)."""
        rot = self.data.xmat[self._finger_bid].reshape(3, 3)
        pos = self.data.xpos[self._finger_bid]
        return self._grid_pts @ rot.T + pos, self._grid_nin @ rot.T

    def penetration_field(self) -> np.ndarray:
        """Depth by which touched objects intrude into the undeformed pad, shape (nv, nu), m.

        Measured along the pad's inward normal at each grid point.  Convex meshes and boxes are
        handled as intersections of half-spaces, planes as half-spaces, spheres analytically; other
        geom types by MuJoCo ray casts.  Zero where there is no contact.  The field is computed once
        per simulation state (the returned array is a fresh copy).
        """
        if self._field_cache is not None and self._field_cache[0] == self._state:
            return self._field_cache[1].copy()
        out = self._compute_field()
        self._field_cache = (self._state, out)
        return out.copy()

    def _compute_field(self) -> np.ndarray:
        d = self.data
        nv, nu = len(self.grid_v), len(self.grid_u)
        field_ = np.zeros(nv * nu)
        touched: dict[int, tuple[np.ndarray, np.ndarray, float]] = {}
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom[0]), int(c.geom[1])
            if self._pad_gid not in (g1, g2) or c.dist >= 0:
                continue
            other = g2 if g1 == self._pad_gid else g1
            if other not in touched or -c.dist > touched[other][2]:
                touched[other] = (c.pos.copy(), c.frame[:3].copy(), -float(c.dist))
        if not touched:
            return field_.reshape(nv, nu)
        rot = self.data.xmat[self._finger_bid].reshape(3, 3)
        org = self.data.xpos[self._finger_bid]
        for gid in sorted(touched):
            cpos, cnormal, depth = touched[gid]
            # With n pointing from the pad into the object, a convex object lies beyond its tangent
            # plane s = -depth/2 (s measured along n from the contact point, midway between the
            # surfaces): only pad points with s >= -depth/2 can be inside it (finger frame; the
            # margin absorbs the collision's tolerance).
            c_l, n_l = (cpos - org) @ rot, cnormal @ rot
            if float(n_l @ (self._pad_centre - c_l)) > 0.0:
                n_l = -n_l
            near = np.flatnonzero(n_l @ self._grid_pts_t >= float(c_l @ n_l) - (0.5 * depth + 1e-4))
            if near.size == 0:
                continue
            pts = self._grid_pts[near] @ rot.T + org
            nin = self._grid_nin[near] @ rot.T
            off = pts - cpos
            reach = math.sqrt(float(np.max(np.einsum("ij,ij->i", off, off)))) + depth
            pen = self._geom_penetration(gid, pts, nin, cpos, reach)
            field_[near] = np.maximum(field_[near], pen)
        return field_.reshape(nv, nu)

    def _geom_penetration(
        self, gid: int, pts: np.ndarray, nin: np.ndarray, cpos: np.ndarray, reach: float
    ) -> np.ndarray:
        m, d = self.model, self.data
        rot = d.geom_xmat[gid].reshape(3, 3)
        pos = d.geom_xpos[gid]
        gtype = int(m.geom_type[gid])
        out = np.zeros(len(pts))
        if gtype == mujoco.mjtGeom.mjGEOM_SPHERE:
            p, n = (pts - pos) @ rot, nin @ rot  # into the geom frame
            r = m.geom_size[gid, 0]
            pn = np.einsum("ij,ij->i", p, n)
            disc = pn**2 - (np.einsum("ij,ij->i", p, p) - r * r)
            inside = np.einsum("ij,ij->i", p, p) < r * r
            out[inside] = (-pn + np.sqrt(np.maximum(disc, 0.0)))[inside]
            return out
        hs = self._halfspaces(gid)
        if hs is None:
            return self._ray_penetration(pts, nin)
        # faces whose plane passes farther than ``reach`` from the contact cannot bound these points
        faces = np.flatnonzero(hs.a @ ((cpos - pos) @ rot) + hs.b >= -reach)
        a, b = hs.a[faces], hs.b[faces]
        # points and directions in the geom frame as columns: (F, P) arrays reduce along axis 0
        p_t = rot.T @ (pts - pos).T
        s = a @ p_t + b[:, None]  # (F, P), <= 0 inside
        inside = s.max(axis=0) <= 0.0
        if not inside.any():
            return out
        # distance along n to each face's plane; faces n moves away from (a . n <= 0) are never
        # reached (a bounded convex body always has a face ahead, so the minimum is finite)
        an = a @ (rot.T @ nin[inside].T)
        out[inside] = (-s[:, inside] / np.maximum(an, 1e-12)).min(axis=0)
        return out

    def _halfspaces(self, gid: int) -> _Halfspaces | None:
        if gid in self._hulls:
            return self._hulls[gid]
        m = self.model
        gtype = int(m.geom_type[gid])
        hs: _Halfspaces | None
        if gtype == mujoco.mjtGeom.mjGEOM_MESH:
            mid = int(m.geom_dataid[gid])
            adr, num = int(m.mesh_vertadr[mid]), int(m.mesh_vertnum[mid])
            eq = ConvexHull(np.asarray(m.mesh_vert[adr : adr + num], dtype=float)).equations
            # The hull's triangles share planes (a cone's facets and end caps, a box's faces) up to
            # the float32 rounding of MuJoCo's vertices; a convex hull has one face per outward
            # normal, so keep one triangle per normal (to 1e-4 rad: about 1 um over 10 cm).
            eq = eq[np.sort(np.unique(np.round(eq[:, :3], 4), axis=0, return_index=True)[1])]
            hs = _Halfspaces(eq[:, :3].copy(), eq[:, 3].copy())
        elif gtype == mujoco.mjtGeom.mjGEOM_BOX:
            sx, sy, sz = m.geom_size[gid]
            a = np.vstack([np.eye(3), -np.eye(3)])
            hs = _Halfspaces(a, -np.array([sx, sy, sz, sx, sy, sz]))
        elif gtype == mujoco.mjtGeom.mjGEOM_PLANE:
            hs = _Halfspaces(np.array([[0.0, 0.0, 1.0]]), np.array([0.0]))
        else:
            hs = None
        self._hulls[gid] = hs
        return hs

    def _ray_penetration(self, pts: np.ndarray, nin: np.ndarray, depth: float = 0.006) -> np.ndarray:
        """Penetration by ray casts from inside the pad outwards (any geom type; slower)."""
        m, d = self.model, self.data
        out = np.zeros(len(pts))
        group = np.array([1, 1, 1, 0, 0, 0], dtype=np.uint8)
        gid = np.zeros(1, dtype=np.int32)
        for k in range(len(pts)):
            origin = pts[k] + depth * nin[k]
            dist = mujoco.mj_ray(m, d, origin, -nin[k], group, 1, self._finger_bid, gid)
            if 0.0 <= dist < depth:
                out[k] = depth - dist
        return out

    # ------------------------------------------------------------------ camera
    def camera_frame(self, width: int = 320, height: int = 240) -> np.ndarray:
        """RGB frame of the side camera, shape (height, width, 3), uint8 (for videos)."""
        renderer = getattr(self, "_renderer", None)
        if renderer is None or (renderer.width, renderer.height) != (width, height):
            if renderer is not None:
                renderer.close()
            renderer = mujoco.Renderer(self.model, height, width)
            self._renderer = renderer
        opt = mujoco.MjvOption()
        opt.geomgroup[3] = 1  # the finger's geoms (group 3, kept out of the touch rays) are shown
        renderer.update_scene(self.data, camera="side", scene_option=opt)
        return renderer.render().copy()

    def close(self) -> None:
        """Release the renderer, if one was made."""
        renderer = getattr(self, "_renderer", None)
        if renderer is not None:
            renderer.close()
            self._renderer = None

    # ------------------------------------------------------------------ ground truth
    def contact_depth(self) -> float:
        """MuJoCo's deepest pad contact penetration, m (0 without contact); ground truth only."""
        best = 0.0
        for i in range(self.data.ncon):
            c = self.data.contact[i]
            if self._pad_gid in (int(c.geom[0]), int(c.geom[1])):
                best = max(best, -float(c.dist))
        return best
