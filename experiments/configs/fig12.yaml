# The paper's Fig. 12 in one command: (a) force control, Tests #1 and #2; (b) constant position,
# z = 285 mm at 0.95 m/s and z = 260 mm at 1.3 m/s, on the Table 2 field (the surrogate defaults).
#   seedbed control experiments/configs/fig12.yaml --out fig12.h5 --plot fig12_plots
# writes fig12_plots/fig12.png (both panels) and one plot per run.
run:
  track_length_m: 100
controller:
  type: fuzzy
runs:
  - run: {name: test1, speed_mps: 1.3, setpoint_N: 2200, initial_rod_mm: 345, seed: 4}
    plant:
      surrogate:
        disturbances:
          ground: {std_mm: 1.5}
          slope: {std_mm: 6, mean_spacing_m: 30}
          loose_soil: {std_mm: 2, speed_exponent: 0}
          strength: {std: 0.04}
  - run: {name: test2, speed_mps: 0.95, setpoint_N: 1000, initial_rod_mm: 262, seed: 1,
          track_length_m: 80}
    plant:
      surrogate:
        disturbances:
          ground: {std_mm: 1.5}
          slope: {std_mm: 3}
          loose_soil: {std_mm: 2, speed_exponent: 0}
          strength: {std: 0.04}
          sensor:
            spikes: [{time_s: 55, duration_s: 0.2, force_N: -800}]
  - run: {name: z285_v0.95, speed_mps: 0.95, initial_rod_mm: 285, seed: 2020}
    controller: {type: constant}
  - run: {name: z260_v1.30, speed_mps: 1.3, initial_rod_mm: 260, seed: 2020}
    controller: {type: constant}
