# Bench scene (b): the soil of scene (a) as clumps. bench/data/bed_clumps.csv holds 10 520 clumps
# of the five default fragment-soil templates at scale U[0.6, 1.5] (the solid volume of the
# 20 000 spheres of scene (a), bench/README.md), settled by bench/make_clump_bed.sh in the same
# 0.60 x 0.30 m box, periodic in y, with the same walls, contact law and time step as
# bench/bed20k_linear.yaml.
#   build/bin/seedbed run bench/bed20k_clumps.yaml --threads 1      (from the repository root)
# The bed is first re-settled for warmup_steps (not timed).
seed: 1
domain: {min: [-0.01, 0.0, -0.01], max: [0.61, 0.30, 0.40], periodic: y}
gravity: [0, 0, -9.81]
time_step: {dt: 5.0e-5}
collision: {skin: 0.0015, broadphase: dynamic_tree}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - materials: [soil, soil]
      model: linear
      restitution: 0.55
      friction: 0.33
      rolling_friction: 0.15
      params: {normal_stiffness: 1000}
    - materials: [soil, steel]
      model: linear
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
      params: {normal_stiffness: 1000}
particles:
  material: soil
  import: {file: bench/data/bed_clumps.csv, format: clumps}
geometry:
  - {name: bin, type: box, min: [0.0, 0.0, 0.0], max: [0.60, 0.30, 0.40], faces: [x-, x+, z-], material: steel}
run: {steps: 2000, warmup_steps: 2000}
output: {file: out/bench/bed20k_clumps.h5}
sensors: {rate_hz: 100}
