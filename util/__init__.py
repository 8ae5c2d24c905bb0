"""Project-wide utilities, below every other layer: errors, YAML with places, atomic files."""
