# Sources of seedbed::geometry.
target_sources(seedbed PRIVATE motion.cc shape.cc)
