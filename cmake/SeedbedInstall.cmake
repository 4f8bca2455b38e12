# `cmake --install build --prefix P` installs the seedbed command, the library, the public headers
# and a CMake package so that out-of-tree contact-model plugins can `find_package(seedbed)`.
include(CMakePackageConfigHelpers)

install(TARGETS seedbed_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/src/seedbed DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/plugins DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/seedbed
        FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_BINARY_DIR}/generated/seedbed/core/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/seedbed/core)

add_library(seedbed_plugin_api INTERFACE)
add_library(seedbed::plugin_api ALIAS seedbed_plugin_api)
target_include_directories(seedbed_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/seedbed>)
target_link_libraries(seedbed_plugin_api INTERFACE Eigen3::Eigen)
install(TARGETS seedbed_plugin_api EXPORT seedbedTargets)
install(EXPORT seedbedTargets NAMESPACE seedbed:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seedbed)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/seedbedConfig.cmake.in
  ${CMAKE_BINARY_DIR}/seedbedConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seedbed)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/seedbedConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/seedbedConfig.cmake ${CMAKE_BINARY_DIR}/seedbedConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seedbed)
