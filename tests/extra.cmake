# Contact-model plugins for the tests (issue 3): the example out-of-tree plugin, built here the way
# seedbed_add_plugin builds it from an installed package, plus two libraries the loader must refuse.
include(${CMAKE_SOURCE_DIR}/cmake/SeedbedPlugin.cmake)
set(test_plugin_dir ${CMAKE_BINARY_DIR}/test_plugins)
foreach(plugin walton_braun wrong_api_version no_entry_point)
  if(plugin STREQUAL "walton_braun")
    set(source ${CMAKE_SOURCE_DIR}/plugins/examples/walton_braun/walton_braun.cc)
  else()
    set(source ${CMAKE_CURRENT_SOURCE_DIR}/unit/contact/plugins/${plugin}.cc)
  endif()
  seedbed_add_plugin(test_plugin_${plugin} ${source})
  target_link_libraries(test_plugin_${plugin} PRIVATE seedbed_warnings)
  set_target_properties(test_plugin_${plugin} PROPERTIES OUTPUT_NAME ${plugin}
                        LIBRARY_OUTPUT_DIRECTORY ${test_plugin_dir})
  add_dependencies(seedbed_unit_tests test_plugin_${plugin})
endforeach()
target_compile_definitions(seedbed_unit_tests PRIVATE
                           SEEDBED_TEST_PLUGIN_DIR="${test_plugin_dir}")

# The installed package: install this build into a scratch prefix, build the example plugin there
# with find_package(seedbed), and run the installed `seedbed contact` on a config that loads it.
add_test(NAME contact.InstalledPackageBuildsAndLoadsThePlugin
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_BINARY_DIR}/plugin_package_test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/unit/contact/plugin_package_test.cmake)
set_tests_properties(contact.InstalledPackageBuildsAndLoadsThePlugin PROPERTIES
                     LABELS "unit;package" TIMEOUT 300)

# Tests that run the `seedbed` command (tests/fixtures/run_seedbed.h) need it built first.
add_dependencies(seedbed_unit_tests seedbed_cli)
add_dependencies(seedbed_physics_tests seedbed_cli)

# House style: every source formatted with the checked-in .clang-format (skipped where no
# clang-format is installed).
find_program(SEEDBED_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(SEEDBED_CLANG_FORMAT)
  add_test(NAME style.SourcesFollowClangFormat
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                   -DCLANG_FORMAT=${SEEDBED_CLANG_FORMAT}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/format_check.cmake)
  set_tests_properties(style.SourcesFollowClangFormat PROPERTIES LABELS "unit;style" TIMEOUT 120)
endif()
