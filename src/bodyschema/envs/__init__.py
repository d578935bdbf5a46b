"""Gymnasium environments over the embodiments, registered as ``bodyschema/<Name>-v0``.

Importing this module (or calling :func:`register_envs`, which Gymnasium does through the
``gymnasium.envs`` entry point) registers every environment::

    import gymnasium as gym
    import bodyschema.envs  # noqa: F401
    env = gym.make("bodyschema/PlanarArm-v0")
"""

from __future__ import annotations

import gymnasium as gym

__all__ = ["register_envs", "ENV_IDS"]

# id -> "module:Class" entry point
ENV_IDS: dict[str, str] = {
    "bodyschema/PlanarArm-v0": "bodyschema.envs.planar_arm:PlanarArmEnv",
    "bodyschema/Fingertip-v0": "bodyschema.envs.fingertip:FingertipEnv",
    "bodyschema/Humanoid-v0": "bodyschema.envs.humanoid:HumanoidEnv",
}


def register_envs() -> None:
    """Register all bodyschema environments with Gymnasium (idempotent)."""
    for env_id, entry in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry)


register_envs()
