# Sources of seedbed::collision (the only folder that sees Bullet).
target_sources(seedbed PRIVATE broadphase.cc neighbor_list.cc)
