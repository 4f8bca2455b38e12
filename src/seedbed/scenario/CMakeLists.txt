# Sources of seedbed::scenario.
target_sources(seedbed PRIVATE run_context.cc scene.cc)
target_sources(seedbed PRIVATE bed.cc bin.cc compaction.cc surface.cc window.cc)
