# Sources of seedbed::dynamics.
target_sources(seedbed PRIVATE integrator.cc world.cc)
