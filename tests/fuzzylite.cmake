# fuzzylite (Debian package libfuzzylite-dev) checks the controller's .fll/.fis exports
# independently (tests/unit/control/fuzzylite_crosscheck_test.cc). It is linked into the unit
# tests only, never into the seedbed library or command.
find_path(SEEDBED_FUZZYLITE_INCLUDE_DIR fl/Headers.h)
find_library(SEEDBED_FUZZYLITE_LIBRARY NAMES fuzzylite)
if(NOT SEEDBED_FUZZYLITE_INCLUDE_DIR OR NOT SEEDBED_FUZZYLITE_LIBRARY)
  message(FATAL_ERROR "fuzzylite not found: install the Debian package libfuzzylite-dev "
                      "(scripts/setup.sh does)")
endif()
if(TARGET seedbed_unit_tests)
  target_include_directories(seedbed_unit_tests SYSTEM PRIVATE ${SEEDBED_FUZZYLITE_INCLUDE_DIR})
  # Debian's libfuzzylite.so also defines main() (its console program). gtest_main comes first
  # so that the test runner's main() is the one linked into the executable.
  target_link_libraries(seedbed_unit_tests PRIVATE GTest::gtest_main ${SEEDBED_FUZZYLITE_LIBRARY})
endif()
