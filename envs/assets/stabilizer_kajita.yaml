# Gains of the ZMP stabilizer (envs/stabilizer.py, stabilizer="kajita"), SI units.
# Provisional: replaced by the result of the sweep on random walks (README, "Model-based comparators").
gains:
  dcm_gain: {value: 2.0, unit: 1/s}
  foot_damping: {value: 1000.0, unit: N m s/rad}
  foot_time_constant: {value: 1.0, unit: s}
  force_gain: {value: 0.0001, unit: m/(N s)}
  force_time_constant: {value: 0.5, unit: s}
  max_ankle_correction: {value: 0.1, unit: rad}
  max_height_correction: {value: 0.02, unit: m}
  cop_margin: {value: 0.02, unit: m}
  loaded_force: {value: 50.0, unit: N}
