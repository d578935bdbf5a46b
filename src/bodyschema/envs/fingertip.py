"""``bodyschema/Fingertip-v0``: feature-enhancement micro-movements on a cone, seen through touch.

The fingertip of the cutaneo-motor experiment pressing a cone at a random height, pose and force.
Each step is one micro-movement along alpha, theta and z (x, y and gamma are held).

Observation (``Dict``):

    key       shape     meaning
    tactile   (16, 16)  ARTS tactile frame, full-scale units in [0, 1]
    wrench    (6,)      wrist force (N) and torque (N m), finger frame, clipped to +-100

Action: ``Box(-1, 1, (3,))`` scaled to (d_alpha, d_theta, d_z) of at most (2 deg, 2 deg, 0.3 mm).

Reward: ``-(|F - F*| / F* + |c| / 5 mm)`` with F the normal force, F* the target force (13 N, the
paper's standard pressure) and c the contact centroid: press with the standard force on the centre
of the array.  The episode terminates when contact is lost or the force exceeds 20 N, and is
truncated after ``max_steps`` steps.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from bodyschema.embodiments.fingertip import Fingertip
from bodyschema.embodiments.touch_rig import TouchReading, TouchRig
from bodyschema.errors import ConfigError
from bodyschema.perception.tactile_features import ArrayFeatures, PatternFeatures
from bodyschema.sensors.tactile_array import TactileArray, TactileArrayConfig

__all__ = ["FingertipEnv"]


class FingertipEnv(gym.Env):
    """Gymnasium wrapper of the fingertip embodiment and its tactile array.

    The array is taken as calibrated: its modulus is the pad's (the experiment calibrates its own
    against the wrist sensor instead).

    Args:
        render_mode: ``None`` or ``"rgb_array"`` (320 x 240 side view).
        target_force: F*, N.
        max_steps: Steps before truncation.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 12}

    def __init__(self, render_mode: str | None = None, target_force: float = 13.0, max_steps: int = 50):
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode={render_mode!r}: expected None or 'rgb_array'")
        self.render_mode = render_mode
        self.target_force = float(target_force)
        self.max_steps = int(max_steps)
        self.finger = Fingertip()
        config = TactileArrayConfig()
        array = TactileArray(self.finger.grid_u, self.finger.grid_v, config, np.random.default_rng(0))
        array.calibrate(self.finger.pad.modulus)
        self.rig = TouchRig(self.finger, array)
        self.features = ArrayFeatures(array.layout, config.floor)
        self.scale = np.array([math.radians(2.0), math.radians(2.0), 0.0003])
        self.observation_space = spaces.Dict(
            {
                "tactile": spaces.Box(0.0, 1.0, (16, 16), dtype=np.float32),
                "wrench": spaces.Box(-100.0, 100.0, (6,), dtype=np.float32),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
        self._steps = 0
        self._touch: TouchReading | None = None

    def _obs(self, t: TouchReading) -> dict[str, np.ndarray]:
        return {
            "tactile": np.clip(t.pattern, 0.0, 1.0).astype(np.float32),
            "wrench": np.clip(self.finger.wrist_wrench(), -100.0, 100.0).astype(np.float32),
        }

    def _info(self, t: TouchReading, feats: PatternFeatures | None) -> dict[str, Any]:
        return {"force": t.force_ft, "contact": feats is not None, "episode_time": self.finger.time}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):  # type: ignore[override]
        super().reset(seed=seed)
        rng = self.np_random
        self.rig.array.rng = rng
        self.rig.array.reset_state()  # the polymer's memory of the last episode's presses
        radius = float(rng.uniform(0.011, 0.029))
        th, al = rng.uniform(-1, 1, size=2) * math.radians(3.0)
        force = float(rng.uniform(5.0, 16.0))
        self._touch = self.rig.start(radius, float(th), float(al), force)
        self._steps = 0
        return self._obs(self._touch), self._info(self._touch, self.features(self._touch.pattern))

    def step(self, action: np.ndarray):  # type: ignore[override]
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        t = self.rig.micro_move(a * self.scale)
        self._touch = t
        self._steps += 1
        f = t.force_ft
        feats = self.features(t.pattern)
        if feats is None:
            reward, terminated = -2.0, True
        else:
            c = math.hypot(feats.xc, feats.yc)
            reward = -(abs(f - self.target_force) / self.target_force + c / 0.005)
            terminated = f > self.rig.max_force
        truncated = self._steps >= self.max_steps
        return self._obs(t), float(reward), bool(terminated), bool(truncated), self._info(t, feats)

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        return self.finger.camera_frame()

    def close(self) -> None:
        self.finger.close()
