# Three tiers (DESIGN, house style): unit/ (kernels and components, every branch), physics/
# (analytic answers), regression/ (fitted curves against stored reference data). Every *_test.cc
# below a tier joins that tier's executable; each TEST is its own CTest test with the tier as label.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(seedbed_test_support INTERFACE)
target_include_directories(seedbed_test_support INTERFACE ${CMAKE_SOURCE_DIR})
target_compile_definitions(seedbed_test_support INTERFACE
  SEEDBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SEEDBED_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_link_libraries(seedbed_test_support INTERFACE seedbed seedbed_calibration GTest::gtest
                      GTest::gtest_main seedbed_warnings hdf5::hdf5 nlohmann_json::nlohmann_json)
if(TARGET seedbed_experiments)
  target_link_libraries(seedbed_test_support INTERFACE seedbed_experiments)
endif()

foreach(tier unit physics regression)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/*_test.cc)
  if(sources)
    add_executable(seedbed_${tier}_tests ${sources})
    target_link_libraries(seedbed_${tier}_tests PRIVATE seedbed_test_support)
    set_target_properties(seedbed_${tier}_tests PROPERTIES ENABLE_EXPORTS ON)
    # Tests run side by side (ctest -j): OpenMP threads sleep at barriers instead of spinning.
    gtest_discover_tests(seedbed_${tier}_tests
                         PROPERTIES LABELS ${tier} ENVIRONMENT "OMP_WAIT_POLICY=passive"
                         DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  endif()
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzzylite.cmake)
