# The `seedbed` command. One file per subcommand (cmd_<name>.cc), registered in main.cc.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(seedbed_cli ${cli_sources})
set_target_properties(seedbed_cli PROPERTIES OUTPUT_NAME seedbed ENABLE_EXPORTS ON)
target_link_libraries(seedbed_cli PRIVATE seedbed seedbed_calibration seedbed_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json hdf5::hdf5)
if(TARGET seedbed_experiments)
  target_link_libraries(seedbed_cli PRIVATE seedbed_experiments)
endif()
