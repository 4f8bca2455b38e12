# seedbed_add_plugin(<target> <sources...>): a contact-model plugin, a shared library that
# `seedbed` loads by path (contact.plugins in the config). It compiles against the header-only
# plugin API (seedbed::plugin_api) and links nothing of seedbed; only the two entry points that
# SEEDBED_CONTACT_PLUGIN defines are exported. The file is <target>.so.
#
# Included by the installed seedbedConfig.cmake (find_package(seedbed)) and by the build tree's
# tests, which build the example plugin the same way.
function(seedbed_add_plugin target)
  if(NOT ARGN)
    message(FATAL_ERROR "seedbed_add_plugin(${target}): no sources")
  endif()
  add_library(${target} MODULE ${ARGN})
  target_link_libraries(${target} PRIVATE seedbed::plugin_api)
  target_compile_features(${target} PRIVATE cxx_std_20)
  set_target_properties(${target} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
endfunction()
