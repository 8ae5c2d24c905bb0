"""The paper's experiments in one command: `teamplay reproduce`.

1. Train `market-ql` and `market-ql-grid` (side by side, one process each) against the
   training opponents, unless `--shipped-models` plays the models shipped in the package.
2. Play the grid team against each of Table 1's five opponents: `matches` each, half from
   each end, on a local pool of processes.
3. Write `report.md` with Table 1 (played, won, drawn, lost, goals, the win rate with its 95%
   Wilson interval), the learning curve (Fig. 5) and the opponents' share of time in each of
   the 12 cells (Fig. 6), with their PNGs and CSVs.

Every step is seeded; the same command writes the same numbers.
"""

from __future__ import annotations

import csv
import io
import math
import multiprocessing
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from teamplay.dsl.teams import find_strategy, strategies_folder
from teamplay.engine.rules import Rules
from teamplay.util.files import write_text_atomically

from . import tournament as t
from .training import EPOCH, Played, Trainer, curve_path, epochs, pyplot, save_png, write_curve

GRID = "market-ql-grid"
LEARNERS = ("market-ql", GRID)
TRAINING_OPPONENTS = ("schema-new-hetero", "aik-homog", "riy", "market")
TABLE_OPPONENTS = ("schema-new-hetero", "aik-homog", "riy", "market", "market-ql")
# the paper's Table 1: played, won, drawn, lost, goals for, goals against
PAPER = {
    "schema-new-hetero": (90, 60, 28, 2, 163, 19),
    "aik-homog": (90, 78, 9, 3, 203, 38),
    "riy": (90, 50, 40, 0, 81, 5),
    "market": (90, 36, 48, 6, 56, 15),
    "market-ql": (90, 33, 50, 7, 53, 17),
}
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
# the paper's Fig. 6: opponents' share of time (%) per cell, rows as printed, columns as printed
PAPER_CELLS = ((2.31, 3.99, 3.95, 4.74), (4.17, 13.68, 16.66, 37.71), (1.26, 3.80, 4.03, 3.70))


@dataclass(frozen=True)
class Options:
    out: Path
    train_matches: int = 500
    matches: int = 90
    seed: int = 1
    workers: int = 2
    duration: float | None = None
    shipped_models: bool = False


def wilson(successes: int, trials: int, z: float = 1.96) -> tuple[float, float]:
    """The 95% Wilson score interval of a binomial proportion."""
    if trials == 0:
        return (0.0, 1.0)
    p = successes / trials
    denominator = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denominator
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denominator
    return (max(0.0, centre - half), min(1.0, centre + half))


# ---------------------------------------------------------------------- training


def _train_one(job: tuple[str, str, tuple[str, ...], int, int, Rules]) -> list[Played]:
    """Train one team to the end (resuming a run this folder already holds)."""
    from teamplay.dsl.teams import resolve_team

    name, out, opponents, matches, seed, rules = job
    path = Path(out)
    trainer = Trainer(
        resolve_team(name),
        [resolve_team(o) for o in opponents],
        path,
        seed=seed,
        rules=rules,
        resume=path.exists(),
    )
    return trainer.run(matches)


def _trained_so_far(path: Path) -> int:
    """Matches in a model's checkpoint so far, from the curve beside it (cheap to read)."""
    try:
        lines = curve_path(path).read_text().splitlines()[1:]
    except OSError:
        return 0
    return sum(int(line.split(",")[1]) for line in lines if line)


def train_models(
    options: Options, rules: Rules, say: Callable[[str], None], progress=None
) -> dict[str, Path]:
    """Train both learning teams, side by side with two workers; `progress(done, total)` is
    called as checkpoints land."""
    models = options.out / "models"
    models.mkdir(parents=True, exist_ok=True)
    paths = {name: models / f"{name}.npz" for name in LEARNERS}
    jobs = [
        (name, str(paths[name]), TRAINING_OPPONENTS, options.train_matches, options.seed, rules)
        for name in LEARNERS
    ]
    say(
        f"training {' and '.join(LEARNERS)}: {options.train_matches} matches each against "
        f"{', '.join(TRAINING_OPPONENTS)} (checkpoints in {models}; run again to resume)"
    )
    total = options.train_matches * len(LEARNERS)

    def report() -> None:
        if progress is not None:
            progress(sum(_trained_so_far(p) for p in paths.values()), total)

    if options.workers >= 2:
        pool = multiprocessing.Pool(2, initializer=t.ignore_interrupts)  # Ctrl-C is ours
        try:
            pending = pool.map_async(_train_one, jobs, chunksize=1)
            while not pending.ready():
                pending.wait(2.0)
                report()
            pending.get()
            report()
        except BaseException:
            pool.terminate()
            raise
        else:
            pool.close()
        finally:
            pool.join()
    else:
        for job in jobs:
            _train_one(job)
            report()
    return paths


