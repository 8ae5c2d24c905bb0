"""The strategy language and its runtime."""
