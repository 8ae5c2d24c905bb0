"""Small functions the generated code calls that are not built-ins of the language."""

from __future__ import annotations


def clamp_index(value: float, top: int) -> int:
    """A `table` index: rounded down, clamped to the table, 0 for nan."""
    if value != value:
        return 0
    return 0 if value < 0 else top if value >= top else int(value)
