"""The report of an experiment: its table with Wilson intervals, the learning curve and the
opponents' cells, beside the published figures when the experiment file gives them."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

from teamplay.util.files import write_text_atomically

from . import tournament as t
from .cells import cell_grid, cell_shares
from .curve import EPOCH, epochs, write_curve
from .plans import Plan, spec_with_model
from .plots import pyplot, save_png
from .results import Record, csv_text, markdown_table, standings
from .training import TrainingMatch

TABLE_HEADER = (
    "opponent",
    "played",
    "won",
    "drawn",
    "lost",
    "goals for",
    "goals against",
    "win rate (95% CI)",
)
ROWS = ("left wing", "centre", "right wing")
COLUMNS = ("backward", "midfield", "midfield", "forward")


def wilson(successes: int, trials: int, z: float = 1.96) -> tuple[float, float]:
    """The 95% Wilson score interval of a binomial proportion."""
    if trials == 0:
        return (0.0, 1.0)
    p = successes / trials
    denominator = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denominator
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denominator
    return (max(0.0, centre - half), min(1.0, centre + half))


def _rate(won: int, played: int) -> str:
    low, high = wilson(won, played)
    rate = won / played if played else 0.0
    return f"{rate:.2f} ({low:.2f}-{high:.2f})"


def records(results: Sequence[t.FixtureResult], team: str) -> dict[str, Record]:
    """The evaluated team's record against each opponent (`Record.team` names the opponent)."""
    rows: dict[str, Record] = {}
    for r in results:
        west = r.fixture.home == team
        ours, theirs = (r.home_goals, r.away_goals) if west else (r.away_goals, r.home_goals)
        opponent = r.away_team if west else r.home_team
        rows.setdefault(opponent, Record(opponent)).add(ours, theirs)
    return rows


def plot_cells(shares: Sequence[float], path: Path) -> Path | None:
    plt = pyplot()
    if plt is None:
        return None
    grid = cell_grid(list(shares))
    figure, axes = plt.subplots(figsize=(6, 3.4), dpi=100)
    image = axes.imshow(grid, cmap="viridis", vmin=0)
    for row in range(3):
        for column in range(4):
            value = grid[row][column]
            colour = "white" if value < max(shares) * 0.6 else "black"
            axes.text(column, row, f"{value:.1f}%", ha="center", va="center", color=colour)
    axes.set_xticks(range(4), list(COLUMNS))
    axes.set_yticks(range(3), list(ROWS))
    axes.set_title("opponents' share of time per cell (evaluated team attacking right)")
    figure.colorbar(image, ax=axes, label="%")
    figure.tight_layout()
    return save_png(figure, path)


def write_report(
    plan: Plan,
    models: dict[str, Path],
    results: Sequence[t.FixtureResult],
    history: Sequence[TrainingMatch],
    minutes: dict[str, float],
    folder: Path | None = None,
) -> Path:
    """report.md and its CSVs and PNGs in the output folder (or `folder`, when that cannot be
    written); returns the report's path."""
    out = plan.options.out if folder is None else folder
    if history:
        write_curve(history, out / "learning-curve.csv")  # and learning-curve.png
    shares: list[float] = []
    if plan.experiment.cells:
        shares = cell_shares([r.probed for r in results if r.probed])
        header = ["row", "backward", "midfield_1", "midfield_2", "forward"]
        rows = [header] + [
            [label.replace(" ", "_"), *(f"{v:.4f}" for v in values)]
            for label, values in zip(ROWS, cell_grid(shares))
        ]
        write_text_atomically(out / "opponent-cells.csv", csv_text(rows))
        plot_cells(shares, out / "opponent-cells.png")
    # (each match's file was written by the evaluation's journal as it ended, in DIR/evaluation)
    t.write_results(out / "evaluation", results, standings(results), matches=False)
    path = out / "report.md"
    write_text_atomically(path, markdown(plan, models, results, history, shares, minutes))
    return path


