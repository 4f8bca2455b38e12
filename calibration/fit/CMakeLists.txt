target_sources(seedbed_calibration PRIVATE response_surface.cc curve_fit.cc sweep.cc sweep_fit.cc
               fit_io.cc compare.cc plot.cc)

# `seedbed fit --plot` runs scripts/plot_fit.py with Debian's interpreter, which has matplotlib
# (the python3 first on PATH may not).
set(SEEDBED_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with matplotlib for plots")
set_source_files_properties(plot.cc TARGET_DIRECTORY seedbed_calibration PROPERTIES COMPILE_DEFINITIONS
  "SEEDBED_PYTHON=\"${SEEDBED_PYTHON}\";SEEDBED_PLOT_SCRIPT=\"${CMAKE_SOURCE_DIR}/scripts/plot_fit.py\"")
install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/plot_fit.py DESTINATION ${CMAKE_INSTALL_DATADIR}/seedbed)
