"""The person demonstrator's readings and commands inside the humanoid scene.

The person's body is built by :mod:`bodyschema.embodiments.person_mjcf` and composed into the scene
by :func:`~bodyschema.embodiments.humanoid_scene.scene_xml` (``demonstrator="person"``);
:class:`~bodyschema.embodiments.humanoid.Humanoid` then exposes it as ``body.person``, a
:class:`PersonBody`.  Like the robot's arms, the person moves only through its position servos
and acts on objects only through contacts and friction.

=============================  =============================================  ============
reading (per hand)             meaning                                        shape
=============================  =============================================  ============
``joint_angles(hand)``         arm joints (:data:`ARM_JOINTS`) [rad]          (7,)
``joint_velocities(hand)``     their velocities [rad/s]                       (7,)
``finger_angles(hand)``        finger joints (:data:`FINGER_JOINTS`) [rad]    (11,)
``pad_forces(hand)``           normal force on each finger pad (thumb,        (5,)
                               index, middle, ring, little) [N]
``grasp_point(hand)``          the point between thumb and fingers, world     (3,)
                               [m] (ground truth: tests and grading)
=============================  =============================================  ============

Commands: ``set_arm_target(hand, q)`` (7 joint targets [rad]) and ``set_closure(hand, c)``
(0 open, 1 a fist, :func:`~bodyschema.embodiments.person_mjcf.closure_angles`).  ``hand`` is
``"right"`` or ``"left"``, the person's own.
"""

from __future__ import annotations

import numpy as np

from bodyschema._mujoco import mujoco
from bodyschema.embodiments.person_mjcf import (
    ARM_JOINTS,
    FINGER_JOINTS,
    FINGERS,
    HANDS,
    REST_POSTURE,
    closure_angles,
    joint_name,
    kinematic_xml,
)
from bodyschema.errors import UnknownNameError

__all__ = ["PersonBody", "HANDS", "OPEN_CLOSURE"]

OPEN_CLOSURE = 0.0  # the hand's resting closure (open pre-shape)


