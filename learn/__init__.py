"""Learners for role assignment: Q(λ) over tabular or tile-coded (CMAC) action values.

A general library: it knows nothing of soccer or of the strategy language, which uses it.
"""
