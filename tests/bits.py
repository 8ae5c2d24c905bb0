"""Comparing results bit for bit: each float's IEEE bytes, or the error a call raised."""

from __future__ import annotations

import struct


def outcome(fn, *args):
    """What a call gives, in a form that compares bits: each float's IEEE bytes, or the error."""
    try:
        value = fn(*args)
    except Exception as exc:  # the references' own errors: OverflowError, ValueError, ...
        return ("raises", type(exc))
    if type(value) is complex:
        return ("complex", struct.pack("<dd", value.real, value.imag))
    if type(value) is float:
        return ("float", struct.pack("<d", value))
    return (type(value).__name__, value)
