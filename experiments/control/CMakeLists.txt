# The closed-loop experiments library: controllers, statistical layer, actuator, closed loop,
# Table 2 reproduction. plants/CMakeLists.txt adds the plants to the same library.
add_library(seedbed_experiments STATIC
  actuator.cc
  closed_loop.cc
  controller.cc
  experiment.cc
  fis_export.cc
  fuzzy_controller.cc
  fuzzy_inference.cc
  pid_controller.cc
  plant.cc
  run_output.cc
  statistical_layer.cc
  table2.cc)
target_link_libraries(seedbed_experiments PUBLIC seedbed seedbed_calibration
                      PRIVATE seedbed_warnings)
target_compile_definitions(seedbed_experiments PRIVATE
  SEEDBED_EXPERIMENTS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
install(FILES ${CMAKE_SOURCE_DIR}/scripts/plot_control.py DESTINATION ${CMAKE_INSTALL_DATADIR}/seedbed)
