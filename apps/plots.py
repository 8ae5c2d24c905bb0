"""Figures: matplotlib off-screen, written atomically with the same bytes for the same data."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from teamplay.util.files import atomic_output


def pyplot() -> Any:
    """matplotlib's pyplot drawing off-screen, or None when matplotlib is not installed."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        from matplotlib import pyplot as plt
    except ImportError:
        return None
    return plt


def save_png(figure: Any, path: Path) -> Path:
    """Write a figure as a PNG atomically (same data, same bytes: no software stamp)."""
    with atomic_output(path, suffix=".png") as temp:
        figure.savefig(temp, format="png", metadata={"Software": None})
    from matplotlib import pyplot as plt

    plt.close(figure)  # pyplot keeps every figure it made until it is closed
    return path
