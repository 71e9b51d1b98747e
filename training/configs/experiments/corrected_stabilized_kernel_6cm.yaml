# Trial for the v1 residual: on the corrected+stabilized nominal, 6 cm ZMP kernel, weight 1 (README, "Training").
env_id: ResidualGait-v0   # v1 trials, before ResidualGait-v1 existed: every setting explicit
env_kwargs:
  model: proposed
  scenario: random
  plan_correction: multibody
  stabilizer: kajita
  action_mode: task
  task_residual_scale: 0.03
  action_filter: 0.7
  zmp_sigma: 0.06
  zmp_weight: 1.0
  tracking_weight: 0.3
  tracking_body_sigma: 0.1
  pitch_weight: 0.3
  action_weight: 0.05
  smoothness_weight: 0.2
  alive_weight: 0.5
seed: 0
total_timesteps: 400000
n_envs: 16
vec_env: dummy
torch_threads: 1
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, gamma: 0.99}
ppo: {learning_rate: 0.0003, n_steps: 256, batch_size: 1024, n_epochs: 5, gamma: 0.99, gae_lambda: 0.95, clip_range: 0.2, ent_coef: 0.0, vf_coef: 0.5, max_grad_norm: 0.5}
policy: {net_arch: [64, 64], activation: tanh, log_std_init: -2.3, last_layer_gain: 0.01}
eval: {freq: 50000, episodes: 1, scenarios: [paper-40-0.8, paper-40-0.6, paper-50-0.8, paper-50-0.6]}
checkpoint_freq: 200000
