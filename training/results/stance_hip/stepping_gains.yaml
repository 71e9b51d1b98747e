# Gains of the capture-point stepper (envs/stepping.py, stepping="capture_point") per nominal plan.
# Written by `resgait tune-stepping --gains-out`, env options: {'servo_feedforward': 'stance_hip', 'correction_solver': 'newton', 'stabilizer_gains': 'training/results/stance_hip/stabilizer_gains.yaml'}.
# backward_offset_share 1 added by hand on 2026-12-24 (the value these ran with), so that a re-tuned committed value does not leak in.
multibody:
  ankle_share:
    value: 0.0
    unit: '-'
  dcm_deadband:
    value: 0.0
    unit: m
  offset_weight:
    value: 0.25
    unit: '-'
  backward_offset_share:
    value: 1.0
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
  dcm_bias_time:
    value: 0.0
    unit: s
  dcm_bias_window:
    value: 0.0
    unit: m
  refused_replan_fraction:  # added on 2026-12-24: the gain came later, and this file's runs had 0
    value: 0.0
    unit: '-'
