"""What a tuning study writes: the tuned team file (it extends the original and sets the
best trial's values), and the report: the best trial, the optimisation history and the params'
importances (plots), and the tuned team against the original and each opponent on held-out
seeds (never a tuning seed), beside the original against the same opponents on the same seeds,
each with its interval."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from teamplay.dsl.teams import shipped_teams
from teamplay.engine.rules import Rules
from teamplay.util.errors import TeamplayError
from teamplay.util.files import write_text_atomically

from . import tournament as t
from .plots import pyplot, save_png
from .report import wilson
from .results import csv_text, markdown_table
from .tuning import HELD_OUT_FIRST, Score, Setup, Space, canonical_key, need_optuna, quiet_optuna

BOOTSTRAP = 2000  # resamples for the interval of points a match


@dataclass(frozen=True)
class Row:
    """One line of the held-out table: a team's matches against one opponent."""

    team: str  # "tuned" or "original"
    opponent: str  # the opponent's name
    score: Score
    seeds: range


def seed_words(seeds: range) -> str:
    """`seed 3` or `seeds 1-4`."""
    if len(seeds) == 1:
        return f"seed {seeds.start}"
    return f"seeds {seeds.start}-{seeds.stop - 1}"


def held_out_seeds(count: int) -> range:
    """The held-out seeds: above every seed a study may tune on."""
    return range(HELD_OUT_FIRST, HELD_OUT_FIRST + count)


def evaluate(
    setup: Setup,
    tuned: Path,
    seeds: range,
    workers: int,
    played: Callable[[t.FixtureResult], None] | None = None,
) -> list[Row]:
    """The tuned file (played by its path) against the original and each opponent, and the
    original against each opponent, from both ends on `seeds`."""
    original = setup.team
    pairs: list[tuple[str, str, str]] = [("tuned", str(tuned), original)]
    others = [o for o in setup.opponents if canonical_key(o) != canonical_key(original)]
    pairs += [("tuned", str(tuned), o) for o in others]
    pairs += [("original", original, o) for o in others]
    fixtures: list[tuple[t.Fixture, int, bool]] = []
    for row, (_, ours, theirs) in enumerate(pairs):
        for home in (True, False):
            for seed in seeds:
                pair = (ours, theirs) if home else (theirs, ours)
                fixtures.append((t.Fixture(len(fixtures), *pair, seed, setup.rules), row, home))
    results = t.run([f for f, _, _ in fixtures], t.LocalPool(workers), played)
    scores: list[list[tuple[int, int]]] = [[] for _ in pairs]
    names: dict[int, str] = {}
    for r, (_, row, home) in zip(results, fixtures):
        scores[row].append((r.home_goals, r.away_goals) if home else (r.away_goals, r.home_goals))
        names[row] = r.away_team if home else r.home_team
    return [Row(who, names[i], Score.of(scores[i]), seeds) for i, (who, _, _) in enumerate(pairs)]


def points_interval(score: Score, seed: int = 0) -> tuple[float, float]:
    """The 95% bootstrap interval of points a match (same matches, same interval)."""
    import numpy as np

    if score.played == 0:
        return (0.0, 3.0)
    sample = np.array([3] * score.won + [1] * score.drawn + [0] * score.lost, dtype=float)
    rng = np.random.default_rng(seed)
    means = rng.choice(sample, size=(BOOTSTRAP, sample.size)).mean(axis=1)
    low, high = np.percentile(means, [2.5, 97.5])
    return float(low), float(high)


def row_cells(row: Row) -> list[str]:
    s = row.score
    low, high = wilson(s.won, s.played)
    p_low, p_high = points_interval(s)
    rate = s.won / s.played if s.played else 0.0
    return [
        f"{row.team} v {row.opponent}",
        str(s.played),
        f"{s.won}-{s.drawn}-{s.lost}",
        f"{s.goals_for}:{s.goals_against}",
        f"{rate:.2f} ({low:.2f}-{high:.2f})",
        f"{s.points:.2f} ({p_low:.2f}-{p_high:.2f})",
    ]


ROW_HEADER = ["match-up", "played", "W-D-L", "goals", "win rate (95% Wilson)", "pts/match (95%)"]


