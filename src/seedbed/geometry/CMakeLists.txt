# Sources of seedbed::geometry.