# ---------------------------------------------------------------------- evaluation


def evaluation_fixtures(models: dict[str, Path], options: Options, rules: Rules) -> list:
    """The grid team against each opponent: half the matches from each end, seeds 1..n/2."""
    grid = f"{find_strategy(GRID)}={models[GRID]}"
    out = []
    for name in TABLE_OPPONENTS:
        opponent = str(find_strategy(name))
        if name in models:
            opponent = f"{opponent}={models[name]}"
        for k in range(options.matches):
            seed = options.seed * 1000 + k // 2 + 1
            if k % 2 == 0:
                out.append(t.Fixture(len(out), grid, opponent, seed, rules, watch="west"))
            else:
                out.append(t.Fixture(len(out), opponent, grid, seed, rules, watch="east"))
    return out


def table(results: Sequence[t.Played], grid_name: str) -> dict[str, t.Standing]:
    """The grid team's record against each opponent (`Standing.team` names the opponent)."""
    rows: dict[str, t.Standing] = {}
    for r in results:
        west = r.home_team == grid_name and r.fixture.watch == "west"
        ours, theirs = (r.home_goals, r.away_goals) if west else (r.away_goals, r.home_goals)
        opponent = r.away_team if west else r.home_team
        rows.setdefault(opponent, t.Standing(opponent)).add(ours, theirs)
    return rows


def cell_shares(results: Sequence[t.Played]) -> list[float]:
    """Percent of robot-time the opponents spent in each cell, over all evaluation matches."""
    totals = [0] * 12
    for r in results:
        if r.cells:
            totals = [a + b for a, b in zip(totals, r.cells)]
    whole = sum(totals) or 1
    return [100.0 * c / whole for c in totals]


# ---------------------------------------------------------------------- the report


def _markdown(rows: Sequence[Sequence[object]]) -> str:
    head, *body = rows
    lines = ["| " + " | ".join(map(str, head)) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(map(str, row)) + " |" for row in body]
    return "\n".join(lines)


def cell_grid(shares: Sequence[float]) -> list[list[float]]:
    """Rows as the paper prints them (left wing on top, seen attacking), columns our end to
    theirs; `cell(point)` numbers rows from the right wing, so row 2 comes first."""
    return [[shares[4 * row + column] for column in range(4)] for row in (2, 1, 0)]


def plot_cells(shares: Sequence[float], path: Path) -> Path | None:
    plt = pyplot()
    if plt is None:
        return None
    grid = cell_grid(shares)
    figure, axes = plt.subplots(figsize=(6, 3.4), dpi=100)
    image = axes.imshow(grid, cmap="viridis", vmin=0)
    for row in range(3):
        for column in range(4):
            value = grid[row][column]
            colour = "white" if value < max(shares) * 0.6 else "black"
            axes.text(column, row, f"{value:.1f}%", ha="center", va="center", color=colour)
    axes.set_xticks(range(4), ["backward", "midfield", "midfield", "forward"])
    axes.set_yticks(range(3), ["left wing", "centre", "right wing"])
    axes.set_title("opponents' share of time per cell (grid team attacking right)")
    figure.colorbar(image, ax=axes, label="%")
    figure.tight_layout()
    return save_png(figure, path)


