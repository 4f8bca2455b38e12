# The engine library. Each folder lists its own sources in its CMakeLists.txt.
add_library(seedbed STATIC)
add_library(seedbed::seedbed ALIAS seedbed)
configure_file(core/version.h.in ${CMAKE_BINARY_DIR}/generated/seedbed/core/version.h @ONLY)
target_include_directories(seedbed PUBLIC
  ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(seedbed
  PUBLIC Eigen3::Eigen yaml-cpp OpenMP::OpenMP_CXX Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE seedbed_warnings PkgConfig::BULLET hdf5::hdf5 nlohmann_json::nlohmann_json)
if(MPI_C_FOUND)
  target_link_libraries(seedbed PUBLIC MPI::MPI_C)
  target_compile_definitions(seedbed PUBLIC SEEDBED_HAVE_MPI=1)
endif()

foreach(dir core particles collision contact dynamics geometry sensors io scenario)
  add_subdirectory(${dir})
endforeach()
