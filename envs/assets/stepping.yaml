# Gains of the capture-point stepper (envs/stepping.py, stepping="capture_point") per nominal plan.
# Tuned on random walks with random pushes by `resgait tune-stepping --write` (docs/stepping.md).
none:
  dcm_deadband: {value: 0.03, unit: m}
  replan_fraction: {value: 1.0, unit: "-"}
  cop_margin: {value: 0.02, unit: m}
  max_timing_shift: {value: 0.1, unit: s}
  timing_weight: {value: 1.0, unit: m^2/s^2}
multibody:
  dcm_deadband: {value: 0.03, unit: m}
  replan_fraction: {value: 1.0, unit: "-"}
  cop_margin: {value: 0.02, unit: m}
  max_timing_shift: {value: 0.1, unit: s}
  timing_weight: {value: 1.0, unit: m^2/s^2}
