# Sources of seedbed::particles.
