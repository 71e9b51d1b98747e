# Pilot: the v2 config without the capture-point stepper (the step residual on the step's own plan), to choose v2's base.
# ResidualGait-v2's defaults (envs.V2_DEFAULTS) are v1's nominal, action filter and reward, plus a residual on the
# running step's landing point (+-0.25 m) and touchdown time (+-0.2 s), read every 10 control steps, on top of the
# capture-point stepper (envs/stepping.py). The training walks cover the space (random-v2: step lengths 0.1-0.55 m,
# T_ss 0.35-0.9 s, T_ds 0.05-0.3 s, never the held-out bands of pattern/scenarios.py), with random pushes and the
# realism preset drawn per episode. Plain YAML; `resgait train --config FILE` reads it and flags override it.
# Its documented results were made with the first v2 (commit 57b1b1f: no `schedule` term, no stops in random-v2);
# today's ResidualGait-v2 defaults and random-v2 walks differ, so run that commit to reproduce them.
env_id: ResidualGait-v2
env_kwargs:
  stepping: none
  stepping_gains: null          # ResidualGait-v2 pins the stepper's gains; without a stepper there are none
  scenario: random-v2
  start: random                 # half the episodes start from rest, half already walking
  push_impulse: [20.0, 120.0]   # N s, forward or backward with equal odds
  push_probability: 0.001       # per control step while none acts: a push every 10 s on average
  realism: default              # sensor noise, force-sensor errors, latency and unknown ground (envs/realism.py)
  realism_randomization: true   # each magnitude drawn per episode in [0, preset]: the policy meets clean walks too
seed: 0
total_timesteps: 2000000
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