class PersonBody:
    """The person's joints, servos and pad sensors in a scene model.

    Args:
        model: The scene's compiled model (it holds a body named ``"person"``).
        data: The scene's data.
        base: The person's root (torso centre at table height), world (3,) [m].
        yaw: Heading of the person's forward axis [rad].
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, base: np.ndarray, yaw: float) -> None:
        self.model, self.data = model, data
        self.base, self.yaw = np.asarray(base, float).copy(), float(yaw)
        m = model

        def adr(hand: str, names: tuple[str, ...], kind: str) -> np.ndarray:
            ids = [m.joint(joint_name(hand, j)).id for j in names]
            table = m.jnt_qposadr if kind == "q" else m.jnt_dofadr
            return np.array([table[i] for i in ids])

        self._q = {h: adr(h, ARM_JOINTS, "q") for h in HANDS}
        self._dq = {h: adr(h, ARM_JOINTS, "d") for h in HANDS}
        self._fq = {h: adr(h, FINGER_JOINTS, "q") for h in HANDS}
        self._act = {
            h: np.array([m.actuator(f"{joint_name(h, j)}_servo").id for j in ARM_JOINTS]) for h in HANDS
        }
        self._fact = {
            h: np.array([m.actuator(f"{joint_name(h, j)}_servo").id for j in FINGER_JOINTS]) for h in HANDS
        }
        self._pads = {
            h: np.array([m.sensor_adr[m.sensor(f"person_{h[0]}_{f}_touch").id] for f in FINGERS])
            for h in HANDS
        }
        self._grasp = {h: m.site(f"person_{h[0]}_grasp").id for h in HANDS}
        # a servo's lag behind a moving target: (kv + joint damping) / kp [s]
        self._lag = {
            h: np.array(
                [
                    (-m.actuator_biasprm[a, 2] + m.dof_damping[m.jnt_dofadr[m.actuator_trnid[a, 0]]])
                    / m.actuator_gainprm[a, 0]
                    for a in self._act[h]
                ]
            )
            for h in HANDS
        }
        self._labels: dict[int, set[str]] = {}
        for h in HANDS:
            hand_body = m.body(f"person_{h[0]}_hand").id
            for g in range(m.ngeom):
                b = int(m.geom_bodyid[g])
                while b not in (0, hand_body):
                    b = int(m.body_parentid[b])
                if b == hand_body and m.geom_contype[g]:
                    name = m.geom(g).name
                    finger = "human_finger_a" if "_thumb_" in name else "human_finger_b"
                    self._labels[g] = {"human_hand"} | (set() if name.endswith("_palm") else {finger})

    # ------------------------------------------------------------------ state
    @staticmethod
    def rest_posture(hand: str) -> np.ndarray:
        """The arm's rest posture: hand in front of its shoulder, above the table [rad], (7,)."""
        PersonBody._check(hand)
        return REST_POSTURE.copy()

    def reset(self) -> None:
        """Both arms at rest, hands open, servos holding them (call before ``mj_forward``)."""
        d = self.data
        for h in HANDS:
            q = self.rest_posture(h)
            d.qpos[self._q[h]] = q
            d.ctrl[self._act[h]] = q
            f = closure_angles(OPEN_CLOSURE)
            d.qpos[self._fq[h]] = f
            d.ctrl[self._fact[h]] = f

    def kinematic_xml(self) -> str:
        """MJCF of the person's own arms at its place (no fingers, no servos), for inverse kinematics."""
        return kinematic_xml(self.base, self.yaw)

    # ------------------------------------------------------------------ commands
    def set_arm_target(self, hand: str, q: np.ndarray) -> None:
        """Command ``hand``'s seven arm servos to ``q`` (7,) [rad]."""
        self.data.ctrl[self._act[self._check(hand)]] = np.asarray(q, float)

    def servo_lag(self, hand: str) -> np.ndarray:
        """How far each arm servo lags behind a target moving at 1 rad/s [rad], i.e. [s], shape (7,).

        A position servo with gain ``kp``, damping ``kv`` and joint damping ``b`` settles
        ``(kv + b) / kp * dq/dt`` behind a ramp; a controller can lead its targets by that much.
        """
        return self._lag[self._check(hand)].copy()

    def set_closure(self, hand: str, closure: float) -> None:
        """Command ``hand``'s fingers to ``closure`` (0 open pre-shape, 1 a fist)."""
        self.data.ctrl[self._fact[self._check(hand)]] = closure_angles(closure)

    # ------------------------------------------------------------------ readings
    def joint_angles(self, hand: str) -> np.ndarray:
        """Arm joint angles (:data:`ARM_JOINTS`) [rad], shape (7,)."""
        return self.data.qpos[self._q[self._check(hand)]].copy()

    def joint_velocities(self, hand: str) -> np.ndarray:
        """Arm joint velocities [rad/s], shape (7,)."""
        return self.data.qvel[self._dq[self._check(hand)]].copy()

    def finger_angles(self, hand: str) -> np.ndarray:
        """Finger joint angles (:data:`FINGER_JOINTS`) [rad], shape (11,)."""
        return self.data.qpos[self._fq[self._check(hand)]].copy()

    def pad_forces(self, hand: str) -> np.ndarray:
        """Normal force on the five finger pads (thumb, index, middle, ring, little) [N], shape (5,)."""
        return self.data.sensordata[self._pads[self._check(hand)]].copy()

    def grasp_point(self, hand: str) -> np.ndarray:
        """World position of ``hand``'s grasp point [m] (ground truth), shape (3,)."""
        return self.data.site_xpos[self._grasp[self._check(hand)]].copy()

    def contact_labels(self, geom: int) -> set[str]:
        """What touching ``geom`` means, in the scene's contact names (empty if not the person's hand).

        A hand geom gives ``"human_hand"``; a thumb geom also ``"human_finger_a"`` and any other
        finger ``"human_finger_b"``, so thumb and finger on opposite sides hold, as the twin's two
        fingers do.
        """
        return self._labels.get(int(geom), set())

    @staticmethod
    def _check(hand: str) -> str:
        if hand not in HANDS:
            raise UnknownNameError(f"unknown hand {hand!r}; expected one of {list(HANDS)}")
        return hand
