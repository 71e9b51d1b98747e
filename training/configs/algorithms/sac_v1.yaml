# sac on ResidualGait-v1: a starting point for the algorithm comparison of issue 19, not a tuned or shipped
# config. The env, the network's start at the nominal gait and the observation normalisation are the v1 config's.
algo: sac
env_id: ResidualGait-v1
env_kwargs:
  scenario: random
seed: 0
total_timesteps: 1000000
n_envs: 16
vec_env: batch
torch_threads: 1
normalize:
  norm_obs: true
  norm_reward: false       # off-policy: the replay buffer keeps raw rewards
  clip_obs: 10.0
  gamma: 0.99
sac:
  learning_rate: 0.0003
  buffer_size: 1000000
  learning_starts: 10000
  batch_size: 256
  gamma: 0.99
  train_freq: 1            # every vector step: 16 transitions
  gradient_steps: 2
  tau: 0.005
policy:
  net_arch: [256, 256]
  activation: relu
  log_std_init: -2.3       # the actor's log std starts here: 3 mm task-space noise
  last_layer_gain: 0.01
eval:
  freq: 50000
  episodes: 1
  scenarios: [paper-40-0.8, paper-40-0.6, paper-50-0.8, paper-50-0.6]