def trial_rows(study: Any, spaces: Sequence[Space]) -> list[list[Any]]:
    """Every trial of the study as CSV rows."""
    head = ["trial", "state", "value", "points_per_match", "goal_difference_per_match"]
    rows: list[list[Any]] = [head + ["won", "drawn", "lost"] + [s.name for s in spaces]]
    for trial in study.get_trials(deepcopy=False):
        a = trial.user_attrs
        played = a.get("played", 0)
        done = trial.value is not None and played
        rows.append(
            [
                trial.number,
                trial.state.name,
                "" if trial.value is None else repr(trial.value),
                f"{(3 * a['won'] + a['drawn']) / played:.4f}" if done else "",
                f"{(a['goals_for'] - a['goals_against']) / played:.4f}" if done else "",
                a.get("won", ""),
                a.get("drawn", ""),
                a.get("lost", ""),
                *(repr(trial.params[s.name]) if s.name in trial.params else "" for s in spaces),
            ]
        )
    return rows


def importances(study: Any) -> dict[str, float]:
    """Optuna's importance of each param (PED-ANOVA, over the finished trials); empty when
    the study has too few finished trials, or they do not differ."""
    optuna = need_optuna()
    done = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
    if len(done) < 2 or len({trial.value for trial in done}) < 2:
        return {}
    with quiet_optuna():
        try:
            evaluator = optuna.importance.PedAnovaImportanceEvaluator()
            found = optuna.importance.get_param_importances(study, evaluator=evaluator)
        except (RuntimeError, ValueError, ZeroDivisionError):
            return {}
    return {name: float(value) for name, value in found.items() if math.isfinite(value)}


def plot_history(study: Any, path: Path) -> Path | None:
    """Each finished trial's value, and the best so far."""
    plt = pyplot()
    if plt is None:
        return None
    optuna = need_optuna()
    done = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
    done.sort(key=lambda trial: trial.number)
    numbers = [trial.number for trial in done]
    values = [trial.value for trial in done]
    best = [max(values[: i + 1]) for i in range(len(values))]
    figure, axes = plt.subplots(figsize=(6.4, 3.6), dpi=100)
    axes.plot(numbers, values, "o", color="#4878a8", label="trial")
    axes.step(numbers, best, where="post", color="#c44e52", label="best so far")
    axes.set_xlabel("trial")
    axes.xaxis.get_major_locator().set_params(integer=True)
    axes.set_ylabel("points a match (goal difference breaks ties)")
    axes.set_ylim(-0.1, 3.1)
    axes.set_title("optimisation history")
    axes.legend(loc="lower right")
    axes.grid(alpha=0.3)
    figure.tight_layout()
    return save_png(figure, path)


def plot_importances(found: dict[str, float], path: Path) -> Path | None:
    plt = pyplot()
    if plt is None or not found:
        return None
    names = sorted(found, key=lambda name: found[name])
    figure, axes = plt.subplots(figsize=(6.4, 1.6 + 0.35 * len(names)), dpi=100)
    axes.barh(names, [found[name] for name in names], color="#55a868")
    axes.set_xlabel("importance (PED-ANOVA, share of the total)")
    axes.set_title("parameter importances")
    axes.set_xlim(0, 1)
    figure.tight_layout()
    return save_png(figure, path)


def best_table(best: Any, spaces: Sequence[Space]) -> str:
    rows: list[list[Any]] = [["param", "range", "original", "tuned"]]
    for s in spaces:
        rows.append(
            [s.name, f"[{s.low:g}, {s.high:g}]", f"{s.value:g}", f"{best.params[s.name]:.4g}"]
        )
    return markdown_table(rows)


