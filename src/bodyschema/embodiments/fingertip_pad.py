"""The elastomer pad of the fingertip: its contact parameters and its penetration field.

:class:`PadConfig` is the pad's one configuration (geometry, the elastomer's true Winkler modulus,
the kind of contact MuJoCo resolves); :class:`PadField` samples the pad on a regular grid and
measures, at every grid point, how deep the touched objects intrude into the undeformed pad along
its inward normal.  That field is the raw input of a tactile array mounted on the pad.  MuJoCo's
``touch_grid`` bins contact *points* (a convex cone on a pad would light a single taxel), so the
field is computed from the contacted geoms' geometry at the pose MuJoCo's contact solver settled to:
convex meshes and boxes as intersections of half-spaces, planes as half-spaces, spheres
analytically, any other geom by ray casts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator
from scipy.spatial import ConvexHull

from bodyschema._mujoco import mujoco
from bodyschema.config import Config, param
from bodyschema.errors import ConfigError

__all__ = ["PadConfig", "PadField"]


class PadConfig(Config):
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

    ``modulus`` is the physics' true value.  A tactile array mounted on the pad does not know it: it
    starts from its own nominal modulus (``sensors.tactile_array.TactileArrayConfig.nominal_modulus``)
    and finds this one by calibration against the wrist force/torque sensor.
    """

    radius_x: float = param(
        0.025,
        unit="m",
        ge=0.008,
        le=0.1,
        doc="pad curvature radius across the finger (x_f); 8-100 mm: a fingertip's range (below 8 mm the "
        "pad is narrower than the 29 mm array it carries, above 100 mm nearly flat)",
    )
    radius_y: float = param(
        0.060,
        unit="m",
        ge=0.008,
        le=0.2,
        doc="pad curvature radius along the finger (y_f); 8-200 mm (a fingertip is flatter along its axis)",
    )
    depth: float = param(
        0.020,
        unit="m",
        ge=0.005,
        le=0.05,
        doc="ellipsoid semi-axis along the pad normal; 5-50 mm: deep enough to carry the array, no "
        "deeper than the finger is long",
    )
    modulus: float = param(
        2.5e8,
        unit="Pa/m",
        ge=1.0e7,
        le=1.0e10,
        doc="the elastomer's true Winkler modulus E/t (0.75 MPa / 3 mm), the physics' value the "
        "array's calibration must find (the array starts from sensor.nominal_modulus); 1e7-1e10 "
        "spans soft silicone under a thick cover to hard rubber under a thin one",
    )
    contact: Literal["foundation", "point"] = param(
        "foundation",
        doc="pad contact in the physics: 'foundation' = MuJoCo's point contact with the elastic "
        "foundation's stiffness at the current overlap (force = modulus x overlap volume); 'point' = "
        "MuJoCo's plain point contact, whose force ignores the contact area",
    )
    solref: tuple[
        Annotated[float, Field(ge=0.001, le=0.1)],
        Annotated[float, Field(ge=0.1, le=10.0)],
    ] = param(
        (0.004, 1.0),
        doc="MuJoCo solref (time constant s, damping ratio) of the pad at unit scale; the pad has "
        "contact priority, so its values are used unmixed; time constant 1-100 ms (MuJoCo needs at "
        "least two physics steps), damping ratio 0.1-10",
    )
    solimp: tuple[
        Annotated[float, Field(ge=0.0001, le=0.9999)],
        Annotated[float, Field(ge=0.0001, le=0.9999)],
        Annotated[float, Field(ge=1e-4, le=0.05)],
        Annotated[float, Field(ge=0.0, le=1.0)],
        Annotated[float, Field(ge=1.0, le=10.0)],
    ] = param(
        (0.1, 0.95, 0.005, 0.5, 1.0),
        doc="MuJoCo solimp (d_min, d_max, width m, midpoint, power) of the pad: force grows about as the "
        "square of the penetration over 1-20 N and 13 N gives about 0.9 mm; impedances in (0, 1) as "
        "MuJoCo requires, width 0.1-50 mm, power 1-10",
    )
    grid_pitch: float = param(
        0.0007,
        unit="m",
        ge=0.0002,
        le=0.0015,
        doc="pitch of the penetration grid over the pad; 0.2-1.5 mm: finer than the 1.27 mm gap of the "
        "array's fovea, and at 0.2 mm a field already has 26 000 points per frame",
    )
    grid_half_u: float = param(
        0.0160,
        unit="m",
        ge=0.0150,
        le=0.030,
        doc="half extent of the grid across the finger; at least the array's 14.6 mm half extent",
    )
    grid_half_v: float = param(
        0.0165,
        unit="m",
        ge=0.0155,
        le=0.030,
        doc="half extent of the grid along the finger; at least the array's 15.35 mm half extent",
    )

    @model_validator(mode="after")
    def _check_solimp(self) -> PadConfig:
        if self.solimp[0] > self.solimp[1]:
            raise ValueError("solimp: d_min (first) must not exceed d_max (second)")
        return self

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


class PadField:
    """The pad's grid and the penetration of the touched geoms into the undeformed pad.

    Args:
        model: The compiled model holding the pad.
        data: Its data (read at every :meth:`compute`).
        pad: The pad's configuration (the grid and the ellipsoid).
        pad_geom: Name of the pad's geom.
        finger_body: Name of the body carrying the pad (its frame is the pad's).

    Attributes:
        grid_u: Grid coordinates across the finger, shape (nu,), m.
        grid_v: Grid coordinates along the finger, shape (nv,), m.
        cell_area: Area of one grid cell, m^2.

    Raises:
        ConfigError: If the grid extends beyond the pad.
    """

    def __init__(
        self, model: Any, data: Any, pad: PadConfig, pad_geom: str = "pad", finger_body: str = "finger"
    ) -> None:
        self.model, self.data = model, data
        self._pad_gid = model.geom(pad_geom).id
        self._finger_bid = model.body(finger_body).id
        ax, ay, az = pad.semi_axes
        self.grid_u = np.arange(-pad.grid_half_u, pad.grid_half_u + 1e-12, pad.grid_pitch)
        self.grid_v = np.arange(-pad.grid_half_v, pad.grid_half_v + 1e-12, pad.grid_pitch)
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
        self.cell_area = float(pad.grid_pitch**2)

    def points_world(self) -> tuple[np.ndarray, np.ndarray]:
        """Pad grid points and inward normals in the world frame, each shape (nv * nu, 3)."""
        rot = self.data.xmat[self._finger_bid].reshape(3, 3)
        pos = self.data.xpos[self._finger_bid]
        return self._grid_pts @ rot.T + pos, self._grid_nin @ rot.T

    def compute(self) -> np.ndarray:
        """The penetration field at the current simulation state, shape (nv, nu), m.

        Only pad points on the object's side of each contact's tangent plane are tested, and against
        the hull faces near the contact (both lose no overlap; a test checks it).
        """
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
            pen = self.geom_penetration(gid, pts, nin, cpos, reach)
            field_[near] = np.maximum(field_[near], pen)
        return field_.reshape(nv, nu)

    def geom_penetration(
        self, gid: int, pts: np.ndarray, nin: np.ndarray, cpos: np.ndarray, reach: float
    ) -> np.ndarray:
        """Depth of geom ``gid`` along the inward normals ``nin`` at world points ``pts``, shape (P,), m.

        ``cpos`` is a contact point on the geom and ``reach`` bounds the points' distance from it
        (hull faces farther away are skipped).
        """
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
