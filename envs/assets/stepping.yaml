# Gains of the capture-point stepper (envs/stepping.py, stepping="capture_point") per nominal plan.
# Tuned on random walks with random pushes by `resgait tune-stepping --write` (docs/stepping.md). The multibody
# entry (the stepping comparator's) on random-envelope walks; the none entry from a first tuning on random walks.
# The multibody entry's refused_replan_fraction from `resgait tune-stepping --gains refused_replan_fraction` on the same
# walks (2026-12-23, training/results/stepping/tune_refused.json), its backward_offset_share from `resgait
# tune-stepping --gains backward_offset_share --pushed-walks 540` (2026-12-24, tune_backward_540.json: the 180 walks
# tied). ResidualGait-v2 to -v6 pin the multibody gains they were trained on (residual_gait.envs.V2_STEPPING_GAINS,
# V3_STEPPING_GAINS, V5_STEPPING_GAINS, V6_STEPPING_GAINS).
none:
  ankle_share:
    value: 0.0
    unit: '-'
  dcm_deadband:
    value: 0.01
    unit: m
  offset_weight:
    value: 0.25
    unit: '-'
  timing_weight:
    value: 100.0
    unit: 1/m^2
  replan_fraction:
    value: 0.0
    unit: '-'
multibody:
  ankle_share:
    value: 0.5
    unit: '-'
  dcm_deadband:
    value: 0.02
    unit: m
  offset_weight:
    value: 0.25
    unit: '-'
  backward_offset_share:
    value: 0.25
    unit: '-'
  timing_weight:
    value: 5.0
    unit: 1/m^2
  replan_fraction:
    value: 0.0
    unit: '-'
  max_backward_step:
    value: 0.3
    unit: m
  refused_replan_fraction:
    value: 0.25
    unit: '-'
