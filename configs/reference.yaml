# Every key of docs/config.md in one small scene: a 0.20 x 0.12 m slice, periodic in y, with
# three imported clumps and six generated ones falling onto a floor between two walls, an idle
# roller above them and a probe starting to descend. tests/unit/scenario/config_reference_test.cc
# runs it (`seedbed run configs/reference.yaml`, from the repository root) and checks that every
# key it resolves is documented and every documented key is read.
seed: 7
domain: {min: [-0.01, 0.0, -0.01], max: [0.21, 0.12, 0.40], periodic: y, on_exit: remove}
gravity: [0, 0, -9.81]
time_step: {dt: 1.0e-5, reference_speed_mps: 1.0}
collision: {skin: 0.0015, proxy_slack: 0.0015, broadphase: sweep_and_prune}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  plugins: []
  defaults: {model: eepa, restitution: 0.55, friction: 0.33, rolling_friction: 0.15}
  pairs:
    - materials: [soil, soil]
      model: eepa
      restitution: 0.55
      friction: 0.33
      rolling_friction: 0.15
      params: {pull_off_force: 0, surface_energy: 30, plasticity_ratio: 0.7, slope_exponent: 1.5,
               adhesion_exponent: 5, tangential_stiffness_multiplier: 0.2857}
    - materials: [soil, steel]
      model: hertz_mindlin
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
templates: {file: builtin}
particles:
  material: soil
  import:
    file: configs/reference_clumps.csv
    format: clumps
    material: soil
    offset: [0, 0, 0.01]
  generate:
    min: [0.0, 0.0, 0.08]
    max: [0.20, 0.12, 0.16]
    count: 6
    templates: [round, elongated, bent, flat, compact]
    scale: {distribution: normal, mean: 1.0, sd: 0.2, min: 0.6, max: 1.5}
    spacing_m: 0.04
    jitter: 0.1
    velocity_mps: [0, 0, -0.5]
geometry:
  - {name: floor, type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1],
     motion: {velocity_mps: [0, 0, 0], spin_rpm: 0}}
  - {name: bin, type: box, material: steel, min: [0, 0, 0], max: [0.20, 0.12, 0.40],
     faces: [x-, x+]}
  - name: roller
    type: cylinder
    material: steel
    position: [0.05, 0.06, 0.30]
    axis: [0, 1, 0]
    radius_m: 0.05
    length_m: 0
    motion:
      segments:
        - {start_s: 0, velocity_mps: [0, 0, 0]}
        - {start_s: 0.0001, velocity_mps: [0.5, 0, 0]}
      spin_rpm: 175
  - name: probe
    type: probe
    material: steel
    position: [0.15, 0.06, 0.25]
    axis: [0, 0, 1]
    radius_m: 0.006
    tip_angle_deg: 30
    length_m: 0.1
    motion: {velocity_mps: [0, 0, -0.05]}
run: {steps: 35, warmup_steps: 10}
output:
  file: out/reference.h5
  snapshot_interval_s: 1.0e-4
  checkpoint_interval_s: 2.0e-4
  keep_checkpoint: false
sensors: {rate_hz: 10000, mode: instant}
