# Sources of seedbed::sensors.
