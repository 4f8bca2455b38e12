# A short closed-loop run on the DEM plant: the fuzzy controller moves the roller in the settled
# quickstart bed (0.5 x 0.07 x 0.08 m, about 860 clods) to hold F0 = 1200 N at 1 m/s over 3 m of
# track, six times the bed's length (fresh bed copies are laid ahead of the roller and the
# compacted soil behind it is dropped; docs/control.md, "The DEM plant"). About 30-40 s of wall time
# per metre on two cores. From the repository root:
#   seedbed bed configs/quickstart.yaml --out out/quickstart_bed.h5   # about 2 min
#   seedbed control experiments/configs/dem_quickstart.yaml --out out/dem_quickstart.h5 --plot out/dem_plots
# Ctrl-C stops the run with a checkpoint; the same command with --resume continues it.
#
# The controller is the paper's, with a shorter statistical period (dT = 0.5 s instead of 2 s)
# so that it acts several times in a 3 s run; the actuator is the machine's (5 mm/s). At the
# start the roller bottom is 20 mm below the bed surface, where the force is about 800 N
# (measured), below the set point: the controller drives the roller deeper.
run:
  name: dem_quickstart
  speed_mps: 1.0
  track_length_m: 3.0
  lead_in_m: 0.5
  readings: 10
  setpoint_N: 1200
  initial_rod_mm: 285
  seed: 1
controller:
  type: fuzzy
  sample_period_s: 0.01    # 100 Hz, the DEM's force sampling
  fuzzy:
    statistics: {period_s: 0.5}
actuator:
  linkage: {rod_ref_mm: 285, height_at_ref_mm: -20}   # z = 285 mm: 20 mm below the bed surface
plant:
  type: dem
  dem:
    bed: ../../out/quickstart_bed.h5   # relative to this file's folder
    probes: {depth_m: 0.04}            # the bed is 80 mm deep (surface at about 79 mm)
