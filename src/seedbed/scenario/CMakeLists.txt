# Sources of seedbed::scenario.
target_sources(seedbed PRIVATE run_context.cc scene.cc)
target_sources(seedbed PRIVATE active_zone.cc bed.cc bin.cc compaction.cc surface.cc window.cc)
target_sources(seedbed PRIVATE sweep.cc plots.cc)

# `seedbed compact --plot` and `seedbed sweep --plot` (scenario/plots.h).
install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/plot_pass.py ${CMAKE_SOURCE_DIR}/scripts/plot_sweep.py
        ${CMAKE_SOURCE_DIR}/scripts/seedbed_paper.py DESTINATION ${CMAKE_INSTALL_DATADIR}/seedbed)
