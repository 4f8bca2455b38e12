# Sources of seedbed::io.
