# Calibrate the default slice (configs/slice.yaml) to the paper's Table 2 force-control rows
# (SPEC section 5; table2_force_control.csv here: v, F0, SC mean and std over 40 penetrometer
# points). Every DEM run makes passes at each row's speed and each of setpoint_depths_mm; the
# depth where Fn0 equals the set point is interpolated and SC taken there (docs/calibration.md).
# Field SC is an average of single insertions, hence sc: mean_of_max. Five observations: free
# at most five parameters (here the three the compaction responds to most).
#   seedbed calibrate calibration/configs/slice_table2.yaml --out out/slice_table2.h5
scenario: ../../configs/slice.yaml
measurements:
  csv: table2_force_control.csv
  sc: mean_of_max
  setpoint_depths_mm: [20, 50, 80, 110]
parameters:
  - {name: shear_modulus, key: materials.soil.shear_modulus, lower: 3.0e5, upper: 3.0e6,
     scale: log, unit: Pa}
  - {name: surface_energy, key: contact.pairs.0.params.surface_energy, lower: 5, upper: 60,
     unit: J/m^2}
  - {name: friction, key: contact.pairs.0.friction, lower: 0.1, upper: 0.8}
design: {initial_points: 14, seed: 1}
refine: {points: 4, max_rounds: 3}
budget: {dem_runs: 34}
