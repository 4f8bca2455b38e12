# The README's main job: a small seedbed (0.5 x 0.07 x 0.08 m, about 700 clods) and one roller
# pass with probes at v = 1.0 m/s, h = 40 mm. About two minutes on two cores; the default
# representative slice is configs/slice.yaml. The roller stops 50 mm before the far wall (the
# default gap, one diameter, leaves too short a pass in a 0.5 m bed).
seed: 1
bed:
  length_m: 0.5
  width_m: 0.07
  depth_m: 0.08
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
roller: {exit_gap_m: 0.05}
# Four probes, 61 mm (5 diameters) apart or more: closer synchronous probes raise SC
# (docs/convergence.md). They stop 25 mm down, inside the compacted layer of about 40 mm.
probes: {count: 4, depth_m: 0.025}
