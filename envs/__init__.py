"""Gymnasium environments. Importing this package registers ``ResidualGait-v0`` to ``-v6``.

``gym.make("ResidualGait-v1")`` after ``import residual_gait.envs``, or
``gym.make("residual_gait.envs:ResidualGait-v1")`` without it (a fresh interpreter, a subprocess worker).
Both ids are the same class, :class:`residual_gait.envs.residual_gait.ResidualGaitEnv`; they differ in their defaults:

* ``ResidualGait-v0``: the class's own defaults (the open-loop proposed-model gait, joint residuals).
* ``ResidualGait-v1``: :data:`V1_DEFAULTS`, the shipped v1 residual's settings
  (``training/configs/ppo_residual_v1.yaml``): the multibody-corrected plan with the ZMP stabilizer, task-space
  residuals with a low-pass, and its reward kernel.
* ``ResidualGait-v2``: :data:`V2_DEFAULTS`, the shipped v2 stepping policy's settings
  (``training/configs/ppo_residual_v2.yaml``): v1's, plus a residual on the running step's landing point and
  touchdown time (``action_mode="task+step"``, read every 10 control steps) on top of the capture-point stepper,
  and a reward term for walking on the commanded schedule (``schedule_weight=0.5``).
* ``ResidualGait-v3``: :data:`V3_DEFAULTS`, the shipped v3 stepping policy's settings
  (``training/configs/ppo_residual_v3.yaml``): v2's, on the re-tuned stepper (:data:`V3_STEPPING_GAINS`, with steps
  behind the stance ankle). The v3 policy trains warm-started from the v1 residual (``init_from``).
* ``ResidualGait-v4``: :data:`V4_DEFAULTS`, the v4 stepping policy's settings
  (``training/configs/ppo_residual_v4.yaml``): v3's, with the step residual gated by the DCM
  (``step_residual_gate=0.04``: it acts only while the measured DCM is more than 4 cm from the step's plan).
* ``ResidualGait-v5``: :data:`V5_DEFAULTS`, the v5 stepping policy's settings
  (``training/configs/ppo_residual_v5.yaml``): v4's, with the stepper's DCM bias estimate on (:data:`V5_STEPPING_GAINS`:
  ``dcm_bias_time=1`` s), so that neither the law nor the gate reads a steady offset of the measured DCM as a push.
  That offset came from the env's CoM sensors under domain randomisation, fixed on 2026-12-17 (the env's Version
  History); v5 trained without randomisation, as every shipped policy.
* ``ResidualGait-v6``: :data:`V6_DEFAULTS`, the v6 stepping policy's settings
  (``training/configs/ppo_residual_v6.yaml``): v4's, with the task residual gated by the DCM too
  (``task_residual_gate=0.03``: the six task-space offsets fade out while the measured DCM is 3-6 cm from the plan),
  on the stepper with the backward landing weight (:data:`V6_STEPPING_GAINS`: ``backward_offset_share`` 0.25 and the
  refused-step retry, the committed gains of 2026-12-24).

Any keyword still overrides an id's defaults.
"""

from gymnasium.envs.registration import register, registry

ENV_ID = "ResidualGait-v0"
ENV_ID_V1 = "ResidualGait-v1"
ENV_ID_V2 = "ResidualGait-v2"
ENV_ID_V3 = "ResidualGait-v3"
ENV_ID_V4 = "ResidualGait-v4"
ENV_ID_V5 = "ResidualGait-v5"
ENV_ID_V6 = "ResidualGait-v6"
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

V2_STEPPING_GAINS = {"ankle_share": 1.0, "dcm_deadband": 0.02, "offset_weight": 2.0, "timing_weight": 5.0,
                     "backward_offset_share": 1.0, "replan_fraction": 0.0, "max_backward_step": 0.0,
                     "refused_replan_fraction": 0.0, "dcm_bias_time": 0.0, "dcm_bias_window": 0.0}  # fmt: skip
"""The stepper's gains that the shipped v2 policy was trained on (``envs/assets/stepping.yaml`` of commit 2b83883, until
2026-12-17): pinned, so that a re-tuning of the comparator leaves v2 as it is. Every gain is named: one left out
would take the committed value. An explicit ``stepping_gains`` replaces the pin (the gains it omits are then the
committed ones)."""

V2_DEFAULTS = {
    **V1_DEFAULTS,
    "action_mode": "task+step",
    "stepping": "capture_point",
    "stepping_gains": V2_STEPPING_GAINS,
    "step_decision_period": 10,
    "schedule_weight": 0.5,
}
"""ResidualGait-v2's defaults, where they differ from the class's: v1's, with the step residual, the stepper (with
its gains pinned: :data:`V2_STEPPING_GAINS`) and the schedule term."""

_ENTRY_POINT = "residual_gait.envs.residual_gait:ResidualGaitEnv"
_VECTOR_ENTRY_POINT = "residual_gait.envs.vector:ResidualGaitVectorEnv"
"""``gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")``: N robots in one ``mujoco.batch``."""
if ENV_ID not in registry:
    register(id=ENV_ID, entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
             max_episode_steps=MAX_EPISODE_STEPS)  # fmt: skip
