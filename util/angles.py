"""Angles: the one wrap to (-π, π] that every layer uses (the native code has its twin)."""

from __future__ import annotations

import math

TWO_PI = 2 * math.pi


def wrap_angle(angle: float) -> float:
    """`angle` wrapped to (-π, π]; nan for nan or an infinite angle."""
    if angle - angle != 0.0:  # inf or nan: no direction
        return math.nan
    angle = math.fmod(angle + math.pi, TWO_PI)
    if angle <= 0:
        angle += TWO_PI
    return angle - math.pi
