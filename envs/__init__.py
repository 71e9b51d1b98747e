"""Gymnasium environments. Importing this package registers ``ResidualGait-v0`` and ``ResidualGait-v1``.

``gym.make("ResidualGait-v1")`` after ``import residual_gait.envs``, or
``gym.make("residual_gait.envs:ResidualGait-v1")`` without it (a fresh interpreter, a subprocess worker).
Both ids are the same class, :class:`residual_gait.envs.residual_gait.ResidualGaitEnv`; they differ in their defaults:

* ``ResidualGait-v0``: the class's own defaults (the open-loop proposed-model gait, joint residuals).
* ``ResidualGait-v1``: :data:`V1_DEFAULTS`, the shipped v1 residual's settings
  (``training/configs/ppo_residual_v1.yaml``): the multibody-corrected plan with the ZMP stabilizer, task-space
  residuals with a low-pass, and its reward kernel. Any keyword still overrides them.
"""

from gymnasium.envs.registration import register, registry

ENV_ID = "ResidualGait-v0"
ENV_ID_V1 = "ResidualGait-v1"
MAX_EPISODE_STEPS = 1500
"""TimeLimit: 15 s at the default 100 Hz control."""

V1_DEFAULTS = {
    "plan_correction": "multibody",
    "stabilizer": "kajita",
    "action_mode": "task",
    "task_residual_scale": 0.03,
    "action_filter": 0.7,
    "zmp_sigma": 0.06,
    "zmp_weight": 2.0,
    "alive_weight": 1.0,
    "tracking_weight": 0.3,
    "tracking_body_sigma": 0.1,
    "smoothness_weight": 0.2,
}
"""ResidualGait-v1's defaults, where they differ from the class's (see ``ResidualGaitEnv``'s Version History)."""

_ENTRY_POINT = "residual_gait.envs.residual_gait:ResidualGaitEnv"
_VECTOR_ENTRY_POINT = "residual_gait.envs.vector:ResidualGaitVectorEnv"
"""``gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")``: N robots in one ``mujoco.batch``."""
if ENV_ID not in registry:
    register(id=ENV_ID, entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
             max_episode_steps=MAX_EPISODE_STEPS)  # fmt: skip
if ENV_ID_V1 not in registry:
    register(id=ENV_ID_V1, entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
             max_episode_steps=MAX_EPISODE_STEPS, kwargs=dict(V1_DEFAULTS))  # fmt: skip

__all__ = ["ENV_ID", "ENV_ID_V1", "MAX_EPISODE_STEPS", "V1_DEFAULTS"]
