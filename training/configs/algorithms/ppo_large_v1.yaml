# PPO on ResidualGait-v1 with larger batches and more envs: a starting point for the algorithm comparison of issue
# 19, not a tuned or shipped config. Otherwise the v1 config (training/configs/ppo_residual_v1.yaml).
# ResidualGait-v1's defaults (envs.V1_DEFAULTS) are this policy's nominal and action settings: the multibody-corrected
# plan with the ZMP stabilizer, task-space residuals (3 cm) with a 0.7 low-pass, ZMP kernel 6 cm with weight 2 (alive 1). Plain YAML;
# `resgait train --config FILE` reads it and command-line flags override it.
env_id: ResidualGait-v1
env_kwargs:
  scenario: random
seed: 0
total_timesteps: 1000000
n_envs: 32
vec_env: batch            # one mujoco.batch on all cores; the same run, bitwise, as dummy (docs/training.md)
batch_threads: null       # the batch's threads (null: all cores; 1 for trials side by side in a sweep)
torch_threads: 1           # a 64-unit MLP on 2 cores: one thread beats two
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  gamma: 0.99
ppo:
  learning_rate: 0.0003
  n_steps: 256             # per env: 8192 samples per update
  batch_size: 4096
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
  log_std_init: -2.3       # initial std 0.1: 3 mm task-space noise
  last_layer_gain: 0.01    # the mean action starts near zero: the stabilized, corrected nominal
eval:
  freq: 50000              # timesteps between evaluations on the paper scenarios (the learning curve)
  episodes: 1
  scenarios: [paper-40-0.8, paper-40-0.6, paper-50-0.8, paper-50-0.6]
checkpoint_freq: 500000
