# Sources of seedbed::particles.
target_sources(seedbed PRIVATE particle_store.cc)
