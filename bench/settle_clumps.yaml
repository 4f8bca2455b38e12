# Settling of the clump bed of bench scene (b) (bench/make_clump_bed.sh runs it stage by stage):
# the five default fragment-soil templates at scale U[0.6, 1.5], 10 520 clumps in all (the solid
# volume of the 20 000 spheres of scene (a)), rained in four layers of 2 630 clumps each onto the
# bed of the previous stage, in the 0.60 x 0.30 m box of scene (a), periodic in y, with the
# contact law of bench/bed20k_linear.yaml. The script sets particles.import (the previous stage),
# the generation region above it and the output file with --set.
seed: 11
domain: {min: [-0.01, 0.0, -0.01], max: [0.61, 0.30, 1.0], periodic: y, on_exit: remove}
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
  generate:
    min: [0.0, 0.0, 0.005]
    max: [0.60, 0.30, 0.565]
    count: 2630
    scale: {distribution: uniform, min: 0.6, max: 1.5}
geometry:
  - {name: bin, type: box, min: [0.0, 0.0, 0.0], max: [0.60, 0.30, 1.0], faces: [x-, x+, z-], material: steel}
run: {duration_s: 0.6}
output: {file: out/settle/stage1.h5, checkpoint_interval_s: 0.6, keep_checkpoint: true}
sensors: {rate_hz: 100}
