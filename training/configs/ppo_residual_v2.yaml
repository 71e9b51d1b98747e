# PPO stepping residual on ResidualGait-v2: the config of the shipped v2 policy (training/pretrained/ppo_residual_v2).
# ResidualGait-v2's defaults (envs.V2_DEFAULTS) are v1's nominal, action filter and reward, plus a residual on the
# running step's landing point (+-0.25 m) and touchdown time (+-0.2 s), read every 10 control steps, on top of the
# capture-point stepper (envs/stepping.py), and the reward term `schedule` (weight 0.5) for walking on the commanded
# schedule, which the changed steps otherwise lose. The training walks cover the space (random-v2: step lengths
# 0.1-0.55 m, T_ss 0.35-0.9 s, T_ds 0.05-0.3 s, never the held-out bands of pattern/scenarios.py; half of them end
# in a stop, half start from rest), with random pushes and the realism preset drawn per episode, each in about half
# the episodes: with them in every episode (experiments/v2_all_perturbed.yaml) the task residual never learned to
# cut the ZMP error on clean walks (docs/policies.md). Plain YAML; `resgait train --config FILE` reads it and flags
# override it.
env_id: ResidualGait-v2
env_kwargs:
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
