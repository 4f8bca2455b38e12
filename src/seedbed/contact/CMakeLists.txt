# Sources of seedbed::contact.
target_sources(seedbed PRIVATE force_pass.cc history_store.cc)
target_sources(seedbed PRIVATE config_params.cc interaction_table.cc plugin_loader.cc registry.cc)
