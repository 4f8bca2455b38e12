# The small fixed DEM sweep of FitRegression.DemSweep (tests/regression/fit_dem_sweep_test.cc):
# 3 speeds x 4 depths on a tiny periodic slice (0.4 x 0.07 x 0.07 m, a few hundred clods, a
# 100 mm roller, six shallow fast probes), fitted and compared with dem_sweep.fit.json.
# Changing anything here changes the physics of the reference: regenerate it (docs/fit.md).
seed: 7
bed:
  length_m: 0.4
  width_m: 0.07
  depth_m: 0.07
  fill:
    batch_height_m: 0.06
    batch_time_s: 0.1
    scale: {distribution: uniform, min: 1.0, max: 1.5}
  settle: {max_time_s: 0.5, speed_mps: 0.02, check_interval_s: 0.02}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - materials: [soil, soil]
      model: eepa
      restitution: 0.55
      friction: 0.33
      rolling_friction: 0.15
    - materials: [soil, steel]
      model: eepa
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
roller: {diameter_m: 0.1, approach_m: 0.005, lift_speed_mps: 0.5}
probes: {count: 6, depth_m: 0.02, speed_mps: 0.5, clearance_m: 0.005, settle_s: 0.02}
# A pass lasts 0.2-0.4 s and a probe stroke 0.05 s: sampled at 1 kHz.
sensors: {rate_hz: 1000}
output: {snapshot_interval_s: 0.2}
sweep: {depths_mm: [10, 20, 30, 40], speeds_mps: [0.8, 1.2, 1.6]}
