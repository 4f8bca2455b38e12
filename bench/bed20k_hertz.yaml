# Bench scene (a) with Hertz-Mindlin contacts (tangential spring, Coulomb friction, rolling
# friction), dt = 5e-5 s: the same contact law as LIGGGHTS' `model hertz tangential history
# rolling_friction epsd2` in bench/liggghts/in.bed20k (bench/README.md).
#   build/bin/seedbed run bench/bed20k_hertz.yaml --threads 1      (from the repository root)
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
      model: hertz_mindlin
      restitution: 0.55
      friction: 0.33
      rolling_friction: 0.15
    - materials: [soil, steel]
      model: hertz_mindlin
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
particles:
  material: soil
  import: {file: bench/data/bed20k_spheres.csv, format: spheres}
geometry:
  - {name: bin, type: box, min: [0.0, 0.0, 0.0], max: [0.60, 0.30, 0.40], faces: [x-, x+, z-], material: steel}
run: {steps: 2000, warmup_steps: 2000}
output: {file: out/bench/bed20k_hertz.h5}
sensors: {rate_hz: 100}
