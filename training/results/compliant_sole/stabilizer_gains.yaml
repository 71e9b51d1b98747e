# Gains of the ZMP stabilizer (envs/stabilizer.py, stabilizer="kajita") per nominal plan, SI units.
# Written by `resgait tune-stabilizer --gains-out`, env options: {'servo_feedforward': 'stance_hip', 'correction_solver': 'newton', 'sole': 'compliant'}.
multibody:
  dcm_gain:
    value: 0.0
    unit: 1/s
  foot_damping:
    value: 300.0
    unit: N m s/rad
  foot_time_constant:
    value: 0.2
    unit: s
  com_admittance:
    value: 2.0
    unit: 1/s
  com_time_constant:
    value: 0.3
    unit: s
  force_gain:
    value: 0.0003
    unit: m/(N s)
  force_time_constant:
    value: 0.3
    unit: s
  max_ankle_correction:
    value: 0.1
    unit: rad
  max_body_correction:
    value: 0.1
    unit: m
  max_height_correction:
    value: 0.01
    unit: m
  cop_margin:
    value: 0.0
    unit: m
  loaded_force:
    value: 50.0
    unit: N
