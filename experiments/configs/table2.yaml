# The paper's Table 2 (field comparison of force control against constant position) on the
# surrogate plant:  seedbed control --table2 experiments/configs/table2.yaml --out out/table2
#
# Fit: the z-to-depth offset, the field-soil mapping onto the DEM surfaces and the disturbance
# amplitudes below are fitted (Ceres) to the five constant-depth rows (SC mean and std); the
# five force-control rows are then predictions. Everything not listed under table2.fit keeps
# the value given here or its default (docs/control.md).
run:
  track_length_m: 130   # 30 m lead-in for the controller to settle, then 100 m measured
  lead_in_m: 30
  initial_rod_mm: 285
  readings: 40          # 40 penetrometer points at equal intervals (paper section 3.2)
controller:
  type: fuzzy           # force-control rows; constant-depth rows switch to `constant`
plant:
  type: surrogate
  surrogate:
    disturbances:
      ground: {std_mm: 2.0, correlation_m: 30}
      slope: {std_mm: 3.0, mean_spacing_m: 40, transition_m: 3}
      loose_soil: {correlation_m: 10}
      strength: {correlation_m: 20}
      sensor: {noise_N: 100}
      penetrometer: {relative_std: 0.05}
table2:
  replicates: 12        # seeded fields per row (seeds 2020 ... 2031), common to all rows
  seed: 2020
  fit:
    enabled: true
    max_iterations: 50
    relative_step: 1.0e-4
    parameters:
      - {key: actuator.linkage.height_at_ref_mm, lower: -120, upper: 0, start: -40}
      - {key: plant.surrogate.field.strength_factor, lower: 0.3, upper: 3, start: 1}
      - {key: plant.surrogate.field.depth_scale, lower: 0.2, upper: 3, start: 1}
      - {key: plant.surrogate.field.speed_sensitivity, lower: 0, upper: 6, start: 1}
      - {key: plant.surrogate.disturbances.strength.std, lower: 0, upper: 0.6, start: 0.1}
      - {key: plant.surrogate.disturbances.loose_soil.std_mm, lower: 0, upper: 40, start: 3}
      - {key: plant.surrogate.disturbances.loose_soil.speed_exponent, lower: -2, upper: 10, start: 1}