if ENV_ID_V1 not in registry:
    register(id=ENV_ID_V1, entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
             max_episode_steps=MAX_EPISODE_STEPS, kwargs=dict(V1_DEFAULTS))  # fmt: skip
V3_STEPPING_GAINS = {"ankle_share": 0.5, "dcm_deadband": 0.02, "offset_weight": 0.25, "timing_weight": 5.0,
                     "backward_offset_share": 1.0, "replan_fraction": 0.0, "max_backward_step": 0.3,
                     "refused_replan_fraction": 0.0, "dcm_bias_time": 0.0, "dcm_bias_window": 0.0}  # fmt: skip
"""The stepper's gains that the shipped v3 policy was trained on: ``envs/assets/stepping.yaml``'s corrected-plan entry
of 2026-12-17 (tuned on 180 pushed walks, with steps up to 0.3 m behind the stance ankle), pinned as v2's are."""

V3_DEFAULTS = {**V2_DEFAULTS, "stepping_gains": V3_STEPPING_GAINS}
"""ResidualGait-v3's defaults, where they differ from the class's: v2's, with the re-tuned stepper pinned."""

if ENV_ID_V2 not in registry:
    register(id=ENV_ID_V2, entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
             max_episode_steps=MAX_EPISODE_STEPS, kwargs=dict(V2_DEFAULTS))  # fmt: skip

if ENV_ID_V3 not in registry:
    register(id=ENV_ID_V3, entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
             max_episode_steps=MAX_EPISODE_STEPS, kwargs=dict(V3_DEFAULTS))  # fmt: skip

V4_DEFAULTS = {**V3_DEFAULTS, "step_residual_gate": 0.04}
"""ResidualGait-v4's defaults, where they differ from the class's: v3's, with the step residual gated by the DCM (on
clean walks the DCM's deviation from the plan rarely passes 4 cm, so the step residual is off there)."""

if ENV_ID_V4 not in registry:
    register(id=ENV_ID_V4, entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
             max_episode_steps=MAX_EPISODE_STEPS, kwargs=dict(V4_DEFAULTS))  # fmt: skip

V5_STEPPING_GAINS = {**V3_STEPPING_GAINS, "dcm_bias_time": 1.0}
"""v3's and v4's stepper gains with the DCM bias estimate (``dcm_bias_time`` 1 s, ``residual_gait.envs.stepping``):
with domain randomisation the measured DCM of an unpushed walk sat up to 7 cm from the plan for a whole episode,
which the law and v4's gate read as a push. The offset was the CoM sensors' error (M'/M times the CoM, fixed on
2026-12-17), not the robot's. The stepping comparator keeps 0."""

V5_DEFAULTS = {**V4_DEFAULTS, "stepping_gains": V5_STEPPING_GAINS}
"""ResidualGait-v5's defaults, where they differ from the class's: v4's, on the stepper with the DCM bias estimate."""

if ENV_ID_V5 not in registry:
    register(id=ENV_ID_V5, entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
             max_episode_steps=MAX_EPISODE_STEPS, kwargs=dict(V5_DEFAULTS))  # fmt: skip

V6_STEPPING_GAINS = {**V3_STEPPING_GAINS, "backward_offset_share": 0.25, "refused_replan_fraction": 0.25}
"""The stepper's gains that the shipped v6 policy was trained on: ``envs/assets/stepping.yaml``'s corrected-plan entry
of 2026-12-24, v3's with the refused-step retry (``refused_replan_fraction`` 0.25) and a quarter of the landing
weight on a backward DCM error (``backward_offset_share`` 0.25, chosen on 540 pushed tuning walks), pinned as v2's
are."""

V6_DEFAULTS = {**V4_DEFAULTS, "task_residual_gate": 0.03, "stepping_gains": V6_STEPPING_GAINS}
"""ResidualGait-v6's defaults, where they differ from the class's: v4's, with the task residual gated by the DCM too,
on the stepper of :data:`V6_STEPPING_GAINS`. The v6 policy trained as ``ResidualGait-v4`` with these keywords
(``training/configs/experiments/v4_backward_share.yaml``, seed 0): the same env."""

if ENV_ID_V6 not in registry:
    register(id=ENV_ID_V6, entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
             max_episode_steps=MAX_EPISODE_STEPS, kwargs=dict(V6_DEFAULTS))  # fmt: skip

__all__ = ["ENV_ID", "ENV_ID_V1", "ENV_ID_V2", "ENV_ID_V3", "ENV_ID_V4", "ENV_ID_V5", "ENV_ID_V6", "MAX_EPISODE_STEPS",
           "V1_DEFAULTS", "V2_DEFAULTS", "V2_STEPPING_GAINS", "V3_DEFAULTS", "V3_STEPPING_GAINS", "V4_DEFAULTS",
           "V5_DEFAULTS", "V5_STEPPING_GAINS", "V6_DEFAULTS", "V6_STEPPING_GAINS"]  # fmt: skip
