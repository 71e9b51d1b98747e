# Gains of the capture-point stepper (envs/stepping.py, stepping="capture_point") per nominal plan.
# Tuned on random walks with random pushes by `resgait tune-stepping --write` (docs/stepping.md). The multibody
# entry (the stepping comparator's) on random-envelope walks; the none entry from a first tuning on random walks.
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
    value: 1.0
    unit: '-'
  dcm_deadband:
    value: 0.02
    unit: m
  offset_weight:
    value: 2.0
    unit: '-'
  timing_weight:
    value: 5.0
    unit: 1/m^2
  replan_fraction:
    value: 0.0
    unit: '-'
