# Sources of seedbed::scenario.
