init_from: ppo_residual_v1
anchor:
  kl_coef: 1.0
env_id: ResidualGait-v6
env_kwargs:
  scenario: random-v2
  start: random
  push_impulse:
  - 20.0
  - 120.0
  push_probability: 0.0005
  realism: default
  realism_randomization: true
  realism_probability: 0.5
seed: 0
total_timesteps: 1000000
n_envs: 16
vec_env: batch
batch_threads: null
torch_threads: 1
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  gamma: 0.99
  keep_source_statistics: true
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
  net_arch:
  - 64
  - 64
  activation: tanh
  log_std_init: -2.3
  last_layer_gain: 0.01
eval:
  freq: 100000
  episodes: 1
  scenarios:
  - paper-40-0.8
  - paper-40-0.6
  - paper-50-0.8
  - paper-50-0.6
checkpoint_freq: 500000