def report(
    options: Options,
    models: dict[str, Path],
    results: Sequence[t.Played],
    history: Sequence[Played],
    minutes: dict[str, float],
) -> str:
    compiled = t.compiled
    grid_name = compiled(f"{find_strategy(GRID)}={models[GRID]}").name
    names = {n: compiled(str(find_strategy(n))).name for n in TABLE_OPPONENTS}
    rows = table(results, grid_name)
    ours, paper = [list(TABLE_HEADER)], [list(TABLE_HEADER)]
    for key in TABLE_OPPONENTS:
        row = rows.get(names[key], t.Standing(names[key]))
        low, high = wilson(row.won, row.played)
        rate = row.won / row.played if row.played else 0.0
        ours.append(
            [
                names[key],
                row.played,
                row.won,
                row.drawn,
                row.lost,
                row.goals_for,
                row.goals_against,
                f"{rate:.2f} ({low:.2f}-{high:.2f})",
            ]
        )
        p = PAPER[key]
        plow, phigh = wilson(p[1], p[0])
        paper.append([names[key], *p, f"{p[1] / p[0]:.2f} ({plow:.2f}-{phigh:.2f})"])
    shares = cell_shares(results)
    grid = cell_grid(shares)
    cells = [["", "backward", "midfield", "midfield", "forward"]]
    for label, values in zip(("left wing", "centre", "right wing"), grid):
        cells.append([label, *(f"{v:.2f}" for v in values)])
    paper_cells = [["", "1", "2", "3", "4"]]
    for label, values in zip(("row 1", "row 2", "row 3"), PAPER_CELLS):
        paper_cells.append([label, *(f"{v:.2f}" for v in values)])
    curve = epochs(history)
    curve_rows = [["epoch", "matches", "won", "drawn", "lost", "points"]]
    curve_rows += [
        [e["epoch"], e["matches"], e["won"], e["drawn"], e["lost"], e["points"]] for e in curve
    ]
    how = (
        "the models shipped with teamplay"
        if options.shipped_models
        else f"models trained here: {options.train_matches} matches each against "
        f"{', '.join(TRAINING_OPPONENTS)}, seed {options.seed}"
    )
    timing = ", ".join(f"{k} {v:.1f} min" for k, v in minutes.items())
    extra = "".join(
        [
            f" --duration {options.duration:g}" if options.duration else "",
            " --shipped-models" if options.shipped_models else "",
        ]
    )
    return f"""# The paper's experiments, reproduced

Command: `teamplay reproduce --out {options.out} --matches {options.matches} \\
--train-matches {options.train_matches} --seed {options.seed}{extra}` ({how}).
Match length {(options.duration or Rules().duration):.0f} s. Time taken: {timing}.

## Table 1: {grid_name} against each opponent

{_markdown(ours)}

The paper's Table 1, for comparison (intervals computed here from its counts):

{_markdown(paper)}

## Fig. 5: the learning curve

Points (3-1-0) per epoch of {EPOCH} training matches of {grid_name}
(`learning-curve.csv`, `learning-curve.png`).

{_markdown(curve_rows) if curve else "(the model holds no training record)"}

![learning curve](learning-curve.png)

## Fig. 6: where the opponents stand

Percent of the opponents' robot-time in each of the 12 cells over all {len(results)} evaluation
matches, seen from the grid team attacking to the right (`opponent-cells.csv`,
`opponent-cells.png`):

{_markdown(cells)}

The paper's Fig. 6 (averages of three matches; it does not say which way its table faces):

{_markdown(paper_cells)}

![opponents' cells](opponent-cells.png)
"""


def run(
    options: Options, say: Callable[[str], None], progress=None, training_progress=None
) -> Path:
    """Train (or take the shipped models), evaluate, and write the report; returns its path.

    `training_progress(done, total)` follows the training, `progress(played)` each evaluation
    match."""
    import time

    rules = Rules() if options.duration is None else Rules(duration=options.duration)
    options.out.mkdir(parents=True, exist_ok=True)
    minutes: dict[str, float] = {}
    started = time.perf_counter()
    if options.shipped_models:
        folder = strategies_folder() / "models"
        models = {name: folder / f"{name}.npz" for name in LEARNERS}
    else:
        models = train_models(options, rules, say, training_progress)
        minutes["training"] = (time.perf_counter() - started) / 60
    from teamplay.learn.qlambda import QLambda

    record = QLambda.load(models[GRID]).extra.get("training", {}).get("history", [])
    history = [Played(i, o, side, gf, ga) for i, (o, side, gf, ga) in enumerate(record)]
    fixtures = evaluation_fixtures(models, options, rules)
    say(f"evaluating: {len(fixtures)} matches on {options.workers} workers")
    begun = time.perf_counter()
    results = t.run(fixtures, t.LocalPool(options.workers), progress)
    minutes["evaluation"] = (time.perf_counter() - begun) / 60
    minutes["in all"] = (time.perf_counter() - started) / 60
    out = options.out
    if history:
        write_curve(history, out / "learning-curve.csv")  # and learning-curve.png
    shares = cell_shares(results)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["row", "backward", "midfield_1", "midfield_2", "forward"])
    for label, values in zip(("left_wing", "centre", "right_wing"), cell_grid(shares)):
        writer.writerow([label, *(f"{v:.4f}" for v in values)])
    write_text_atomically(out / "opponent-cells.csv", buffer.getvalue())
    plot_cells(shares, out / "opponent-cells.png")
    t.write_results(out / "evaluation", results, t.standings(results))
    path = out / "report.md"
    write_text_atomically(path, report(options, models, results, history, minutes))
    return path
