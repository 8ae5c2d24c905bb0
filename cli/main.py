"""The `teamplay` command line. Every user error is one clear line and exit 2, never a traceback."""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from teamplay.util.errors import TeamplayError

EXIT_OK, EXIT_FINDINGS, EXIT_USAGE = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse's own usage errors: exit 2 with one line
        self.print_usage(sys.stderr)
        raise _UsageError(message)


class _UsageError(Exception):
    pass


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be more than 0 seconds, got {text}")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, got {value}")
    return value


def _positive_int(text: str) -> int:
    value = _seed(text)
    if value < 1:
        raise argparse.ArgumentTypeError("must be 1 or more")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="teamplay",
        description="Robot-soccer teams written as strategy files, played on SoccerBots rules.",
        epilog="examples:  teamplay match market aik-homog --seed 3 --replay m.jsonl.gz\n"
        "           teamplay lint my-team.yaml\n"
        "           teamplay tournament market riy static --seeds 3 --both-sides\n"
        "           teamplay train market-ql-grid --against riy market --matches 100\n"
        "           teamplay reproduce --out out/reproduce\n"
        "a learning team plays another model as TEAM=MODEL.npz\n"
        "docs: docs/language.md (the language), docs/teams.md (the shipped teams), "
        "docs/learning.md",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    from importlib.metadata import PackageNotFoundError, version

    try:
        installed = version("teamplay")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        installed = "unknown"
    from teamplay.dsl import native
    from teamplay.engine import world

    built = native.ACTIVE and world._move_robots is not None
    code = "native kernels" if built else "pure Python: no native kernels, slower, same results"
    parser.add_argument("--version", action="version", version=f"teamplay {installed} ({code})")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    match = commands.add_parser("match", help="play one match and print the score")
    match.add_argument(
        "home",
        help="strategy file or shipped team name (TEAM=MODEL.npz: a learning team with "
        "that model); plays west, kicks off",
    )
    match.add_argument("away", help="strategy file or shipped team name; plays east")
    match.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    match.add_argument("--duration", type=_seconds, help="match length in seconds (default 600)")
    match.add_argument("--rules", metavar="FILE", help="match file: rule overrides and faults")
    match.add_argument("--json", action="store_true", help="print the result as one JSON object")
    match.add_argument("--replay", metavar="PATH", help="write a replay (.jsonl, or .jsonl.gz)")
    match.add_argument("--quiet", action="store_true", help="no progress bar")

    render = commands.add_parser("render", help="draw a replay as an animated GIF or PNG frames")
    render.add_argument("replay", help="replay file written by `teamplay match --replay`")
    out = render.add_mutually_exclusive_group(required=True)
    out.add_argument("--gif", metavar="OUT", help="write an animated GIF")
    out.add_argument("--png", metavar="FOLDER", help="write one PNG per frame into FOLDER")
    render.add_argument("--every", type=_positive_int, default=10, help="keep every Nth step")
    render.add_argument("--fps", type=_positive_int, default=20, help="GIF frames per second")
    render.add_argument("--scale", type=_positive_int, default=200, help="pixels per metre")
    render.add_argument("--start", type=float, default=0.0, help="first second to draw")
    render.add_argument("--end", type=float, default=None, help="last second to draw")
    lint = commands.add_parser("lint", help="check strategy files and report every problem")
    lint.add_argument("paths", nargs="+", metavar="PATH", help="strategy files or folders")
    lint.add_argument("--format", choices=("text", "json"), default="text")
    lint.add_argument("--no-warnings", action="store_true", help="report errors only")

    tour = commands.add_parser("tournament", help="play every pairing; print standings")
    tour.add_argument("teams", nargs="+", metavar="TEAM", help="strategy files or shipped names")
    tour.add_argument("--seeds", type=_positive_int, default=3, help="seeds 1..N per pairing")
    tour.add_argument("--both-sides", action="store_true", help="each pairing from both ends")
    tour.add_argument(
        "--workers",
        type=_positive_int,
        default=os.cpu_count() or 1,
        help="processes (default: one per core)",
    )
    tour.add_argument("--duration", type=_seconds, help="match length in seconds (default 600)")
    tour.add_argument("--rules", metavar="FILE", help="match file for every match")
    tour.add_argument("--json", action="store_true", help="print matches and standings as JSON")
    tour.add_argument("--out", metavar="DIR", help="write matches.csv, standings and match JSON")
    tour.add_argument("--quiet", action="store_true", help="no progress bar")

    train = commands.add_parser(
        "train",
        help="train a team's `learn` step against opponents; checkpointed, resumable",
        description="Play TEAM (a strategy file with a `learn` step) against each --against "
        "team in turn, learning as it goes. The model file is rewritten atomically every few "
        "matches with a training record; Ctrl-C keeps every finished match; --resume continues "
        "a run exactly where it stopped. The learning curve (points per 50 matches) is written "
        "beside the model as .curve.csv and .curve.png.",
    )
    train.add_argument("team", help="strategy file or shipped team name with a `learn` step")
    train.add_argument(
        "--against", nargs="+", required=True, metavar="TEAM", help="opponents, played in turn"
    )
    train.add_argument("--matches", type=_positive_int, required=True, help="matches in all")
    train.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    train.add_argument("--out", metavar="MODEL", help="model file (default: TEAM.npz here)")
    train.add_argument("--resume", action="store_true", help="continue the run saved in --out")
    train.add_argument("--duration", type=_seconds, help="match length in seconds (default 600)")
    train.add_argument(
        "--checkpoint-every", type=_positive_int, default=10, metavar="N", help="matches (10)"
    )
    train.add_argument("--quiet", action="store_true", help="no progress bar")

    rep = commands.add_parser(
        "reproduce",
        help="the paper's experiments: train, play Table 1, write a report",
        description="Train market-ql and market-ql-grid (or take the shipped models), play "
        "the grid team against schema-new-hetero, aik-homog, riy, market and market-ql, and "
        "write DIR/report.md: Table 1 with 95% intervals, the learning curve and the "
        "opponents' cells (Fig. 6), with PNGs and CSVs. Training checkpoints in DIR/models; "
        "run the same command again to resume.",
    )
    rep.add_argument(
        "--out", metavar="DIR", default="out/reproduce", help="output folder (out/reproduce)"
    )
    rep.add_argument("--matches", type=_positive_int, default=90, help="per opponent (90)")
    rep.add_argument(
        "--train-matches", type=_positive_int, default=500, help="per learning team (500)"
    )
    rep.add_argument("--seed", type=_seed, default=1, help="random seed (default 1)")
    rep.add_argument("--workers", type=_positive_int, default=os.cpu_count() or 1, help="processes")
    rep.add_argument("--duration", type=_seconds, help="match length in seconds (default 600)")
    rep.add_argument(
        "--shipped-models", action="store_true", help="skip training: play the shipped models"
    )
    rep.add_argument("--quiet", action="store_true", help="no progress bar")

    commands.add_parser("schema", help="print the JSON Schema of strategy files")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except _UsageError as exc:
        print(f"teamplay: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except SystemExit as exc:  # --help
        return int(exc.code or 0)
    try:
        return COMMANDS[args.command](args)
    except TeamplayError as exc:
        print(f"teamplay: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("teamplay: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader (say `| head`) went away: stop quietly, as Unix tools do
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1


def _match(args: argparse.Namespace) -> int:
    from teamplay.dsl.teams import resolve_team
    from teamplay.engine.match import Match
    from teamplay.engine.replay import ReplayWriter
    from teamplay.engine.rules import MatchSetup, load_match_file

    setup = load_match_file(args.rules) if args.rules else MatchSetup()
    rules = setup.rules
    if args.duration is not None:
        rules = rules.replace(duration=args.duration)
    home = resolve_team(args.home)
    away = resolve_team(args.away)
    recorder = ReplayWriter(args.replay) if args.replay else None
    match = Match(home, away, rules=rules, seed=args.seed, faults=setup.faults, recorder=recorder)
    started = time.perf_counter()
    if args.quiet or args.json:
        result = match.run()
    else:
        from tqdm import tqdm

        with tqdm(
            total=rules.steps,
            unit="step",
            desc=f"{home.name} v {away.name}",
            file=sys.stderr,
            leave=False,
        ) as bar:
            result = match.run(progress=lambda done, total: bar.update(done - bar.n))
    wall = time.perf_counter() - started
    if args.json:
        print(json.dumps(result.as_dict()))
        return EXIT_OK
    width = max(len(result.home), len(result.away))
    print(f"west  {result.home:<{width}}  {result.home_goals}")
    print(f"east  {result.away:<{width}}  {result.away_goals}")
    names = {"goal": "goal", "kick": "kick", "pass": "pass", "free_ball": "free ball"}
    counts = ", ".join(_count(result.count(k), name) for k, name in names.items())
    print(f"{result.steps} steps, {result.sim_seconds:.1f} s of play in {wall:.2f} s; {counts}")
    if args.replay:
        print(f"replay written to {args.replay}")
    return EXIT_OK


def _count(n: int, word: str) -> str:
    if n == 1:
        return f"1 {word}"
    return f"{n} {word}es" if word.endswith(("s", "sh", "ch", "x")) else f"{n} {word}s"


def _render(args: argparse.Namespace) -> int:
    from teamplay.engine.render import save_gif, save_pngs
    from teamplay.engine.replay import read_replay

    replay = read_replay(args.replay)
    if args.gif:
        out = Path(args.gif)
        if not out.parent.exists():
            raise TeamplayError(f"folder {str(out.parent)!r} does not exist")
        count = save_gif(
            replay,
            out,
            every=args.every,
            fps=args.fps,
            scale=args.scale,
            start=args.start,
            end=args.end,
        )
        print(f"wrote {_count(count, 'frame')} to {out}")
    else:
        count = save_pngs(
            replay, args.png, every=args.every, scale=args.scale, start=args.start, end=args.end
        )
        print(f"wrote {_count(count, 'PNG frame')} to {args.png}")
    return EXIT_OK


def _lint_targets(paths: Sequence[str]) -> list[Path]:
    files: list[Path] = []
    for spec in paths:
        path = Path(spec)
        if path.is_dir():
            found = sorted(p for p in path.rglob("*.y*ml") if p.suffix in (".yaml", ".yml"))
            files.extend(found)
        elif path.exists():
            files.append(path)
        else:
            from teamplay.dsl.teams import find_strategy

            files.append(find_strategy(spec))
    return files


def _lint(args: argparse.Namespace) -> int:
    from teamplay.dsl.diagnostics import ERROR, render
    from teamplay.dsl.teams import check_file

    files = _lint_targets(args.paths)
    if not files:
        raise TeamplayError(f"no strategy files (*.yaml) under {' '.join(args.paths)}")
    results = []
    seen: set = set()
    unreadable = False
    for path in files:
        checked = check_file(path)
        diagnostics = []
        for d in checked.diagnostics:
            if args.no_warnings and d.severity != ERROR:
                continue
            if d in seen:  # a base file's problem, already reported for the base itself
                continue
            seen.add(d)
            diagnostics.append(d)
        unreadable |= any(d.code == "TP001" for d in diagnostics)
        results.append((path, checked, diagnostics))
    errors = sum(d.severity == ERROR for _, _, ds in results for d in ds)
    warnings = sum(d.severity != ERROR for _, _, ds in results for d in ds)
    if args.format == "json":
        print(
            json.dumps(
                {
                    "files": [str(p) for p, _, _ in results],
                    "errors": errors,
                    "warnings": warnings,
                    "diagnostics": [d.as_dict() for _, _, ds in results for d in ds],
                },
                indent=2,
            )
        )
    else:
        for _, checked, diagnostics in results:
            for d in diagnostics:
                print(render(d, checked.strategy.sources))
        files_text = _count(len(results), "file")
        if errors or warnings:
            print(f"{files_text}: {_count(errors, 'error')}, {_count(warnings, 'warning')}")
        else:
            print(f"{files_text} checked: no problems")
    if unreadable and errors == sum(d.code == "TP001" for _, _, ds in results for d in ds):
        return EXIT_USAGE  # nothing but unreadable input
    return EXIT_FINDINGS if errors else EXIT_OK


def _tournament(args: argparse.Namespace) -> int:
    from teamplay.apps import tournament as t
    from teamplay.dsl.teams import canonical_spec
    from teamplay.engine.rules import MatchSetup, load_match_file

    paths = [canonical_spec(spec) for spec in args.teams]
    if len(set(paths)) < 2:
        raise TeamplayError("a tournament needs at least two different teams")
    # compile here, so errors show before any worker starts; forked workers reuse the cache
    names = [t.compiled(path).name for path in paths]
    if len(set(names)) != len(names):
        raise TeamplayError(f"two teams share a name: {', '.join(names)}")
    setup = load_match_file(args.rules) if args.rules else MatchSetup()
    rules = setup.rules if args.duration is None else setup.rules.replace(duration=args.duration)
    fixture_list = t.fixtures(paths, args.seeds, args.both_sides, rules)
    backend = t.LocalPool(args.workers)
    started = time.perf_counter()
    if args.quiet or args.json:
        results = t.run(fixture_list, backend)
    else:
        from tqdm import tqdm

        with tqdm(total=len(fixture_list), unit="match", file=sys.stderr, leave=False) as bar:

            def progress(played):
                bar.set_postfix_str(
                    f"{played.home_team} {played.home_goals}:{played.away_goals} {played.away_team}"
                )
                bar.update(1)

            results = t.run(fixture_list, backend, progress)
    wall = time.perf_counter() - started
    table = t.standings(results)
    if args.out:
        t.write_results(Path(args.out), results, table)
    if args.json:
        print(
            json.dumps(
                {
                    "matches": [r.result | {"seed": r.fixture.seed} for r in results],
                    "standings": [s.as_dict() for s in table],
                }
            )
        )
        return EXIT_OK
    print(t.format_table(t.cross_table(results, names)))
    print()
    print(t.format_table(t.standings_rows(table)))
    print(
        f"\n{_count(len(results), 'match')} in {wall:.1f} s with {_count(args.workers, 'worker')}"
    )
    if args.out:
        print(f"results written to {args.out}")
    return EXIT_OK


def _train(args: argparse.Namespace) -> int:
    from teamplay.apps.training import Trainer, curve_path, epochs
    from teamplay.dsl.teams import find_strategy, resolve_team, split_spec
    from teamplay.engine.rules import Rules

    if split_spec(args.team)[1] is not None:
        raise TeamplayError(
            f"train takes the team alone, not {args.team!r}: --out names the model "
            "(and --resume continues it)"
        )
    team = resolve_team(args.team)
    opponents = [resolve_team(spec) for spec in args.against]
    out = Path(args.out) if args.out else Path(find_strategy(args.team).stem + ".npz")
    rules = Rules() if args.duration is None else Rules(duration=args.duration)
    trainer = Trainer(
        team,
        opponents,
        out,
        seed=args.seed,
        rules=rules,
        resume=args.resume,
        checkpoint_every=args.checkpoint_every,
    )
    done = len(trainer.history)
    if done >= args.matches:
        print(f"{out} has {_count(done, 'match')} already; ask for more with --matches")
        return EXIT_OK
    started = time.perf_counter()
    bar = None
    if not args.quiet:
        from tqdm import tqdm

        bar = tqdm(total=args.matches, initial=done, unit="match", desc=team.name, file=sys.stderr)

    def progress(played):
        if bar is None:
            return
        recent = trainer.history[-50:]
        bar.set_postfix_str(
            f"{played.goals_for}:{played.goals_against} v {played.opponent}; "
            f"last {len(recent)}: {sum(p.points for p in recent)} pts"
        )
        bar.update(1)

    try:
        history = trainer.run(args.matches, progress)
    except KeyboardInterrupt:
        if bar is not None:
            bar.close()
        kept = len(trainer.history)
        print(
            f"teamplay: interrupted; {_count(kept, 'finished match')} kept in {out} "
            "(continue with --resume)",
            file=sys.stderr,
        )
        return 130
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - started
    played = len(history) - done
    won = sum(p.goals_for > p.goals_against for p in history)
    drawn = sum(p.goals_for == p.goals_against for p in history)
    print(
        f"{team.name}: {_count(len(history), 'match')} ({played} now, in {wall:.0f} s), "
        f"won {won}, drawn {drawn}, lost {len(history) - won - drawn}"
    )
    curve = epochs(history)
    if curve:
        print("points per epoch of 50: " + ", ".join(str(e["points"]) for e in curve))
    csv_path = curve_path(out)
    png = csv_path.with_suffix(".png")
    print(
        f"model written to {out}; learning curve in {csv_path}"
        + (f" and {png}" if png.exists() else "")
    )
    return EXIT_OK


def _reproduce(args: argparse.Namespace) -> int:
    from teamplay.apps.experiments import Options, run

    options = Options(
        out=Path(args.out),
        train_matches=args.train_matches,
        matches=args.matches,
        seed=args.seed,
        workers=args.workers,
        duration=args.duration,
        shipped_models=args.shipped_models,
    )

    def say(text: str) -> None:
        print(text, file=sys.stderr)

    if args.quiet:
        path = run(options, say)
    else:
        from tqdm import tqdm

        bars: dict[str, tqdm] = {}

        def bar(name: str, total: int) -> tqdm:
            if name not in bars:
                for other in bars.values():
                    other.close()
                bars[name] = tqdm(total=total, unit="match", desc=name, file=sys.stderr)
            return bars[name]

        def training(done: int, total: int) -> None:
            b = bar("training", total)
            b.update(done - b.n)

        try:
            path = run(
                options,
                say,
                lambda played: bar("evaluation", 5 * args.matches).update(1),
                training,
            )
        finally:
            for b in bars.values():
                b.close()
    print(f"report written to {path}")
    return EXIT_OK


def _schema(args: argparse.Namespace) -> int:
    from teamplay.dsl.schema import SCHEMA

    print(json.dumps(SCHEMA, indent=2))
    return EXIT_OK


COMMANDS = {
    "match": _match,
    "render": _render,
    "lint": _lint,
    "tournament": _tournament,
    "train": _train,
    "reproduce": _reproduce,
    "schema": _schema,
}


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
