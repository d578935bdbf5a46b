"""Gymnasium environment ``bodyschema/Humanoid-v0``: pick up the ball with the left hand.

A thin wrapper over :class:`~bodyschema.embodiments.humanoid.Humanoid`: the agent moves the left
arm's four servo commands and its finger opening by small increments and senses what the robot
senses: the commanded joint angles (the efference copy), the finger opening and the six finger
taxels ``T_ij``.

Observation, ``Box(12,)`` float32:

=====  =================================  =====  ======================
index  meaning                            unit   range
=====  =================================  =====  ======================
0-3    commanded joint angles (left arm)  rad    joint limits
4-5    finger slide positions             m      [0, 0.06]
6-11   finger taxels T_ij (2 x 3)         N      [0, inf)
=====  =================================  =====  ======================

Action, ``Box(5,)`` float32 in ``[-1, 1]``: joint-command changes (scaled by ``max_delta_rad``)
and a finger-opening change (scaled by ``max_delta_m``) for the next control period (40 ms).

Reward: 1 on every step the ball is held by the left hand off the table, otherwise minus the
distance [m] from the grasp point to the ball.  Never terminates; truncated after ``max_steps``.
The ball's start position is drawn at reset from ``self.np_random`` round the workspace centre.
``render_mode="rgb_array"`` returns the head camera's frame.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from bodyschema.config import apply_overrides
from bodyschema.embodiments.humanoid import WORKSPACE, HeadCameraConfig, Humanoid
from bodyschema.errors import ConfigError

__all__ = ["HumanoidEnv"]


class HumanoidEnv(gym.Env):
    """Grasp-and-lift on the simulated humanoid (see the module docstring).

    Args:
        render_mode: ``None`` or ``"rgb_array"``.
        width: Camera width [px] for rendering (64-640).
        height: Camera height [px] (48-480).
        max_delta_rad: Largest joint-command change per step [rad].
        max_delta_m: Largest finger-opening change per step [m].
        max_steps: Steps before truncation.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        render_mode: str | None = None,
        width: int = 160,
        height: int = 120,
        max_delta_rad: float = 0.05,
        max_delta_m: float = 0.005,
        max_steps: int = 500,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode={render_mode!r}: expected None or 'rgb_array'")
        self.render_mode = render_mode
        camera = apply_overrides(HeadCameraConfig(), {"width": width, "height": height})
        self.body = Humanoid(camera)
        m = self.body.model
        ids = [m.joint(f"left_{j}").id for j in ("yaw", "pitch", "elbow", "wrist")]
        self._lo = m.jnt_range[ids, 0].astype(np.float64)
        self._hi = m.jnt_range[ids, 1].astype(np.float64)
        self.max_delta_rad, self.max_delta_m, self.max_steps = (
            float(max_delta_rad),
            float(max_delta_m),
            int(max_steps),
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(5,), dtype=np.float32)
        lo = np.r_[self._lo, 0.0, 0.0, np.zeros(6)].astype(np.float32)
        hi = np.r_[self._hi, 0.07, 0.07, np.full(6, 50.0)].astype(np.float32)
        self.observation_space = spaces.Box(lo, hi, dtype=np.float32)
        self._cmd = self.body.home("left")
        self._open = 0.05
        self._steps = 0

    def _obs(self) -> np.ndarray:
        b = self.body
        op = np.clip(b.finger_opening("left"), 0.0, 0.07)
        touch = np.clip(b.finger_touch("left").ravel(), 0.0, 50.0)
        return np.r_[self._cmd, op, touch].astype(np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        pos = WORKSPACE + self.np_random.uniform(-0.03, 0.03, size=2)
        self.body.reset(objects={"ball": pos})
        self._cmd = self.body.home("left")
        self._open = 0.05
        self._steps = 0
        return self._obs(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        self._cmd = np.clip(self._cmd + a[:4] * self.max_delta_rad, self._lo, self._hi)
        self._open = float(np.clip(self._open + a[4] * self.max_delta_m, 0.0, 0.06))
        self.body.set_arm_target("left", self._cmd)
        self.body.set_fingers("left", self._open)
        self.body.step(20)
        self._steps += 1
        held = self.body.holder("ball") == "left"
        reward = (
            1.0
            if held
            else -float(np.linalg.norm(self.body.grasp_point("left") - self.body.object_position("ball")))
        )
        truncated = self._steps >= self.max_steps
        return self._obs(), reward, False, truncated, {"held": held}

    def render(self) -> np.ndarray | None:
        if self.render_mode == "rgb_array":
            return self.body.camera_frame()
        return None

    def close(self) -> None:
        self.body.close()
