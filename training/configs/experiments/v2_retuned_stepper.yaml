# Experiment: the shipped v2's config on the re-tuned stepper (envs/assets/stepping.yaml as of 2026-12-17: tuned on
# 180 pushed walks, with steps up to 0.3 m behind the stance ankle, its gains written out below) instead of the gains
# ResidualGait-v2 pins (envs.V2_STEPPING_GAINS). Everything else is training/configs/ppo_residual_v2.yaml's. Plain
# YAML; `resgait train --config FILE` reads it and flags override it.
env_id: ResidualGait-v2
env_kwargs:
  stepping_gains:               # the re-tuned gains of envs/assets/stepping.yaml (2026-12-17), written out: a later
    ankle_share: 0.5            # re-tuning must not change what this run trained on
    dcm_deadband: 0.02
    offset_weight: 0.25
    backward_offset_share: 1.0  # as when this ran: named so that a re-tuned committed value does not leak in
    timing_weight: 5.0
    replan_fraction: 0.0
    max_backward_step: 0.3
    refused_replan_fraction: 0.0  # the run's: the committed 0.25 (2026-12-24) came later
    dcm_bias_time: 0.0
    dcm_bias_window: 0.0
  scenario: random-v2
  start: random                 # half the episodes start from rest, half already walking
  push_impulse: [20.0, 120.0]   # N s, forward or backward with equal odds
  push_probability: 0.0005      # per control step while none acts: a push every 20 s on average
  realism: default              # sensor noise, force-sensor errors, latency and unknown ground (envs/realism.py)
  realism_randomization: true   # each magnitude drawn per episode in [0, preset]
  realism_probability: 0.5      # half the episodes clean: the policy meets clean walks as they are
seed: 0
total_timesteps: 1500000   # about 25 min per seed on 2 cores (one training at a time)
n_envs: 16                 # one forward pass serves 16 envs (README, "Training speed")
vec_env: batch            # one mujoco.batch on all cores; the same run, bitwise, as dummy (docs/training.md)
batch_threads: null       # the batch's threads (null: all cores)
torch_threads: 1           # a 64-unit MLP on 2 cores: one thread beats two
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  gamma: 0.99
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
  log_std_init: -2.3       # initial std 0.1: 3 mm task-space noise, 2.5 cm and 20 ms on the step
  last_layer_gain: 0.01    # the mean action starts near zero: the stepper on the stabilized, corrected nominal
eval:
  freq: 100000             # timesteps between evaluations on the paper scenarios (the learning curve)
  episodes: 1
  scenarios: [paper-40-0.8, paper-40-0.6, paper-50-0.8, paper-50-0.6]
checkpoint_freq: 500000
