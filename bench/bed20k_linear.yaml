# Bench scene (a): the settled bed of 20 000 single spheres (radii 3-7.5 mm) of
# bench/data/bed20k_spheres.csv (settled with LIGGGHTS' EEPA, bench/README.md), 0.60 x 0.30 m,
# periodic in y, walls at x = 0 and 0.60 and a floor, linear spring-dashpot contacts with
# Coulomb friction and rolling friction, dt = 5e-5 s: the scene LIGGGHTS 3.8 runs with Hertz
# contacts in bench/liggghts (bench/README.md).
#   build/bin/seedbed run bench/bed20k_linear.yaml --threads 1      (from the repository root)
# The bed is first re-settled under this contact law for warmup_steps (not timed).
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
  import: {file: bench/data/bed20k_spheres.csv, format: spheres}
geometry:
  - {name: bin, type: box, min: [0.0, 0.0, 0.0], max: [0.60, 0.30, 0.40], faces: [x-, x+, z-], material: steel}
run: {steps: 2000, warmup_steps: 2000}
output: {file: out/bench/bed20k_linear.h5}
sensors: {rate_hz: 100}
