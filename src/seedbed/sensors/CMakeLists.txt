# Sources of seedbed::sensors.
target_sources(seedbed PRIVATE recorder.cc)