def markdown(
    plan: Plan,
    models: dict[str, Path],
    results: Sequence[t.FixtureResult],
    history: Sequence[TrainingMatch],
    shares: Sequence[float],
    minutes: dict[str, float],
) -> str:
    e, options = plan.experiment, plan.options
    published = e.published
    labels = {"table": "Results", "curve": "The learning curve", "cells": "Cells"}
    labels.update(published.labels)
    team = t.compiled(spec_with_model(e.team, models)).name
    names = {n: t.compiled(spec_with_model(n, models)).name for n in e.against}
    ours = records(results, spec_with_model(e.team, models))
    table: list[list[object]] = [list(TABLE_HEADER)]
    for key in e.against:
        r = ours.get(names[key], Record(names[key]))
        row = [r.played, r.won, r.drawn, r.lost, r.goals_for, r.goals_against]
        table.append([names[key], *row, _rate(r.won, r.played)])
    how = (
        "the models named in the teams' files, shipped with teamplay"
        if options.shipped_models or not e.train
        else f"models trained here: {plan.train_matches} matches each against "
        f"{', '.join(e.train_against)}, seed {plan.seed}"
    )
    timing = ", ".join(f"{k} {v:.1f} min" for k, v in minutes.items())
    extra = "".join(
        [
            f" --duration {options.duration:g}" if options.duration else "",
            " --shipped-models" if options.shipped_models else "",
        ]
    )
    parts = [
        f"# Experiment `{e.name}`" + (f": {published.source}" if published.source else ""),
        "",
        f"Command: `teamplay reproduce {options.spec} --out {options.out} --matches {plan.matches} "
        f"\\\n--train-matches {plan.train_matches} --seed {plan.seed}{extra}` ({how}).",
        f"Match length {plan.rules.duration:.0f} s. Time taken: {timing}.",
        "",
        f"## {labels['table']}: {team} against each opponent",
        "",
        markdown_table(table),
    ]
    if published.table:
        paper: list[list[object]] = [list(TABLE_HEADER)]
        for key in e.against:
            if key in published.table:
                p = published.table[key]
                paper.append([names[key], *p, _rate(p[1], p[0])])
        parts += ["", "Published, for comparison (intervals computed here from its counts):"]
        parts += ["", markdown_table(paper)]
    parts += _curve(labels["curve"], team, history)
    if e.cells:
        parts += _cells(labels["cells"], len(results), shares, published.cells)
    return "\n".join(parts) + "\n"


def _curve(label: str, team: str, history: Sequence[TrainingMatch]) -> list[str]:
    curve = epochs(history)
    rows: list[list[object]] = [["epoch", "matches", "won", "drawn", "lost", "points"]]
    rows += [
        [c["epoch"], c["matches"], c["won"], c["drawn"], c["lost"], c["points"]] for c in curve
    ]
    return [
        "",
        f"## {label}: the learning curve",
        "",
        f"Points (3-1-0) per epoch of {EPOCH} training matches of {team}",
        "(`learning-curve.csv`, `learning-curve.png`).",
        "",
        markdown_table(rows) if curve else "(the model holds no training record)",
        "",
        "![learning curve](learning-curve.png)",
    ]


def _cells(
    label: str, count: int, shares: Sequence[float], paper: Sequence[Sequence[float]]
) -> list[str]:
    grid = [["", *COLUMNS]] + [
        [name, *(f"{v:.2f}" for v in values)] for name, values in zip(ROWS, cell_grid(list(shares)))
    ]
    parts = [
        "",
        f"## {label}: where the opponents stand",
        "",
        f"Percent of the opponents' robot-time in each of the 12 cells over all {count}",
        "evaluation matches, seen from the evaluated team attacking to the right",
        "(`opponent-cells.csv`, `opponent-cells.png`):",
        "",
        markdown_table(grid),
    ]
    if paper:
        rows = [["", *(str(k + 1) for k in range(len(paper[0])))]]
        rows += [[f"row {k + 1}", *(f"{v:.2f}" for v in r)] for k, r in enumerate(paper)]
        parts += ["", "Published (it does not say which way its table faces):", ""]
        parts += [markdown_table(rows)]
    parts += ["", "![opponents' cells](opponent-cells.png)"]
    return parts
