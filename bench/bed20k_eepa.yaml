# Bench scene (a) with EEPA contacts (the paper's soil: surface energy 30 J/m2, plasticity ratio
# 0.7, n = 1.5), dt = 1e-5 s: LIGGGHTS' `model edinburgh` at the step where it is stable
# (bench/liggghts/in.bed20k with -var model edinburgh -var dt 1e-5; bench/README.md).
#   build/bin/seedbed run bench/bed20k_eepa.yaml --threads 1      (from the repository root)
# The bed is first re-settled under this contact law for warmup_steps (not timed).
seed: 1
domain: {min: [-0.01, 0.0, -0.01], max: [0.61, 0.30, 0.40], periodic: y}
gravity: [0, 0, -9.81]
time_step: {dt: 1.0e-5}
collision: {skin: 0.0015, broadphase: dynamic_tree}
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
      params: {surface_energy: 30, plasticity_ratio: 0.7, slope_exponent: 1.5, adhesion_exponent: 5}
    - materials: [soil, steel]
      model: eepa
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
      params: {surface_energy: 30, plasticity_ratio: 0.7, slope_exponent: 1.5, adhesion_exponent: 5}
particles:
  material: soil
  import: {file: bench/data/bed20k_spheres.csv, format: spheres}
geometry:
  - {name: bin, type: box, min: [0.0, 0.0, 0.0], max: [0.60, 0.30, 0.40], faces: [x-, x+, z-], material: steel}
run: {steps: 2000, warmup_steps: 2000}
output: {file: out/bench/bed20k_eepa.h5}
sensors: {rate_hz: 100}
