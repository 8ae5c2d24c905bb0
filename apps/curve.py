"""The learning curve: points (3-1-0) per epoch of training matches, the paper's Fig. 5."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Protocol

from teamplay.util.files import write_text_atomically

from .plots import pyplot, save_png
from .results import csv_text, tally

EPOCH = 50  # matches per point of the learning curve, as in the paper's Fig. 5
FIELDS = ["epoch", "matches", "won", "drawn", "lost", "goals_for", "goals_against", "points"]


class Scores(Protocol):
    @property
    def goals_for(self) -> int: ...

    @property
    def goals_against(self) -> int: ...


def curve_path(model: Path) -> Path:
    """Where the curve of a model file goes: `NAME.curve.csv` beside `NAME.npz`."""
    return model.with_name(model.name.removesuffix(".npz") + ".curve.csv")


def epochs(history: Sequence[Scores], size: int = EPOCH) -> list[dict[str, int]]:
    """Per block of `size` matches: won, drawn, lost, goals, and points 3-1-0."""
    out = []
    for start in range(0, len(history), size):
        r = tally((p.goals_for, p.goals_against) for p in history[start : start + size])
        values = (r.played, r.won, r.drawn, r.lost, r.goals_for, r.goals_against, r.points)
        out.append(dict(zip(FIELDS, (start // size + 1, *values))))
    return out


def write_curve(history: Sequence[Scores], path: Path, size: int = EPOCH) -> Path | None:
    """The curve as CSV, and as a PNG when matplotlib is installed; returns the PNG's path."""
    rows = epochs(history, size)
    write_text_atomically(path, csv_text([FIELDS, *([row[k] for k in FIELDS] for row in rows)]))
    return plot_curve(rows, path.with_suffix(".png"), size)


def plot_curve(rows: Sequence[dict[str, int]], path: Path, size: int = EPOCH) -> Path | None:
    plt = pyplot()
    if plt is None:
        return None
    figure, axes = plt.subplots(figsize=(6, 3.5), dpi=100)
    full = [r for r in rows if r["matches"] == size]
    axes.plot([r["epoch"] for r in full], [r["points"] for r in full], marker="o", label="points")
    for r in rows:
        if r["matches"] < size:  # the epoch under way: hollow, and how far it has got
            axes.plot([r["epoch"]], [r["points"]], marker="o", fillstyle="none", color="C0")
            axes.annotate(
                f"{r['matches']} of {size}",
                (r["epoch"], r["points"]),
                textcoords="offset points",
                xytext=(6, -4),
                fontsize=8,
            )
    from matplotlib.ticker import MaxNLocator

    axes.xaxis.set_major_locator(MaxNLocator(integer=True))
    axes.set_xlabel(f"epoch ({size} matches)")
    axes.set_ylabel("points in the epoch (3-1-0)")
    axes.set_ylim(0, 3 * size)
    axes.axhline(size, color="grey", linewidth=0.8, linestyle="--", label="all draws")
    axes.legend(loc="upper left")
    axes.grid(alpha=0.3)
    figure.tight_layout()
    return save_png(figure, path)
