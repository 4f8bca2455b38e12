# Sources of seedbed::contact.
