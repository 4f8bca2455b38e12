cmake_minimum_required(VERSION 3.25)
project(seedbed VERSION 0.1.0 DESCRIPTION "Seedbed compaction DEM on Bullet" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(SEEDBED_WERROR "Treat compiler warnings as errors" ON)
option(SEEDBED_BUILD_TESTS "Build the test suite" ON)
option(SEEDBED_BUILD_BENCH "Build the benchmarks" ON)
option(SEEDBED_NATIVE "Tune for the build machine (-march=native)" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)

# Dependencies: all Debian 12 packages (scripts/setup.sh installs them).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(HDF5 1.10 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI COMPONENTS C)
find_package(Threads REQUIRED)

# Warnings for the project's own targets.
add_library(seedbed_warnings INTERFACE)
target_compile_options(seedbed_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(SEEDBED_WERROR)
  target_compile_options(seedbed_warnings INTERFACE -Werror)
endif()
if(SEEDBED_NATIVE)
  add_compile_options(-march=native)
endif()
# sqrt as one instruction, without the call that sets errno for a negative argument (the contact
# kernels take several roots per contact; nothing reads errno). The results do not change.
add_compile_options(-fno-math-errno)

include(SeedbedModels)

add_subdirectory(src)
add_subdirectory(plugins)
add_subdirectory(calibration)
add_subdirectory(experiments)
seedbed_generate_model_table()
add_subdirectory(src/cli)

if(SEEDBED_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SEEDBED_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(SeedbedInstall)
