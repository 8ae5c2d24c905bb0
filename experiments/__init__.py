"""Experiment files: what `teamplay reproduce` trains and plays (`paper.yaml`, the paper's)."""
