"""Gymnasium environments. Importing this package registers ``ResidualGait-v0``.

``gym.make("ResidualGait-v0")`` after ``import envs``, or
``gym.make("envs:ResidualGait-v0")`` without it.
"""

from gymnasium.envs.registration import register, registry

ENV_ID = "ResidualGait-v0"
MAX_EPISODE_STEPS = 1500
"""TimeLimit: 15 s at the default 100 Hz control."""

if ENV_ID not in registry:
    register(id=ENV_ID, entry_point="envs.residual_gait:ResidualGaitEnv", max_episode_steps=MAX_EPISODE_STEPS)

__all__ = ["ENV_ID", "MAX_EPISODE_STEPS"]
