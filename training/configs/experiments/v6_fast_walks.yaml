# One-seed pilot (2026-12-24): v6 (ppo_residual_v6.yaml) trained on random-v2-fast walks, random-v2 with a third of
# the commands' timings drawn from the fast corner (T_ss 0.35-0.5 s, T_ds 0.05-0.1 s; envs/random_walk.py), where a
# uniform draw puts about 7 % of them. v6 is 10 % above its nominal on held-out-35-0.4-0.05 (T_ss 0.4 s, T_ds 0.05 s)
# and, by hand, only 11-12 % below it on two other short-timing walks: does more training in that corner buy the
# held-out target, and what does it cost on the paper scenarios? Everything else is v6's.
init_from: ppo_residual_v1     # a shipped policy's name, or a run directory
anchor:
  kl_coef: 1.0                  # PPO loss + 1.0 x KL(warm start || policy) on the 6 task actions (per sample)
env_id: ResidualGait-v6          # v4 with the task gate, on the stepper with the backward landing weight (envs.V6_DEFAULTS)
env_kwargs:
  scenario: random-v2-fast       # the one change from v6: a third of the commands' timings in the fast corner
  start: random                 # half the episodes start from rest, half already walking
  push_impulse: [20.0, 120.0]   # N s, forward or backward with equal odds
  push_probability: 0.0005      # per control step while none acts: a push every 20 s on average
  realism: default              # sensor noise, force-sensor errors, latency and unknown ground (envs/realism.py)
  realism_randomization: true   # each magnitude drawn per episode in [0, preset]
  realism_probability: 0.5      # half the episodes clean: the policy meets clean walks as they are
seed: 0
total_timesteps: 1000000   # 10-13 min per seed on 2 cores (one training at a time)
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
