"""What users run on top of the language: tournaments, training and experiments."""
