# `seedbed calibrate` end to end in minutes on the tiny scenario (scenario.yaml here): two free
# parameters fitted to the paper's SC and Fn0 curves at two shallow depths. The bed is far too
# small for the paper's numbers to be reachable; it shows the machinery (design, surrogates,
# least squares, confirmation, refinement, uncertainty, material file, plots).
#   seedbed calibrate calibration/configs/tiny/calibrate.yaml --out out/tiny_calib.h5
scenario: scenario.yaml
measurements:
  curves: paper
  speeds_mps: [1.0]
  depths_mm: [10, 20]
  observe: [SC_kPa, Fn0_N]
  relative_std: 0.1
parameters:
  - {name: shear_modulus, key: materials.soil.shear_modulus, lower: 6.0e5, upper: 4.0e6,
     scale: log, unit: Pa}
  - {name: friction, keys: [contact.pairs.0.friction], lower: 0.15, upper: 0.7}
design: {initial_points: 8, seed: 1}
refine: {points: 3, max_rounds: 2, shrink: 0.5, min_improvement: 0.05}
budget: {dem_runs: 18}
