# PPO residual policy on ResidualGait-v0: the config of the shipped policy (training/pretrained/ppo_task_residual).
# Plain YAML; `resgait train --config FILE` reads it and command-line flags override it.
env_id: ResidualGait-v0
env_kwargs:
  model: proposed
  scenario: random
  action_mode: task         # hip and ankle offsets through IK; joint residuals learned far less (README, "Training")
  task_residual_scale: 0.03
  action_filter: 0.7       # low-pass residuals: time constant ~30 ms at 100 Hz
  zmp_sigma: 0.12          # wide kernel: keeps a gradient at the 10-15 cm double-support errors
  zmp_weight: 1.0
  tracking_weight: 0.3
  tracking_body_sigma: 0.1 # the residual may move the hip a few cm off the plan to fix the ZMP
  pitch_weight: 0.3
  action_weight: 0.05
  smoothness_weight: 0.2
  alive_weight: 0.5
seed: 0
total_timesteps: 2000000
n_envs: 4
vec_env: batch             # one mujoco.batch on all cores; the same run, bitwise, as dummy (docs/training.md)
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  gamma: 0.99
ppo:
  learning_rate: 0.0003
  n_steps: 1024            # per env: 4096 samples per update
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
policy:
  net_arch: [256, 256]
  activation: tanh
  log_std_init: -2.3       # initial std 0.1: 3 mm task-space noise
  last_layer_gain: 0.01    # the mean action starts near zero: the nominal gait
eval:
  freq: 100000             # timesteps between evaluations on the paper scenarios
  episodes: 1
  scenarios: [paper-40-0.8, paper-40-0.6, paper-50-0.8, paper-50-0.6]
checkpoint_freq: 200000
