# Curve fits (fit/) and parameter calibration (calibrate/), on Ceres.
add_library(seedbed_calibration STATIC)
target_link_libraries(seedbed_calibration PUBLIC seedbed Ceres::ceres
                      PRIVATE seedbed_warnings nlohmann_json::nlohmann_json hdf5::hdf5)
foreach(dir fit calibrate)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
