# Sources of seedbed::dynamics.