def write_report(
    folder: Path,
    study: Any,
    setup: Setup,
    tuned: Path,
    rows: Sequence[Row],
    study_file: Path,
) -> Path:
    """report.md, trials.csv, held-out.csv, history.png and importances.png in `folder`."""
    from .tuning import best_trial, tally

    folder.mkdir(parents=True, exist_ok=True)
    best = best_trial(study)
    seen = tally(study)
    write_text_atomically(folder / "trials.csv", csv_text(trial_rows(study, setup.spaces)))
    history = plot_history(study, folder / "history.png")
    found = importances(study)
    bars = plot_importances(found, folder / "importances.png")
    a = best.user_attrs
    score = Score(a["played"], a["won"], a["drawn"], a["lost"], a["goals_for"], a["goals_against"])
    per = f"{seed_words(setup.seeds)} from both ends"
    lines = [
        f"# Tuning {Path(setup.team).name}",
        "",
        f"Study `{study_file.name}`: {seen.complete} finished trials ({seen.failed} failed or "
        f"stopped), sampler {setup.sampler}, seed {setup.seed}. Each trial played "
        f"{score.played} matches: {per} against each of "
        f"{', '.join(Path(o).stem for o in setup.opponents)}; matches of "
        f"{setup.rules.duration:g} s.",
        "",
        f"## The best trial: #{best.number}",
        "",
        f"{score.points:.3f} points a match, goal difference {score.goal_difference:+.3f} a "
        f"match ({score.won}-{score.drawn}-{score.lost} over {score.played} matches, "
        f"{score.goals_for}:{score.goals_against}), written to `{tuned.name}`.",
        "",
        best_table(best, setup.spaces),
        "",
        "## Optimisation history",
        "",
        "![history](history.png)" if history else "(no plot: matplotlib is not installed)",
        "",
        "## Parameter importances",
        "",
    ]
    if found:
        lines += [
            markdown_table([["param", "importance"]] + [[n, f"{v:.3f}"] for n, v in found.items()])
        ]
        lines += ["", "![importances](importances.png)" if bars else ""]
    else:
        lines += ["(too few finished trials that differ to say)"]
    lines += _held_out_lines(folder, rows)
    write_text_atomically(folder / "report.md", "\n".join(lines).rstrip() + "\n")
    return folder / "report.md"


def _held_out_lines(folder: Path, rows: Sequence[Row]) -> list[str]:
    if not rows:
        return ["", "## Held-out seeds", "", "(not played: --held-out 0)"]
    seeds = rows[0].seeds
    table = [ROW_HEADER] + [row_cells(row) for row in rows]
    write_text_atomically(folder / "held-out.csv", csv_text(table))
    return [
        "",
        "## Held-out seeds",
        "",
        f"{seed_words(seeds).capitalize()} (never a tuning seed), from both ends; "
        "win rates with 95% Wilson intervals, points a match with 95% bootstrap intervals.",
        "",
        markdown_table(table),
    ]


def rules_for(duration: float | None) -> Rules:
    return Rules() if duration is None else Rules(duration=duration)


# -- the tuned team file ----------------------------------------------------------------------


def extends_name(original: Path, out: Path) -> str:
    """How `out` names the file it extends: a shipped team by its name, else the path from
    `out`'s folder (a strategy extends only files in its folder or below)."""
    resolved = original.resolve()
    for name, path in shipped_teams().items():
        if path.resolve() == resolved:
            return name
    folder = out.resolve().parent
    if not resolved.is_relative_to(folder):
        raise TeamplayError(
            f"--out {out}: a tuned file extends {original}, and a strategy extends only files "
            f"in its own folder or below: write it in {original.parent} (or a folder above it)"
        )
    return resolved.relative_to(folder).as_posix()


def _number(value: float) -> str:
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def _quoted(text: str) -> str:
    import json

    return json.dumps(text, ensure_ascii=False)


def tuned_text(
    original: Path,
    out: Path,
    team: str,
    spaces: Sequence[Space],
    values: dict[str, float],
    note: str,
) -> str:
    """TUNED.yaml: extends the original and sets the tuned values (with their ranges, so the
    file can be tuned further)."""
    lines = [f"# {line}" for line in note.splitlines()]
    lines += [
        f"team: {_quoted(team + ' tuned')}",
        f"extends: {_quoted(extends_name(original, out))}",
        "params:",
    ]
    for s in spaces:
        fields = [
            f"value: {_number(values[s.name])}",
            f"range: [{_number(s.low)}, {_number(s.high)}]",
        ]
        if s.unit:
            fields.append(f"unit: {s.unit}")
        if s.doc:
            fields.append(f"doc: {_quoted(s.doc)}")
        lines.append(f"  {s.name}: {{{', '.join(fields)}}}")
    return "\n".join(lines) + "\n"
