# Sources of seedbed::collision.
