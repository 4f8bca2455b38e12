# Paper Test #2 (section 3.2, Fig. 12a): v = 0.95 m/s, F0 = 1000 N. The roller starts too deep
# (z = 262 mm); the force is far above the set point, so the controller lifts the roller
# continuously until the force settles around 1000 N. At t5 = 55 s the measured force drops
# suddenly for 0.2 s (a sensor spike): the statistical layer absorbs it and the roller does not
# move.
#   seedbed control experiments/configs/test2.yaml --out test2.h5 --plot test2_plots
#
# Field: the Table 2 field mapping (the surrogate defaults) on a calm strip, as for Test #1.
run:
  name: test2
  speed_mps: 0.95
  setpoint_N: 1000
  initial_rod_mm: 262
  track_length_m: 80
  seed: 1
controller:
  type: fuzzy
plant:
  type: surrogate
  surrogate:
    disturbances:
      ground: {std_mm: 1.5}
      slope: {std_mm: 3}
      loose_soil: {std_mm: 2, speed_exponent: 0}
      strength: {std: 0.04}
      sensor:
        spikes: [{time_s: 55, duration_s: 0.2, force_N: -800}]
