"""`teamplay reproduce [EXPERIMENT]`: run an experiment file (the paper's by default)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from teamplay.util.files import check_output_folder
from teamplay.util.locks import locked
from teamplay.util.stopping import exit_status, stop_word
from teamplay.util.terminal import printable

from .common import EXIT_OK, WORKERS, bounded, progress_bar, say, seconds, seed

if TYPE_CHECKING:
    from tqdm import tqdm


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    rep = commands.add_parser(
        "reproduce",
        help="run an experiment (the paper's by default): train, evaluate, write a report",
        description="Run an experiment file: train its learning teams (or take the models their "
        "files name, with --shipped-models), play the evaluated team against each opponent, and "
        "write DIR/report.md: the results with 95% intervals, the learning curve and the "
        "opponents' cells, with PNGs and CSVs. Training checkpoints in DIR/models; run the same "
        "command again to resume. The default experiment, `paper`, is the paper's Table 1 and "
        "Figs. 5 and 6 (experiments/paper.yaml).",
    )
    rep.add_argument(
        "experiment", nargs="?", default="paper", help="experiment file or shipped name (paper)"
    )
    rep.add_argument(
        "--out", metavar="DIR", default="out/reproduce", help="output folder (out/reproduce)"
    )
    rep.add_argument("--matches", type=bounded("matches"), help="per opponent (the file's: 90)")
    rep.add_argument("--train-matches", type=bounded("matches"), help="per team (the file's: 500)")
    rep.add_argument("--seed", type=seed, help="random seed (the file's: 1)")
    rep.add_argument("--workers", type=bounded("workers"), default=WORKERS, help="processes")
    rep.add_argument("--duration", type=seconds, help="match length in seconds (default 600)")
    rep.add_argument(
        "--shipped-models", action="store_true", help="skip training: play the shipped models"
    )
    rep.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from teamplay.apps.experiments import Options, find_experiment, load_experiment

    experiment = load_experiment(find_experiment(args.experiment))
    options = Options(
        out=Path(args.out),
        spec=args.experiment,
        train_matches=args.train_matches,
        matches=args.matches,
        seed=args.seed,
        workers=args.workers,
        duration=args.duration,
        shipped_models=args.shipped_models,
    )
    out = check_output_folder(args.out, "the report")
    with locked(out, "the report"):  # (a second run into the folder is refused)
        return _reproduce(args, experiment, options, out)


def _reproduce(args: argparse.Namespace, experiment: Any, options: Any, out: Path) -> int:
    from teamplay.apps.experiments import run as run_experiment

    bars: dict[str, tqdm[NoReturn]] = {}

    def bar(name: str, total: int, initial: int = 0) -> tqdm[NoReturn]:
        if name not in bars:  # (begun where an interrupted run stopped: its rate is of new work)
            for other in bars.values():
                other.close()
            bars[name] = progress_bar(total=total, initial=initial, unit="match", desc=name)
        return bars[name]

    def training(done: int, total: int) -> None:
        b = bar("training", total, done)
        b.update(done - b.n)

    show = not args.quiet
    try:
        path = run_experiment(
            experiment,
            options,
            say,
            (lambda played: bars["evaluation"].update(1)) if show else None,
            training if show else None,
            (lambda kept, total: bar("evaluation", total, kept)) if show else None,
        )
    except KeyboardInterrupt as stop:
        for b in bars.values():
            b.close()
        kept = f"the finished evaluation matches in {out / 'evaluation'}"
        if not args.shipped_models and experiment.train:
            kept = f"the training checkpoints in {out / 'models'} and {kept}"
        say(
            f"teamplay: {stop_word(stop)}; {kept} are kept (run the same command again to continue)"
        )
        return exit_status(stop)
    finally:
        for b in bars.values():
            b.close()
    print(f"report written to {printable(path)}")
    return EXIT_OK
