target_sources(seedbed_calibration PRIVATE response_surface.cc curve_fit.cc sweep.cc sweep_fit.cc
               fit_io.cc compare.cc plot.cc)

# `seedbed fit --plot` runs scripts/plot_fit.py through core/process.h (interpreter: the cache
# variable SEEDBED_PYTHON, /usr/bin/python3 by default).
install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/plot_fit.py DESTINATION ${CMAKE_INSTALL_DATADIR}/seedbed)
