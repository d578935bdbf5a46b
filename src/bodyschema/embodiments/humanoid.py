"""A two-arm humanoid at a table, three objects, and a human demonstrator's arm (MuJoCo).

The body follows the paper's iCub in what matters for action mirroring: a head camera that looks
down at the table, two arms with a shoulder (yaw, pitch), an elbow and a wrist under position
servos, and two-finger hands whose inner finger pads carry three touch sensors each (the paper's
``T_ij``, finger ``i``, taxel ``j``).  A red ball, a green box and a blue bottle stand on the table.
A human demonstrator's arm and hand, with its own link lengths and appearance, enters from the
other side of the table; it is moved by its own position servos and acts on the objects only
through contacts and friction.

The class knows nothing of learning.  It moves when commanded and returns raw readings:

============================  ==============================================  ===========
reading                       meaning                                          shape
============================  ==============================================  ===========
``camera_frame()``            head camera RGB                                  (H, W, 3) u8
``segmentation()``            ground-truth labels (0 scene, 1 robot, 2 human,  (H, W) int
                              3 + k object k); for grading only
``joint_angles(arm)``         the arm's 4 joint angles [rad]                   (4,)
``joint_velocities(arm)``     their velocities [rad/s]                         (4,)
``finger_touch(arm)``         normal force on each taxel [N]                   (2, 3)
``finger_opening(arm)``       each finger's slide position [m]                 (2,)
``finger_velocities(arm)``    their velocities [m/s]                           (2,)
============================  ==============================================  ===========

Arms are named ``"left"``, ``"right"`` (the robot's) and ``"human"``.  Commands are joint
targets (``set_arm_target``) and finger openings (``set_fingers``); :meth:`posture` turns a
grasp-point location in an arm's own shoulder frame (yaw, horizontal reach, height) into joint
angles that keep the hand pointing down -- the reaching synergy built into the body.
Time follows :class:`~bodyschema.embodiments.base.MujocoBody` (``step(n)``, ``time``,
``timestep``); the head camera is an attached :class:`~bodyschema.sensors.camera.Camera`
configured by :class:`HeadCameraConfig`.  The MJCF is built by
:mod:`bodyschema.embodiments.humanoid_scene`.

World frame: origin on the table top at its centre, +x away from the robot, +z up.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from bodyschema._mujoco import load_model, mujoco
from bodyschema.config import Config, param
from bodyschema.embodiments.base import MujocoBody
from bodyschema.embodiments.humanoid_scene import (
    ARMS,
    HOME_POINTS,
    HUMAN_ARM,
    HUMAN_HAND_RGBA,
    HUMAN_LATERAL,
    HUMAN_RADIUS,
    OBJECT_HALF_HEIGHT,
    OBJECTS,
    ROBOT_ARM,
    ROBOT_ARMS,
    ROBOT_BASE,
    SHOULDER_OFFSET,
    SIDES,
    SLEEVE_RGBA,
    TABLE_Z,
    WORKSPACE,
    ArmGeometry,
    SceneConfig,
    scene_xml,
)
from bodyschema.embodiments.person import PersonBody
from bodyschema.errors import ConfigError, UnknownNameError
from bodyschema.sensors.camera import Camera

__all__ = [
    "ArmGeometry",
    "HeadCameraConfig",
    "Humanoid",
    "OBJECTS",
    "OBJECT_HALF_HEIGHT",
    "ARMS",
    "SIDES",
    "HOME_POINTS",
    "WORKSPACE",
    "HUMAN_HAND_RGBA",
    "SceneConfig",
    "image_pipeline",
]


def image_pipeline(
    frame: np.ndarray, gain: float, blur: float, noise_std: float, rng: np.random.Generator | None
) -> np.ndarray:
    """A rendered frame as a camera delivers it: gain, Gaussian blur, Gaussian noise, 8-bit clipping.

    Args:
        frame: Rendered RGB (H, W, 3) uint8.
        gain: Multiplies the intensities.
        blur: Standard deviation of the blur [px] (0: none).
        noise_std: Standard deviation of the noise [grey levels] (0: none; needs ``rng``).
        rng: Generator of the noise.

    Returns:
        RGB (H, W, 3) uint8.
    """
    img = frame.astype(np.float32) * np.float32(gain)
    if blur > 0:
        img = cv2.GaussianBlur(img, (0, 0), sigmaX=float(blur))
    if noise_std > 0:
        assert rng is not None
        img += rng.normal(0.0, noise_std, size=img.shape).astype(np.float32)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)


class HeadCameraConfig(Config):
    """The head camera: image size, field of view and frame period."""

    width: int = param(
        160,
        unit="px",
        doc="image width (the paper's iCub cameras give 320x240; 160x120 renders 3-4x faster on a CPU "
        "and perception holds up, pixel sizes scale with the width)",
        ge=64,
        le=640,
    )
    height: int = param(120, unit="px", doc="image height", ge=48, le=480)
    fovy: float = param(
        50.0, unit="deg", doc="vertical field of view (chosen to frame the table)", gt=10, lt=120
    )
    frame_interval: float = param(
        0.1,
        unit="s",
        symbol="tau",
        doc="interval between the frames the robot takes, eq. (1); 10 frames/s (paper silent)",
        gt=0.01,
        le=0.5,
    )
    gain: float = param(
        1.0,
        doc="the image pipeline's gain on the rendered intensities (a camera's auto-exposure); 1 keeps "
        "the rendering, at most 3 (the image is then mostly saturated)",
        ge=0.25,
        le=3.0,
    )
    blur: float = param(
        0.0,
        unit="px",
        doc="standard deviation of the optics' Gaussian blur (0: none); at most 3 px at 160 px wide",
        ge=0.0,
        le=3.0,
    )
    noise_std: float = param(
        0.0,
        doc="standard deviation of the sensor's Gaussian noise per pixel and channel [grey levels] "
        "(0: none); at most 40 (beyond, no edge survives)",
        ge=0.0,
        le=40.0,
    )


class Humanoid(MujocoBody):
    """The humanoid, its table, objects and the demonstrator.

    Args:
        camera: The head camera (size, field of view); :class:`HeadCameraConfig` by default.
        side: Where the demonstrator stands: ``"opposite"``, ``"left"`` or ``"right"`` (40 degrees
            round the table towards the robot's left or right).
        human_rgba: The demonstrator's hand colour (RGB or RGBA in [0, 1]).
        sleeve_rgba: The demonstrator's sleeve (upper arm, forearm) colour.
        scene: Lighting, table and distractor (:class:`SceneConfig`; the flat default by default).
        rng: Generator of the camera's sensor noise (needed when ``camera.noise_std > 0``).
        demonstrator: ``"twin"`` (arm ``"human"``, built like the robot's) or ``"person"``: a body of its
            own, ``self.person`` (:class:`PersonBody`), ``"human"`` in ``shoulder`` and contacts.
        skin_rgba: The person's face and wrists (its hands are ``human_rgba``: skin or a glove).

    Raises:
        ConfigError: For an unknown side or demonstrator, or a bad colour.
    """

    camera_name = "head_cam"

    def __init__(
        self,
        camera: HeadCameraConfig | None = None,
        *,
        side: str = "opposite",
        human_rgba: tuple[float, ...] | list[float] = HUMAN_HAND_RGBA,
        sleeve_rgba: tuple[float, ...] | list[float] = SLEEVE_RGBA,
        scene: SceneConfig | None = None,
        rng: np.random.Generator | None = None,
        demonstrator: str = "twin",
        skin_rgba: tuple[float, ...] | list[float] = HUMAN_HAND_RGBA,
    ) -> None:
        cam = camera if camera is not None else HeadCameraConfig()
        self.width, self.height, self.side = int(cam.width), int(cam.height), side
        self.cam_cfg, self.noise_rng = cam, rng
        if cam.noise_std > 0 and rng is None:
            raise ConfigError("camera.noise_std > 0 needs a noise generator: pass rng= to the Humanoid")
        xml, self._human_base, self.human_yaw = scene_xml(
            self.width, self.height, cam.fovy, side, human_rgba, sleeve_rgba, scene, demonstrator, skin_rgba
        )
        self.model = load_model(xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.arms = ARMS if demonstrator == "twin" else ROBOT_ARMS
        person = demonstrator != "twin"
        self.person = PersonBody(m, self.data, self._human_base, self.human_yaw) if person else None
        joints = ("yaw", "pitch", "elbow", "wrist")
        self._jnt = {a: [m.joint(f"{a}_{j}").id for j in joints] for a in self.arms}
        self._qadr = {a: np.array([m.jnt_qposadr[j] for j in ids]) for a, ids in self._jnt.items()}
        self._dadr = {a: np.array([m.jnt_dofadr[j] for j in ids]) for a, ids in self._jnt.items()}
        self._fq = {a: np.array([m.jnt_qposadr[m.joint(f"{a}_f{s}").id] for s in "ab"]) for a in self.arms}
        self._fd = {a: np.array([m.jnt_dofadr[m.joint(f"{a}_f{s}").id] for s in "ab"]) for a in self.arms}
        self._act = {a: np.array([m.actuator(f"{a}_{j}_servo").id for j in joints]) for a in self.arms}
        self._fact = {a: np.array([m.actuator(f"{a}_f{s}_servo").id for s in "ab"]) for a in self.arms}
        self._touch = {
            a: np.array([m.sensor_adr[m.sensor(f"{a}_T{i}{j}").id] for i in range(2) for j in range(3)])
            for a in self.arms
        }
        self._grasp_site = {a: m.site(f"{a}_grasp").id for a in self.arms}
        self._obj_body = {k: m.body(f"{k}_body").id for k in OBJECTS}
        self._obj_geom = {k: m.geom(k).id for k in OBJECTS}
        self._obj_qadr = {k: m.jnt_qposadr[m.joint(f"{k}_free").id] for k in OBJECTS}
        self._obj_dadr = {k: m.jnt_dofadr[m.joint(f"{k}_free").id] for k in OBJECTS}
        self._table_geom = m.geom("table").id
        self._finger_geoms = {a: {m.geom(f"{a}_fga").id, m.geom(f"{a}_fgb").id} for a in self.arms}
        self._hand_geoms = {a: self._finger_geoms[a] | {m.geom(f"{a}_palm").id} for a in self.arms}
        # ground-truth label of every geom: 1 robot, 2 human, 3+k object k, 0 scene
        robot_root = m.body("robot").id
        human_root = m.body("human" if self.person is None else "person").id
        self._geom_label = np.zeros(m.ngeom, dtype=np.int32)
        for g in range(m.ngeom):
            root = m.geom_bodyid[g]
            while m.body_parentid[root] != 0:
                root = m.body_parentid[root]
            if root == robot_root:
                self._geom_label[g] = 1
            elif root == human_root:
                self._geom_label[g] = 2
        for k, name in enumerate(OBJECTS):
            self._geom_label[self._obj_geom[name]] = 3 + k
        self.camera = self.attach(Camera(self.model, self.camera_name, self.width, self.height))
        self.reset()

    # ------------------------------------------------------------------ geometry
    def shoulder(self, arm: str) -> tuple[np.ndarray, float]:
        """World position of ``arm``'s shoulder [m] and the heading of its forward axis [rad]."""
        if arm == "human":  # the twin's shoulder, or the person's root
            return self._human_base.copy(), self.human_yaw
        self._check_arm(arm)
        return ROBOT_BASE + SHOULDER_OFFSET[arm], 0.0

    def body_position(self, arm: str) -> np.ndarray:
        """World position of the body ``arm`` belongs to [m]: the robot's base or the human's shoulder."""
        if arm != "human":
            self._check_arm(arm)
        return self._human_base.copy() if arm == "human" else ROBOT_BASE.copy()

    def geometry(self, arm: str) -> ArmGeometry:
        """Link lengths of ``arm``."""
        self._check_arm(arm)
        return HUMAN_ARM if arm == "human" else ROBOT_ARM

    def posture(self, arm: str, yaw: float, reach: float, height: float, tilt: float = 0.0) -> np.ndarray:
        """Joint angles that put ``arm``'s grasp point at a location in its shoulder frame.

        The hand points straight down (plus ``tilt``).  Locations out of reach are clipped to the
        reachable annulus.

        Args:
            arm: ``"left"``, ``"right"`` or ``"human"``.
            yaw: Heading of the grasp point seen from the shoulder [rad].
            reach: Horizontal distance of the grasp point from the shoulder axis [m].
            height: Height of the grasp point above the table [m].
            tilt: Extra wrist pitch [rad].

        Returns:
            Joint angles (yaw, pitch, elbow, wrist) [rad], shape (4,).
        """
        geo = self.geometry(arm)
        base, _ = self.shoulder(arm)
        dz = (height + geo.hand) - (base[2] - TABLE_Z)  # wrist height relative to the shoulder
        r = max(float(reach), 0.02)
        d = math.hypot(r, dz)
        dmax, dmin = (geo.upper + geo.fore) * 0.995, abs(geo.upper - geo.fore) + 0.05
        if d > dmax or d < dmin:
            s = min(max(d, dmin), dmax) / d
            r, dz, d = r * s, dz * s, min(max(d, dmin), dmax)
        cos_e = (d * d - geo.upper**2 - geo.fore**2) / (2 * geo.upper * geo.fore)
        elbow = math.acos(max(-1.0, min(1.0, cos_e)))
        phi = math.atan2(-dz, r)  # downward angle of the wrist seen from the shoulder
        pitch = phi - math.atan2(geo.fore * math.sin(elbow), geo.upper + geo.fore * math.cos(elbow))
        wrist = math.pi / 2 - pitch - elbow + tilt
        return np.array([yaw, pitch, elbow, wrist])

    def synergy_coords(self, arm: str, point: np.ndarray) -> np.ndarray:
        """(yaw, reach, height) of a world point in ``arm``'s shoulder frame (the args of :meth:`posture`)."""
        base, heading = self.shoulder(arm)
        rel = np.asarray(point, float)[:2] - base[:2]
        yaw = (math.atan2(rel[1], rel[0]) - heading + math.pi) % (2 * math.pi) - math.pi
        return np.array([yaw, float(np.hypot(*rel)), float(point[2]) - TABLE_Z])

    def posture_at(self, arm: str, point: np.ndarray, tilt: float = 0.0) -> np.ndarray:
        """Joint angles that put ``arm``'s grasp point at the world ``point`` [m], hand down."""
        base, heading = self.shoulder(arm)
        rel = np.asarray(point, float)[:2] - base[:2]
        yaw = math.atan2(rel[1], rel[0]) - heading
        yaw = (yaw + math.pi) % (2 * math.pi) - math.pi
        return self.posture(arm, yaw, float(np.hypot(*rel)), float(point[2]), tilt)

    # ------------------------------------------------------------------ state
    def reset(
        self,
        objects: dict[str, np.ndarray] | None = None,
        arms: dict[str, np.ndarray] | None = None,
        fingers: dict[str, float] | None = None,
    ) -> None:
        """Put the scene in a given state (objects at rest, arms at postures) and zero velocities.

        Args:
            objects: Object name -> (x, y) table position [m] (or (x, y, z)); others are parked.
            arms: Arm name -> joint angles (4,) [rad]; others at their home posture.
            fingers: Arm name -> finger opening [m]; others open.
        """
        mujoco.mj_resetData(self.model, self.data)
        d = self.data
        if self.person is not None:
            self.person.reset()
        for a in self.arms:
            q = self.home(a) if not arms or a not in arms else np.asarray(arms[a], float)
            d.qpos[self._qadr[a]] = q
            d.ctrl[self._act[a]] = q
            op = 0.05 if not fingers or a not in fingers else float(fingers[a])
            d.qpos[self._fq[a]] = op
            d.ctrl[self._fact[a]] = op
        for i, k in enumerate(OBJECTS):
            if objects and k in objects:
                p = np.asarray(objects[k], float)
                pos = np.array([p[0], p[1], p[2] if p.size > 2 else TABLE_Z + OBJECT_HALF_HEIGHT[k] + 0.0005])
            else:
                pos = self.parking(k, i)
            self.place_object(k, pos)
        mujoco.mj_forward(self.model, d)

    @staticmethod
    def parking(name: str, index: int | None = None) -> np.ndarray:
        """A resting place for an object that is not in play (on the table, off the action paths)."""
        i = OBJECTS.index(Humanoid._check_obj(name)) if index is None else index
        spots = [(0.17, 0.28), (0.24, 0.14), (0.09, 0.36)]
        x, y = spots[i]
        return np.array([x, y, TABLE_Z + OBJECT_HALF_HEIGHT[name] + 0.0005])

    def place_object(self, name: str, pos: np.ndarray) -> None:
        """Teleport object ``name`` to ``pos`` (x, y, z) [m], upright and at rest."""
        a = self._obj_qadr[self._check_obj(name)]
        self.data.qpos[a : a + 3] = pos
        self.data.qpos[a + 3 : a + 7] = (1, 0, 0, 0)
        self.data.qvel[self._obj_dadr[name] : self._obj_dadr[name] + 6] = 0.0

    def place_in_hand(self, name: str, arm: str) -> None:
        """Scene set-up: teleport object ``name`` between ``arm``'s fingers and command them closed.

        Step the physics afterwards to let the fingers close on it.
        """
        self.place_object(name, self.grasp_point(arm))
        self.set_fingers(arm, 0.0)

    def home_point(self, arm: str) -> np.ndarray:
        """Where ``arm``'s grasp point rests, world (3,) [m].

        For the demonstrator the rest point keeps its place relative to the demonstrator's own
        shoulder and heading (``HOME_POINTS["human"]`` is where it lies when the demonstrator stands
        opposite), so a demonstrator standing elsewhere rests its hand in its own frame.
        """
        self._check_arm(arm)
        if arm != "human":
            return HOME_POINTS[arm].copy()
        opposite = np.array([HUMAN_RADIUS, -HUMAN_LATERAL])  # the shoulder when standing opposite
        rel = HOME_POINTS["human"][:2] - opposite
        ang = self.human_yaw - math.pi  # rotation from the opposite stance to this one
        c, s_ = math.cos(ang), math.sin(ang)
        xy = self._human_base[:2] + np.array([c * rel[0] - s_ * rel[1], s_ * rel[0] + c * rel[1]])
        return np.array([xy[0], xy[1], HOME_POINTS["human"][2]])

    def home(self, arm: str) -> np.ndarray:
        """The arm's home posture: hand raised and retracted to the arm's own left [rad]."""
        return self.posture_at(arm, self.home_point(arm))

    def set_arm_target(self, arm: str, q: np.ndarray) -> None:
        """Command ``arm``'s joint position servos to ``q`` (4,) [rad]."""
        self.data.ctrl[self._act[self._check_arm(arm)]] = np.asarray(q, float)

    def set_fingers(self, arm: str, opening: float) -> None:
        """Command both fingers of ``arm`` to slide position ``opening`` [m] (0 closed, 0.05 open)."""
        self.data.ctrl[self._fact[self._check_arm(arm)]] = float(opening)

    # ------------------------------------------------------------------ readings
    def joint_angles(self, arm: str) -> np.ndarray:
        """Arm joint angles (yaw, pitch, elbow, wrist) [rad], shape (4,)."""
        return self.data.qpos[self._qadr[self._check_arm(arm)]].copy()

    def joint_velocities(self, arm: str) -> np.ndarray:
        """Arm joint velocities [rad/s], shape (4,)."""
        return self.data.qvel[self._dadr[self._check_arm(arm)]].copy()

    def finger_opening(self, arm: str) -> np.ndarray:
        """Slide position of the two fingers [m], shape (2,)."""
        return self.data.qpos[self._fq[self._check_arm(arm)]].copy()

    def finger_velocities(self, arm: str) -> np.ndarray:
        """Slide velocity of the two fingers [m/s], shape (2,)."""
        return self.data.qvel[self._fd[self._check_arm(arm)]].copy()

    def finger_touch(self, arm: str) -> np.ndarray:
        """Normal force on the taxels ``T_ij`` of the two fingers [N], shape (2, 3)."""
        return self.data.sensordata[self._touch[self._check_arm(arm)]].reshape(2, 3).copy()

    def grasp_point(self, arm: str) -> np.ndarray:
        """World position of the point between ``arm``'s fingers [m] (ground truth), shape (3,)."""
        return self.data.site_xpos[self._grasp_site[self._check_arm(arm)]].copy()

    def object_position(self, name: str) -> np.ndarray:
        """World position of object ``name`` [m] (ground truth), shape (3,)."""
        return self.data.xpos[self._obj_body[self._check_obj(name)]].copy()

    def object_contacts(self, name: str) -> set[str]:
        """What object ``name`` touches: any of ``"table"``, ``"<arm>_finger"``, ``"<arm>_hand"``."""
        g = self._obj_geom[self._check_obj(name)]
        out: set[str] = set()
        d = self.data
        for i in range(d.ncon):
            c = d.contact[i]
            if c.geom1 != g and c.geom2 != g:
                continue
            other = c.geom2 if c.geom1 == g else c.geom1
            if other == self._table_geom:
                out.add("table")
            if self.person is not None:
                out |= self.person.contact_labels(other)
            for a in self.arms:
                if other in self._finger_geoms[a]:
                    out.add(f"{a}_finger_{'a' if self.model.geom(other).name.endswith('a') else 'b'}")
                if other in self._hand_geoms[a]:
                    out.add(f"{a}_hand")
        return out

    def holder(self, name: str) -> str | None:
        """The arm holding object ``name`` (both fingers in contact, object off the table), else None."""
        c = self.object_contacts(name)
        for a in ARMS:  # the person's hands are "human" too (PersonBody.contact_labels)
            if f"{a}_finger_a" in c and f"{a}_finger_b" in c and "table" not in c:
                return a
        return None

    # ------------------------------------------------------------------ camera
    def camera_frame(self) -> np.ndarray:
        """The head camera's RGB image, shape (H, W, 3), uint8, top row first.

        The rendering goes through the camera's image pipeline (:func:`image_pipeline`): gain,
        optical blur and sensor noise, as configured (none by default).
        """
        frame = self.camera.frame(self.data)
        c = self.cam_cfg
        if c.gain == 1.0 and c.blur == 0.0 and c.noise_std == 0.0:
            return frame
        return image_pipeline(frame, c.gain, c.blur, c.noise_std, self.noise_rng)

    def segmentation(self) -> np.ndarray:
        """Ground-truth label image (0 scene, 1 robot, 2 human, 3+k object k), shape (H, W), int32.

        For grading perception only; nothing the robot perceives comes from here.
        """
        seg = self.camera.segmentation(self.data)
        ids, types = seg[..., 0], seg[..., 1]
        out = np.zeros(ids.shape, dtype=np.int32)
        is_geom = (types == int(mujoco.mjtObj.mjOBJ_GEOM)) & (ids >= 0)
        out[is_geom] = self._geom_label[ids[is_geom]]
        return out

    def project(self, points: np.ndarray) -> np.ndarray:
        """Pixel coordinates (u right, v down) of world points [m], shape (N, 2) from (N, 3)."""
        cam = self.model.camera(self.camera_name).id
        pos = self.data.cam_xpos[cam]
        rot = self.data.cam_xmat[cam].reshape(3, 3)
        p = (np.atleast_2d(points) - pos) @ rot  # camera frame: x right, y up, -z forward
        f = 0.5 * self.height / math.tan(math.radians(self.model.cam_fovy[cam]) / 2)
        u = self.width / 2 + f * p[:, 0] / -p[:, 2]
        v = self.height / 2 - f * p[:, 1] / -p[:, 2]
        return np.stack([u, v], axis=1)

    # ------------------------------------------------------------------ helpers
    def _check_arm(self, arm: str) -> str:
        if arm not in self.arms:
            raise UnknownNameError(f"unknown arm {arm!r}; expected one of {list(self.arms)}")
        return arm

    @staticmethod
    def _check_obj(name: str) -> str:
        if name not in OBJECTS:
            raise UnknownNameError(f"unknown object {name!r}; expected one of {list(OBJECTS)}")
        return name
