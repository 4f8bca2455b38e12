# The default representative slice of the paper's soil bin (SPEC section 4): 0.8 m of travel,
# 0.07 m across the roller axis (periodic: forces are scaled to the 1100 mm roller) and 0.2 m of
# soil; the five fragment-soil clods at scale 0.6-1.5; EEPA with the paper's parameters.
# docs/convergence.md is the study of whether a wider, longer or deeper slice, a smaller time
# step or another bed changes Fn0 and SC (partly run: a 0.105 m wide slice gave SC 25 % lower at
# h = 40 mm, so this width is not converged for SC). The paper's full bin is
# configs/full_bin.yaml.
#   seedbed bed configs/slice.yaml --out out/slice/bed.h5
#   seedbed compact configs/slice.yaml --bed out/slice/bed.h5 --speed 1.0 --depth 40 --out out/slice/pass.h5
seed: 1
bed:
  length_m: 0.8
  width_m: 0.07
  depth_m: 0.2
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
probes: {count: 19, diameter_m: 0.012, tip_angle_deg: 30, speed_mps: 0.05, depth_m: 0.1}
