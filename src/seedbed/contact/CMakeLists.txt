# Sources of seedbed::contact.
target_sources(seedbed PRIVATE force_pass.cc history_store.cc)
