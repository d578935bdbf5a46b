"""Gymnasium environment ``bodyschema/PlanarArm-v0``: touch a target with the hand (or the stick).

A thin wrapper over :class:`~bodyschema.embodiments.planar_arm.PlanarArm`: the agent moves the two
servo commands by small increments and sees what the robot sees: its commanded joint angles (the
efference copy), the two palm switches and the marker positions found in the overhead camera frame
through the camera-to-body calibration (computed once when the environment is made).

Observation, ``Box(13,)`` float32:

=====  ===============================  ====  ==========================================
index  meaning                          unit  range
=====  ===============================  ====  ==========================================
0-1    commanded joint angles theta      rad   joint limits
2-3    palm switches A, B                -     {0, 1}
4-5    hand marker (x, y), vision        m     [-1, 1] (0 when unseen)
6-7    stick-tip marker (x, y), vision   m     [-1, 1] (0 when unseen)
8-9    target marker (x, y), vision      m     [-1, 1] (0 when unseen)
10-12  hand, tip, target seen            -     {0, 1}
=====  ===============================  ====  ==========================================

Action, ``Box(2,)`` float32 in ``[-max_delta_rad, max_delta_rad]``: change of the two joint
commands for the next control period (50 ms); the command is clipped to the joint limits.

Reward: minus the seen distance (m) from the effector (the stick tip when ``use_stick``, else the
hand) to the target, plus 1 on the step a switch closes. The episode terminates when a switch
closes and is truncated after ``max_steps`` steps. The target is drawn at reset from
``self.np_random`` inside the effector's reach.

Example:
    >>> import gymnasium as gym, bodyschema  # doctest: +SKIP
    >>> env = gym.make("bodyschema/PlanarArm-v0")  # doctest: +SKIP
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from bodyschema.behaviour.calibration import calibrate_camera, marker_tracker
from bodyschema.embodiments.planar_arm import PlanarArm, PlanarArmConfig
from bodyschema.errors import ConfigError

__all__ = ["PlanarArmEnv"]


class PlanarArmEnv(gym.Env):
    """Reach-and-touch on the simulated tool-use robot (see the module docstring).

    Args:
        render_mode: ``None`` or ``"rgb_array"`` (the overhead camera frame).
        config: Robot parameters.
        use_stick: Hold the stick and reward the stick tip.
        max_delta_rad: Largest joint-command change per step, rad.
        control_dt: Control period, s.
        max_steps: Steps before truncation.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        render_mode: str | None = None,
        config: PlanarArmConfig | None = None,
        use_stick: bool = False,
        max_delta_rad: float = 0.1,
        control_dt: float = 0.05,
        max_steps: int = 200,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(
                f"render_mode={render_mode!r}: expected None or one of {self.metadata['render_modes']}"
            )
        if max_delta_rad <= 0 or control_dt <= 0 or max_steps < 1:
            raise ConfigError(
                f"max_delta_rad={max_delta_rad}, control_dt={control_dt}, max_steps={max_steps}: "
                "must be > 0, > 0 and >= 1"
            )
        self.render_mode = render_mode
        self.arm = PlanarArm(config)
        self.use_stick = bool(use_stick)
        self.arm.hold_stick(self.use_stick)
        self.tracker = marker_tracker(self.arm, calibrate_camera(self.arm))
        self.control_dt = float(control_dt)
        self.max_steps = int(max_steps)
        lim = self.arm.joint_limits
        low = np.r_[lim[:, 0], [0, 0], -np.ones(6), [0, 0, 0]].astype(np.float32)
        high = np.r_[lim[:, 1], [1, 1], np.ones(6), [1, 1, 1]].astype(np.float32)
        self.observation_space = spaces.Box(low=low, high=high, dtype=np.float32)
        self.action_space = spaces.Box(
            low=-float(max_delta_rad), high=float(max_delta_rad), shape=(2,), dtype=np.float32
        )
        cfg = self.arm.config
        self._reach = cfg.l1 + cfg.l2 + (cfg.stick_length if self.use_stick else 0.0)
        self._frame: np.ndarray | None = None
        self._steps = 0

    def _observe(self) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        self._frame = self.arm.camera_frame()
        seen = self.tracker.positions(self._frame)
        parts = [self.arm.joint_angles(), self.arm.palm_switches().astype(float)]
        flags = []
        for name in ("hand", "stick_tip", "target"):
            p = seen[name]
            ok = bool(np.all(np.isfinite(p)))
            parts.append(np.clip(p, -1.0, 1.0) if ok else np.zeros(2))
            flags.append(float(ok))
        obs = np.concatenate(parts + [np.array(flags)]).astype(np.float32)
        space = self.observation_space
        assert isinstance(space, spaces.Box)
        lo, hi = space.low, space.high
        return np.clip(obs, lo, hi), seen

    def _distance(self, seen: dict[str, np.ndarray]) -> float:
        eff = seen["stick_tip" if self.use_stick else "hand"]
        d = float(np.linalg.norm(eff - seen["target"]))
        return d if np.isfinite(d) else 1.0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode at the rest posture with a target drawn within reach.

        Args:
            seed: Seeds ``self.np_random`` (Gymnasium convention).
            options: ``{"target_xy": (x, y)}`` places the target instead of drawing it.

        Returns:
            ``(observation, info)``; ``info["true_positions"]`` holds MuJoCo's ground truth.
        """
        super().reset(seed=seed)
        if options and "target_xy" in options:
            target = np.asarray(options["target_xy"], dtype=float)
        else:
            r = self.np_random.uniform(0.45, 0.85) * self._reach
            a = np.radians(self.np_random.uniform(30.0, 150.0))
            target = np.array([r * np.cos(a), r * np.sin(a)])
        self.arm.reset(stick=self.use_stick, target_xy=target)
        self._steps = 0
        obs, seen = self._observe()
        return obs, {"true_positions": self.arm.true_positions(), "distance": self._distance(seen)}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply a joint-command change for one control period (see the module docstring)."""
        act = self.action_space
        assert isinstance(act, spaces.Box)
        a = np.clip(np.asarray(action, dtype=float).reshape(2), act.low, act.high)
        self.arm.move(self.arm.joint_angles() + a, self.control_dt)
        self._steps += 1
        obs, seen = self._observe()
        touched = bool(np.any(self.arm.palm_switches()))
        dist = self._distance(seen)
        reward = -dist + (1.0 if touched else 0.0)
        truncated = self._steps >= self.max_steps and not touched
        info = {
            "true_positions": self.arm.true_positions(),
            "distance": dist,
            "switch_forces": self.arm.switch_forces(),
        }
        return obs, float(reward), touched, truncated, info

    def render(self) -> np.ndarray | None:
        """The latest overhead frame, (H, W, 3) uint8, in ``rgb_array`` mode (else ``None``)."""
        if self.render_mode != "rgb_array":
            return None
        if self._frame is None:
            self._frame = self.arm.camera_frame()
        return self._frame.copy()

    def close(self) -> None:
        """Free the renderer (the body's attached camera)."""
        self.arm.close()
