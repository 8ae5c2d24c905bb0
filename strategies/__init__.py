"""Shipped team strategy files."""
