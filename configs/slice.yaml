# The default representative slice of the paper's soil bin (SPEC section 4): the paper's 3 m of
# travel and 0.4 m of soil, 0.07 m across the roller axis (periodic: forces are scaled to the
# 1100 mm roller); the five fragment-soil clods at scale 0.6-1.5; EEPA with the paper's
# parameters; four probes. docs/convergence.md is the study behind these sizes: at h = 120 mm a
# floor 0.3 m down raised Fn0 by a fifth and SC by about a seventh (15 and 14 beds); twice the
# width gives the same Fn at the same roller positions; and Fn rises along the travel, so Fn0
# grows with the length: 0.8 m of bed (configs/slice_short.yaml, the default until then and four
# times cheaper) gives 30 % less Fn0 at h = 120 mm than 3 m, 1.6 m 7 % less. The paper's full
# bin is configs/full_bin.yaml. Only the soil near the roller, and then near the probes, moves
# (active_zone below): a pass at h = 120 mm took 11 minutes on two cores instead of 24.
#   seedbed bed configs/slice.yaml --out out/slice/bed.h5
#   seedbed compact configs/slice.yaml --bed out/slice/bed.h5 --speed 1.0 --depth 40 --out out/slice/pass.h5
seed: 1
bed:
  length_m: 3.0
  width_m: 0.07
  depth_m: 0.4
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
      params: {pull_off_force: 0, surface_energy: 30, plasticity_ratio: 0.7, slope_exponent: 1.5,
               adhesion_exponent: 5, tangential_stiffness_multiplier: 0.2857}
    - materials: [soil, steel]
      model: eepa
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
roller: {diameter_m: 0.23, length_m: 1.1, rpm: 175, sense: rolling, material: steel}
# Four probes, not the paper's 19: the paper spread its 19 over a 3 m x 1.1 m track, but
# synchronous probes that stand close press on the same soil and raise SC. In this slice 19
# stand 33 mm (2.75 diameters) apart and doubled SC; seven stand 57 mm (4.8 diameters) apart,
# periodic images included, and on the same passes of eight beds measured 8 % more SC than four.
# Four stand 70 mm (5.8 diameters) from their own images across the slice and agreed with four
# on a slice twice as wide within its standard error (docs/convergence.md, "Width and probe
# spacing").
probes: {count: 4, diameter_m: 0.012, tip_angle_deg: 30, speed_mps: 0.05, depth_m: 0.1}
# The active zone (scenario/active_zone.h): the soil moves from 0.5 m behind the roller's axis to
# 0.8 m ahead of it during the pass, and within 0.1 m of a probe during the probe phase; the rest
# is held. On the seed-8 bed at h = 120 mm it changed Fn by -0.7 % over x = 0.45-2.45 m, where a
# zone ending 0.5 m ahead raised it by 3.1 %; at h = 40 mm Fn0 by +0.4 % (docs/convergence.md,
# "The active zone"). --set active_zone.enabled=false moves all of the soil.
active_zone: {roller_behind_m: 0.5, roller_ahead_m: 0.8, probe_reach_m: 0.1}
