# Experiment (3 seeds): v4 trained on the stance-hip base: servo feed-forward with the stance hip's hold of the torso
# (servo_feedforward: stance_hip), the Newton-solved plan correction, the stabilizer's gains tuned under both
# (training/results/stance_hip/stabilizer_gains.yaml, `resgait tune-stabilizer --gains-out`) and the stepper's gains
# re-tuned under servo_feedforward: true (training/results/newton_correction/stepping_gains_options.yaml; not
# re-tuned again). v4_retuned_both.yaml with changes 1 and 3. Everything else is v4's.
# Plain YAML; `resgait train --config FILE` reads it and flags override it.
init_from: ppo_residual_v1     # a shipped policy's name, or a run directory
anchor:
  kl_coef: 1.0                  # PPO loss + 1.0 x KL(warm start || policy) on the 6 task actions (per sample)
env_id: ResidualGait-v4          # v3 with the step residual gated by the DCM (envs.V4_DEFAULTS: step_residual_gate 0.04)
env_kwargs:
  scenario: random-v2
  start: random                 # half the episodes start from rest, half already walking
  push_impulse: [20.0, 120.0]   # N s, forward or backward with equal odds
  push_probability: 0.0005      # per control step while none acts: a push every 20 s on average
  realism: default              # sensor noise, force-sensor errors, latency and unknown ground (envs/realism.py)
  realism_randomization: true   # each magnitude drawn per episode in [0, preset]
  realism_probability: 0.5      # half the episodes clean: the policy meets clean walks as they are
  servo_feedforward: stance_hip # change 1 from v4: the legs' inverse dynamics, the targets' rate and the stance hip's hold
  correction_solver: newton     # change 2: the multibody correction solved by Newton passes
  stabilizer_gains:             # change 3: the sweep's best under these options (training/results/stance_hip/)
    dcm_gain: 1.0
    foot_damping: 30000.0
    foot_time_constant: 0.2
    com_admittance: 1.0
    com_time_constant: 0.3
    force_gain: 0.0003
    force_time_constant: 0.3
    max_ankle_correction: 0.1
    max_body_correction: 0.1
    max_height_correction: 0.01
    cop_margin: 0.0
    loaded_force: 50.0
  stepping_gains:               # change 4: the stepper's re-tuned with servo_feedforward: true (not again)
    ankle_share: 0.25
    dcm_deadband: 0.02
    offset_weight: 0.0
    backward_offset_share: 1.0  # as when this ran: named so that a re-tuned committed value does not leak in
    timing_weight: 1.0
    replan_fraction: 0.0
    max_backward_step: 0.3
    refused_replan_fraction: 0.0  # the run's: the committed 0.25 (2026-12-24) came later
    dcm_bias_time: 0.0
    dcm_bias_window: 0.0
seed: 0
total_timesteps: 1000000   # 10-11 min per seed on 2 cores here (one training at a time)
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
