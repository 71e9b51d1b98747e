# Gains of the capture-point stepper (envs/stepping.py, stepping="capture_point") per nominal plan.
# Written by `resgait tune-stepping --gains-out`, env options: none; tuning: {'pushed_walks': 540, 'start_gains': 'runs/start_window.yaml'}.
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
  dcm_bias_time:
    value: 1.0
    unit: s
  dcm_bias_window:
    value: 0.02
    unit: m
