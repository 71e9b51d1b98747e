# Experiment (3 seeds): v4 with the task residual gated by the DCM (v4_task_gate.yaml) on the stepper with
# backward_offset_share 0.25, the value `resgait tune-stepping --gains backward_offset_share --pushed-walks 540` chose
# on the tuning walks (training/results/stepping/tune_backward_540.json): a backward DCM error puts a quarter of
# offset_weight's share into the landing point, so backward recovery steps go further back. By hand, the task-gate
# median seed on a stepper with share 0.5 survives the early backward 50 N s push 9 of 10 times (on its own stepper
# 1), but the mid single-support 70 N s one 1 of 10 (its step residual, trained on share 1, costs it: without it 10).
# Everything else is v4_task_gate's.
init_from: ppo_residual_v1     # a shipped policy's name, or a run directory
anchor:
  kl_coef: 1.0                  # PPO loss + 1.0 x KL(warm start || policy) on the 6 task actions (per sample)
env_id: ResidualGait-v4          # v3 with the step residual gated by the DCM (envs.V4_DEFAULTS: step_residual_gate 0.04)
env_kwargs:
  scenario: random-v2
  start: random                 # half the episodes start from rest, half already walking
  push_impulse: [20.0, 120.0]   # N s, forward or backward with equal odds
  push_probability: 0.0005      # per control step while none acts: a push every 20 s on average
  realism: default              # sensor noise, force-sensor errors, latency and unknown ground (envs/realism.py)
  realism_randomization: true   # each magnitude drawn per episode in [0, preset]
  realism_probability: 0.5      # half the episodes clean: the policy meets clean walks as they are
  task_residual_gate: 0.03      # v4_task_gate's: the task residual fades from 3 cm of DCM deviation
  stepping_gains:               # the committed gains since 2026-12-24 (envs/assets/stepping.yaml), written out
    ankle_share: 0.5
    dcm_deadband: 0.02
    offset_weight: 0.25
    backward_offset_share: 0.25  # the one change from v4_task_gate
    timing_weight: 5.0
    replan_fraction: 0.0
    max_backward_step: 0.3
    refused_replan_fraction: 0.25
    dcm_bias_time: 0.0
    dcm_bias_window: 0.0
seed: 0
total_timesteps: 1000000   # about 7 min per seed on 2 cores (one training at a time)
n_envs: 16                 # one forward pass serves 16 envs (README, "Training speed")
vec_env: batch            # one mujoco.batch on all cores; the same run, bitwise, as dummy (docs/training.md)
batch_threads: null       # the batch's threads (null: all cores)
torch_threads: 1           # a 64-unit MLP on 2 cores: one thread beats two
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  gamma: 0.99
  keep_source_statistics: true  # v1's statistics on v1's entries for the whole run (training/warm_start.py)
ppo:
  learning_rate: 0.0003
  n_steps: 256             # per env: 4096 samples per update
  batch_size: 1024
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
policy:
  net_arch: [64, 64]
  activation: tanh
  log_std_init: -2.3       # the step residual's initial std 0.1: 2.5 cm and 20 ms (the task part's is v1's)
  last_layer_gain: 0.01    # unused by the warm start: the step rows start at zero, the task rows are v1's
eval:
  freq: 100000             # timesteps between evaluations on the paper scenarios (the learning curve)
  episodes: 1
  scenarios: [paper-40-0.8, paper-40-0.6, paper-50-0.8, paper-50-0.6]
checkpoint_freq: 500000
