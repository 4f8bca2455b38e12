# `cmake --install build --prefix P` installs the seedbed command, the public headers, the plot
# script and a CMake package so that out-of-tree contact-model plugins can `find_package(seedbed)`
# and build with seedbed_add_plugin() (cmake/SeedbedPlugin.cmake). The plugin API is header-only:
# a plugin links no seedbed library, so the package exports only an INTERFACE target.
include(CMakePackageConfigHelpers)

install(TARGETS seedbed_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/src/seedbed DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/plugins DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/seedbed
        FILES_MATCHING PATTERN "*.h" PATTERN "examples" EXCLUDE)
install(FILES ${CMAKE_BINARY_DIR}/generated/seedbed/core/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/seedbed/core)
install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/plot_contact.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/seedbed/scripts)

add_library(seedbed_plugin_api INTERFACE)
add_library(seedbed::plugin_api ALIAS seedbed_plugin_api)
set_target_properties(seedbed_plugin_api PROPERTIES EXPORT_NAME plugin_api)  # seedbed::plugin_api
# Headers are found as "seedbed/contact/model.h" and "plugins/<model>/<kernel>.h".
target_include_directories(seedbed_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/seedbed>)
target_link_libraries(seedbed_plugin_api INTERFACE Eigen3::Eigen)
target_compile_features(seedbed_plugin_api INTERFACE cxx_std_20)
install(TARGETS seedbed_plugin_api EXPORT seedbedTargets)
install(EXPORT seedbedTargets NAMESPACE seedbed:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seedbed)

# The API version a plugin must report, read from model.h so it is stated once.
file(STRINGS ${CMAKE_SOURCE_DIR}/src/seedbed/contact/model.h api_line
     REGEX "kPluginApiVersion = [0-9]+;")
string(REGEX REPLACE ".*kPluginApiVersion = ([0-9]+);.*" "\\1" SEEDBED_PLUGIN_API_VERSION
       "${api_line}")
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/seedbedConfig.cmake.in
  ${CMAKE_BINARY_DIR}/seedbedConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seedbed)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/seedbedConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/seedbedConfig.cmake ${CMAKE_BINARY_DIR}/seedbedConfigVersion.cmake
        ${CMAKE_SOURCE_DIR}/cmake/SeedbedPlugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seedbed)
