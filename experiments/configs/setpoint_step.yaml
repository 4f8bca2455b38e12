# A set-point step on the Table 2 field (the surrogate defaults) at 0.95 m/s: F0 = 1600 N, then
# 2200 N from t = 60 s, with the paper's fuzzy controller and the PID baseline on the same field
# (same seed).
#   seedbed control experiments/configs/setpoint_step.yaml --out step.h5 --plot step_plots
run:
  speed_mps: 0.95
  track_length_m: 120
  initial_rod_mm: 285
  seed: 7
  setpoint: [{time_s: 0, setpoint_N: 1600}, {time_s: 60, setpoint_N: 2200}]
runs:
  - run: {name: step_fuzzy}
    controller: {type: fuzzy}
  - run: {name: step_pid}
    controller: {type: pid}
