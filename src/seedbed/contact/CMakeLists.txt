# Sources of seedbed::contact.
target_sources(seedbed PRIVATE force_pass.cc history_store.cc)
target_sources(seedbed PRIVATE config_params.cc interaction_table.cc plugin_loader.cc registry.cc)
target_sources(seedbed PRIVATE contact_driver.cc)
# The driver finds scripts/plot_contact.py in the source tree when it runs from the build tree.
set_source_files_properties(contact_driver.cc TARGET_DIRECTORY seedbed PROPERTIES
  COMPILE_DEFINITIONS SEEDBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
