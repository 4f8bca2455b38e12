# Calibrate the default slice (configs/slice.yaml) to the paper's DEM curves Fn0(h, v) and
# SC(h, v) (SPEC section 4), the five default free parameters (surface energy, plasticity ratio,
# shear modulus, friction, rolling friction). Each DEM run is a slice bed and nine passes: on
# the 3 m slice a bed took 36 minutes and a pass 24 on two cores, so run it on many cores
# (dem.workers, or mpirun); scenario: ../../configs/slice_short.yaml (0.8 m) costs about a
# quarter, with a lower Fn0 at the deep points (docs/convergence.md). docs/calibration.md.
#   seedbed calibrate calibration/configs/slice_paper.yaml --out out/slice_calib.h5
#   mpirun -n 17 seedbed calibrate calibration/configs/slice_paper.yaml --out out/slice_calib.h5
scenario: ../../configs/slice.yaml
measurements:
  curves: paper
  speeds_mps: [0.6, 1.0, 1.4]
  depths_mm: [20, 60, 100]
  observe: [SC_kPa, Fn0_N]
  relative_std: 0.05
design: {initial_points: 22, seed: 1}
refine: {points: 6, shrink: 0.5, max_rounds: 3, min_improvement: 0.05}
budget: {dem_runs: 50}
