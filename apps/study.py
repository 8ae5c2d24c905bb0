"""The learning study: `teamplay train TEAM --against ... --runs N --out FOLDER`.

N independent training runs, run r with seed `seed + r` (its matches' seeds drawn from it as in
any training run), each watched (apps/watch.py), and for each the same team untrained on the
same fixtures and seeds: its learn step choosing the market's role, learning nothing. Every run
is an ordinary checkpointed training file (`run-SEED.npz`, `baseline-SEED.npz`), so a stopped
study keeps its finished matches and `resume` continues each run where it stopped.

The study then writes, in FOLDER:

- `study.csv`: the learning curve of the trained runs and of the baseline, pooled (points per
  epoch, the paper's Fig. 5) and per opponent (points per match), each epoch the mean over the
  runs with its 95% t interval;
- `study.png` (pooled and per opponent) and `diagnostics.png`;
- `diagnostics.csv`: per epoch, the mean over the runs of each diagnostic (apps/watch.py);
  `RUN.diagnostics.csv` per match and `RUN.coverage.csv` (each state value's share of the
  decisions in each of its tiles) per run;
- `study.md`: the figures `summary` prints: the rise of the curve (the last three epochs'
  mean points against the first three's, per run, with the 95% interval of the difference) and
  the trained runs against their baselines on the same seeds.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from teamplay.dsl.teams import resolve_team
from teamplay.engine.rules import Rules
from teamplay.learn.qlambda import QLambda
from teamplay.util.errors import Place, TrainingError
from teamplay.util.files import write_text_atomically
from teamplay.util.stopping import sigterm_finishes_work

from .curve import EPOCH, curve_path
from .plots import pyplot, save_png
from .pool import worker_pool
from .results import csv_text
from .training import Trainer, TrainingMatch
from .watch import diagnostics_header, value_names

KINDS = ("trained", "baseline")
EDGE = 3  # the rise compares the last this many epochs with the first this many

# two-sided 95% quantiles of Student's t, by degrees of freedom (then the normal's)
_T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228]
_T95 += [2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086]
_T95 += [2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def t95(df: int) -> float:
    return _T95[df - 1] if 1 <= df <= len(_T95) else 1.96


def mean_interval(values: Sequence[float]) -> tuple[float, float, float]:
    """(mean, low, high): the 95% t interval of the mean (nan bounds for a single value)."""
    n = len(values)
    if n == 0:
        return (math.nan, math.nan, math.nan)
    mean = sum(values) / n
    if n == 1:
        return (mean, math.nan, math.nan)
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    half = t95(n - 1) * sd / math.sqrt(n)
    return (mean, mean - half, mean + half)


@dataclass(frozen=True)
class StudyPlan:
    team: str
    opponents: tuple[str, ...]
    runs: int
    matches: int
    seed: int
    out: Path
    rules: Rules
    epoch: int = EPOCH
    baseline: bool = True
    workers: int = 1
    sets: dict[str, Any] = field(default_factory=dict)  # --set overrides by team spec

    @property
    def seeds(self) -> list[int]:
        return [self.seed + r for r in range(self.runs)]

    def path(self, kind: str, seed: int) -> Path:
        return self.out / f"{'run' if kind == 'trained' else kind}-{seed}.npz"

    def jobs(self) -> list[tuple[str, int]]:
        kinds = KINDS if self.baseline else KINDS[:1]
        return [(kind, seed) for seed in self.seeds for kind in kinds]


def trainer(plan: StudyPlan, kind: str, seed: int, resume: bool) -> Trainer:
    team = resolve_team(plan.team, plan.sets.get("team", ()))
    opponents = [
        resolve_team(o, plan.sets.get(f"against{i}", ())) for i, o in enumerate(plan.opponents)
    ]
    path = plan.path(kind, seed)
    return Trainer(
        team,
        opponents,
        path,
        seed=seed,
        rules=plan.rules,
        resume=resume and path.exists(),
        watch=True,
        baseline=kind == "baseline",
    )


def check_start(plan: StudyPlan, resume: bool) -> None:
    """Before any match: the folder exists; a new study does not overwrite an old one."""
    if not plan.out.is_dir():
        raise TrainingError(f"folder {str(plan.out)!r} does not exist (create it first)")
    if not resume:
        for kind, seed in plan.jobs():
            if plan.path(kind, seed).exists():
                raise TrainingError(
                    "a study is already here: pass --resume to continue it, or choose another "
                    "--out",
                    Place(str(plan.path(kind, seed))),
                )


def _in_worker(job: tuple[StudyPlan, str, int, bool]) -> None:
    plan, kind, seed, resume = job
    with sigterm_finishes_work():
        trainer(plan, kind, seed, resume).run(plan.matches)


def played_so_far(path: Path) -> int:
    try:
        lines = curve_path(path).read_text().splitlines()[1:]
    except OSError:
        return 0
    return sum(int(line.split(",")[1]) for line in lines if line)


def _counter(progress: Callable[[int], None], base: int) -> Callable[[TrainingMatch], None]:
    def count(played: TrainingMatch) -> None:
        progress(base + played.index + 1)

    return count


def run_study(plan: StudyPlan, resume: bool, progress: Callable[[int], None]) -> None:
    """Play every run to `plan.matches` (one at a time, or on `plan.workers` processes);
    `progress(done)` is called with the matches played so far by all runs."""
    check_start(plan, resume)
    jobs = plan.jobs()
    if plan.workers <= 1:
        for kind, seed in jobs:
            t = trainer(plan, kind, seed, resume)
            others = sum(played_so_far(plan.path(k, s)) for k, s in jobs if (k, s) != (kind, seed))
            progress(others + len(t.history))
            t.run(plan.matches, _counter(progress, others))
        return

    def done() -> int:
        return sum(played_so_far(plan.path(k, s)) for k, s in jobs)

    with worker_pool(min(plan.workers, len(jobs))) as pool:
        pending = pool.map_async(_in_worker, [(plan, k, s, resume) for k, s in jobs], chunksize=1)
        while not pending.ready():
            pending.wait(2.0)
            progress(done())
        pending.get()
    progress(done())


# ---------------------------------------------------------------------- reading the runs


@dataclass
class Run:
    kind: str
    seed: int
    history: list[TrainingMatch]
    diagnostics: list[list[float]]
    coverage: list[list[int]]


def read_run(plan: StudyPlan, kind: str, seed: int) -> Run:
    saved = QLambda.load(plan.path(kind, seed)).extra["training"]
    history = [TrainingMatch(i, *row) for i, row in enumerate(saved["history"])]
    return Run(kind, seed, history, saved.get("diagnostics", []), saved.get("coverage", []))


def epoch_slices(matches: int, size: int) -> list[range]:
    return [range(s, min(s + size, matches)) for s in range(0, matches, size)]


def curves(plan: StudyPlan, runs: Sequence[Run]) -> list[list[Any]]:
    """study.csv's rows: kind, opponent ('all' pooled), epoch, runs, mean, low, high; pooled in
    points per epoch, per opponent in points per match."""
    rows: list[list[Any]] = [["kind", "opponent", "epoch", "runs", "mean", "low", "high"]]
    names = sorted({p.opponent for r in runs for p in r.history})
    for kind in KINDS:
        mine = [r for r in runs if r.kind == kind]
        if not mine:
            continue
        shortest = min(len(r.history) for r in mine)
        for e, span in enumerate(epoch_slices(shortest, plan.epoch), 1):
            pooled = [float(sum(r.history[i].points for i in span)) for r in mine]
            rows.append([kind, "all", e, len(mine), *mean_interval(pooled)])
            for name in names:
                per = []
                for r in mine:
                    got = [r.history[i].points for i in span if r.history[i].opponent == name]
                    if got:
                        per.append(sum(got) / len(got))
                rows.append([kind, name, e, len(per), *mean_interval(per)])
    return rows


def epoch_points(run: Run, size: int) -> list[float]:
    return [
        float(sum(run.history[i].points for i in span))
        for span in epoch_slices(len(run.history), size)
        if len(span) == size
    ]


def summary(plan: StudyPlan, runs: Sequence[Run]) -> list[str]:
    """The study's findings as lines: the rise, the baseline, trained against baseline."""
    out = []
    by = {(r.kind, r.seed): r for r in runs}
    for kind in KINDS:
        mine = [r for r in runs if r.kind == kind]
        if not mine:
            continue
        per_run = [epoch_points(r, plan.epoch) for r in mine]
        n_epochs = min(len(p) for p in per_run)
        edge = min(EDGE, n_epochs // 2)
        means = [mean_interval([p[e] for p in per_run]) for e in range(n_epochs)]
        out.append(
            f"{kind}: points per epoch of {plan.epoch}, mean of {len(mine)} runs (95% CI): "
            + ", ".join(f"{m:.1f} ({lo:.1f}-{hi:.1f})" for m, lo, hi in means)
        )
        if edge:
            rise = [
                sum(p[n_epochs - edge : n_epochs]) / edge - sum(p[:edge]) / edge for p in per_run
            ]
            m, lo, hi = mean_interval(rise)
            out.append(
                f"{kind}: last {edge} epochs minus first {edge}: {m:+.1f} points an epoch "
                f"(95% CI {lo:+.1f} to {hi:+.1f}; per run {', '.join(f'{d:+.1f}' for d in rise)})"
            )
    paired = [
        (by[("trained", s)], by[("baseline", s)])
        for s in plan.seeds
        if ("trained", s) in by and ("baseline", s) in by
    ]
    if paired:
        for label, part in (("all matches", slice(None)), (f"last {EDGE} epochs", "last")):
            diffs = []
            for t, b in paired:
                n = min(len(t.history), len(b.history))
                start = max(0, n - EDGE * plan.epoch) if part == "last" else 0
                pt = [p.points for p in t.history[start:n]]
                pb = [p.points for p in b.history[start:n]]
                diffs.append((sum(pt) - sum(pb)) / max(1, len(pt)))
            m, lo, hi = mean_interval(diffs)
            out.append(
                f"trained minus baseline, {label}, same seeds: {m:+.3f} points a match "
                f"(95% CI {lo:+.3f} to {hi:+.3f}; {len(paired)} runs)"
            )
    return out


def diagnostics_rows(plan: StudyPlan, runs: Sequence[Run], header: list[str]) -> list[list[Any]]:
    """Per kind and epoch, each diagnostic's mean over the runs (each run's epoch mean)."""
    rows: list[list[Any]] = [["kind", "epoch", "runs", *header]]
    for kind in KINDS:
        mine = [r for r in runs if r.kind == kind and r.diagnostics]
        if not mine:
            continue
        shortest = min(len(r.diagnostics) for r in mine)
        for e, span in enumerate(epoch_slices(shortest, plan.epoch), 1):
            values = []
            for k in range(len(header)):  # (a run written before a column was added: nan)
                per = [sum(_at(r.diagnostics[i], k) for i in span) / len(span) for r in mine]
                values.append(sum(per) / len(per))
            rows.append([kind, e, len(mine), *values])
    return rows


def _at(row: Sequence[float], k: int) -> float:
    return row[k] if k < len(row) else math.nan


def coverage_rows(plan: StudyPlan, run: Run) -> list[list[Any]]:
    names = value_names(resolve_team(plan.team, plan.sets.get("team", ())), plan.rules)
    rows: list[list[Any]] = [["value", "tiles", "tiles_visited", "top_tile_share", "shares"]]
    for name, counts in zip(names, run.coverage):
        total = sum(counts) or 1
        shares = [c / total for c in counts]
        rows.append(
            [
                name,
                len(counts),
                sum(1 for c in counts if c),
                max(shares),
                " ".join(f"{s:.3f}" for s in shares),
            ]
        )
    return rows


def write_study(plan: StudyPlan) -> list[str]:
    """Read every run of the study and write its tables, figures and summary; returns the
    summary's lines."""
    runs = [read_run(plan, k, s) for k, s in plan.jobs() if plan.path(k, s).exists()]
    curve = curves(plan, runs)
    write_text_atomically(plan.out / "study.csv", csv_text(_rounded(curve)))
    header = diagnostics_header(resolve_team(plan.team, plan.sets.get("team", ())))
    diag = diagnostics_rows(plan, runs, header)
    write_text_atomically(plan.out / "diagnostics.csv", csv_text(_rounded(diag)))
    for run in runs:
        stem = plan.path(run.kind, run.seed).stem
        rows: list[list[Any]] = [
            ["match", "opponent", "side", "goals_for", "goals_against", "points", *header]
        ]
        for p, d in zip(run.history, run.diagnostics):
            rows.append([p.index, p.opponent, p.side, p.goals_for, p.goals_against, p.points, *d])
        write_text_atomically(plan.out / f"{stem}.diagnostics.csv", csv_text(_rounded(rows)))
        if run.coverage:
            rows = coverage_rows(plan, run)
            write_text_atomically(plan.out / f"{stem}.coverage.csv", csv_text(_rounded(rows)))
    lines = summary(plan, runs)
    header = [
        f"# Learning study: {plan.team}",
        "",
        f"{plan.runs} runs (seeds {plan.seeds[0]}-{plan.seeds[-1]}), {plan.matches} matches "
        f"each of {plan.rules.duration:g} s against {', '.join(plan.opponents)} in turn; epochs "
        f"of {plan.epoch}.",
        "",
    ]
    write_text_atomically(
        plan.out / "study.md", "\n".join(header + [f"- {x}" for x in lines]) + "\n"
    )
    plot_study(plan, curve, plan.out / "study.png")
    plot_diagnostics(diag, plan.out / "diagnostics.png")
    return lines


def _rounded(rows: list[list[Any]]) -> list[list[Any]]:
    return [[round(v, 4) if isinstance(v, float) else v for v in row] for row in rows]


def plot_study(plan: StudyPlan, rows: list[list[Any]], path: Path) -> Path | None:
    plt = pyplot()
    if plt is None:
        return None
    body = rows[1:]
    names = ["all"] + sorted({r[1] for r in body if r[1] != "all"})
    figure, axes = plt.subplots(
        1, len(names), figsize=(3.2 * len(names), 3.4), dpi=100, squeeze=False
    )
    for ax, name in zip(axes[0], names):
        for k, kind in enumerate(KINDS):
            mine = [r for r in body if r[0] == kind and r[1] == name]
            if not mine:
                continue
            x = [r[2] for r in mine]
            ax.plot(x, [r[4] for r in mine], marker="o", color=f"C{k}", label=kind)
            low = [r[5] if r[5] == r[5] else r[4] for r in mine]
            high = [r[6] if r[6] == r[6] else r[4] for r in mine]
            ax.fill_between(x, low, high, color=f"C{k}", alpha=0.2)
        ax.set_title("pooled" if name == "all" else name, fontsize=9)
        ax.set_xlabel(f"epoch ({plan.epoch} matches)", fontsize=8)
        ax.set_ylabel("points in the epoch" if name == "all" else "points a match", fontsize=8)
        ax.set_ylim(0, 3 * plan.epoch if name == "all" else 3)
        ax.grid(alpha=0.3)
    axes[0][0].legend(loc="lower left", fontsize=8)
    figure.suptitle(f"{plan.team}: {plan.runs} runs, mean and 95% band", fontsize=10)
    figure.tight_layout()
    return save_png(figure, path)


def plot_diagnostics(rows: list[list[Any]], path: Path) -> Path | None:
    plt = pyplot()
    if plt is None or len(rows) < 2:
        return None
    head, body = rows[0], rows[1:]
    panels = [
        (
            "choices",
            ["differs", "explored", "switched", *[h for h in head if h.startswith("chose_")]],
        ),
        ("values", ["best_value", "chosen_value"]),
        ("reward a match", ["goal_reward", "shaping_reward"]),
    ]
    figure, axes = plt.subplots(1, 3, figsize=(10, 3.2), dpi=100)
    for ax, (title, keys) in zip(axes, panels):
        for kind, style in zip(KINDS, ("-", "--")):
            mine = [r for r in body if r[0] == kind]
            for k, key in enumerate(keys):
                ax.plot(
                    [r[1] for r in mine],
                    [r[head.index(key)] for r in mine],
                    linestyle=style,
                    color=f"C{k}",
                    label=f"{key} ({kind})",
                )
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("epoch", fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    figure.tight_layout()
    return save_png(figure, path)
