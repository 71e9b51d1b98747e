# PPO residual for the walking envelope: the v1 config (ppo_residual_v1.yaml) on faster random walks with pushes.
# Walks: envs.random_walk "random-envelope" (steps 0.1-0.55 m, T_ss 0.35-0.9 s: up to 1.22 m/s). Pushes: random,
# 10-50 N s for 0.1 s on the torso, starting with probability 0.003 per control step (about one per 3.4 s).
# Trained as one sweep of 3 seeds: resgait sweep --config training/configs/ppo_residual_envelope.yaml --seeds 3
env_id: ResidualGait-v1
env_kwargs:
  scenario: random-envelope
  push_impulse: [10.0, 50.0]
  push_probability: 0.003
seed: 0
total_timesteps: 3000000   # v1's learning curve flattens after about 3M steps
n_envs: 16
vec_env: batch            # one mujoco.batch on all cores; the same run, bitwise, as dummy (docs/training.md)
batch_threads: null       # the batch's threads (null: all cores; 1 for trials side by side in a sweep)
torch_threads: 1
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  gamma: 0.99
ppo:
  learning_rate: 0.0003
  n_steps: 256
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
  log_std_init: -2.3
  last_layer_gain: 0.01
eval:
  freq: 50000              # the paper scenarios, without pushes: the learning curve
  episodes: 1
  scenarios: [paper-40-0.8, paper-40-0.6, paper-50-0.8, paper-50-0.6]
checkpoint_freq: 500000
