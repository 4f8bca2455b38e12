# Calibration of EEPA and material parameters (`seedbed calibrate`, docs/calibration.md).
target_sources(seedbed_calibration PRIVATE
  calibrate.cc calibration_file.cc executor.cc identifiability.cc interpolation.cc
  least_squares.cc lhs.cc measurements.cc mpi.cc parameters.cc plot.cc problem.cc surrogate.cc)

set(SEEDBED_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with matplotlib for plots")
set_source_files_properties(plot.cc TARGET_DIRECTORY seedbed_calibration PROPERTIES
  COMPILE_DEFINITIONS "SEEDBED_PYTHON=\"${SEEDBED_PYTHON}\";SEEDBED_CALIBRATION_PLOT_SCRIPT=\"${CMAKE_SOURCE_DIR}/scripts/plot_calibration.py\"")
install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/plot_calibration.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/seedbed)
