# Sources of seedbed::core.
target_sources(seedbed PRIVATE config.cc log.cc progress.cc)
