# Sources of seedbed::scenario.
target_sources(seedbed PRIVATE run_context.cc scene.cc)
