# A tiny compaction scenario for trying `seedbed calibrate` end to end in minutes: a
# 0.3 x 0.06 x 0.05 m periodic slice of a few hundred clods, a 100 mm roller and four shallow,
# fast probes (a bed in a few seconds, a pass in a few seconds). Too small to mean anything
# physically: it exercises the machinery. calibration/configs/tiny/calibrate.yaml uses it.
seed: 3
bed:
  length_m: 0.3
  width_m: 0.06
  depth_m: 0.05
  fill:
    batch_height_m: 0.06
    batch_time_s: 0.1
    scale: {distribution: uniform, min: 1.0, max: 1.3}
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
      params: {surface_energy: 30, plasticity_ratio: 0.7}
    - materials: [soil, steel]
      model: eepa
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
roller: {diameter_m: 0.1, approach_m: 0.005, lift_speed_mps: 0.5}
probes: {count: 4, depth_m: 0.02, speed_mps: 0.5, clearance_m: 0.005, settle_s: 0.02}
