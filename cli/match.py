"""`teamplay match HOME AWAY`: play one match and print the score."""

from __future__ import annotations

import argparse
import json
import time
from contextlib import nullcontext
from pathlib import Path
from typing import TYPE_CHECKING, Any

from teamplay.util.files import cannot_write, check_not_inputs, check_output, no_temporaries_left
from teamplay.util.terminal import printable

from .common import EXIT_OK, add_set_option, count, overrides, progress_bar, seconds, seed

if TYPE_CHECKING:
    from teamplay.engine.match import Match, MatchResult
    from teamplay.engine.rules import Rules


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    match = commands.add_parser("match", help="play one match and print the score")
    match.add_argument(
        "home",
        help="strategy file or shipped team name (TEAM=MODEL.npz: a learning team with "
        "that model); plays west, kicks off",
    )
    match.add_argument("away", help="strategy file or shipped team name; plays east")
    match.add_argument("--seed", type=seed, default=0, help="random seed (default 0)")
    match.add_argument("--duration", type=seconds, help="match length in seconds (default 600)")
    match.add_argument("--rules", metavar="FILE", help="match file: rule overrides and faults")
    match.add_argument("--json", action="store_true", help="print the result as one JSON object")
    match.add_argument(
        "--replay", metavar="PATH", help="write a replay with the decision trace (.jsonl[.gz])"
    )
    match.add_argument(
        "--view", metavar="FILE.html", help="write the match viewer (and the replay beside it)"
    )
    add_set_option(match, "home or away (or the team's name)")
    match.add_argument("--quiet", action="store_true", help="no progress bar")


def _inputs(args: argparse.Namespace, *teams: Any) -> list[tuple[str, str]]:
    """What the match reads: each team's files (with the files it extends), its model, the
    match file."""
    from teamplay.dsl.teams import split_spec

    out = [(args.rules, "the match file")] if args.rules else []
    for spec, team in zip((args.home, args.away), teams):
        strategy = team.checked.strategy
        out += [(path, f"a strategy file of {printable(team.name)}") for path in strategy.sources]
        model = split_spec(spec)[1]
        if model is not None:
            out.append((model, f"the model of {printable(team.name)}"))
    return out


def _play(match: Match, args: argparse.Namespace, rules: Rules, title: str) -> MatchResult:
    if args.quiet or args.json:
        return match.run()
    with progress_bar(total=rules.steps, unit="step", desc=title, leave=False) as bar:
        return match.run(progress=lambda done, total: bar.update(done - bar.n))


def run(args: argparse.Namespace) -> int:
    from teamplay.dsl.teams import resolve_team
    from teamplay.engine.match import Match
    from teamplay.engine.replay import ReplayWriter
    from teamplay.engine.rules import MatchSetup, load_match_file

    setup = load_match_file(args.rules) if args.rules else MatchSetup()
    rules = setup.rules
    if args.duration is not None:
        rules = rules.replace(duration=args.duration)
    sets = overrides(
        args.set,
        {"home": (args.home, {"home", args.home}), "away": (args.away, {"away", args.away})},
    )
    home = resolve_team(args.home, sets["home"])
    away = resolve_team(args.away, sets["away"])
    page = Path(args.view) if args.view else None
    replay = args.replay
    if page is not None and replay is None:  # the viewer reads a replay: write one beside it
        replay = str(page.with_name(page.name.removesuffix(".html") + ".jsonl.gz"))
    outputs = [(replay, "the replay"), (page, "the viewer page")]
    check_not_inputs(outputs, _inputs(args, home, away))
    for path, what in outputs:
        if path is not None:
            check_output(path, what)
    recorder = ReplayWriter(replay) if replay else None
    match = Match(home, away, rules=rules, seed=args.seed, faults=setup.faults, recorder=recorder)
    started = time.perf_counter()
    try:
        with no_temporaries_left(replay) if replay else nullcontext():
            result = _play(match, args, rules, f"{home.name} v {away.name}")
    except OSError as exc:  # the replay could not be written: the match is played again as is
        again = f"nothing was kept (the same --seed {args.seed} plays the same match again)"
        raise cannot_write(replay, "the replay", exc, again) from None
    wall = time.perf_counter() - started
    if args.json:
        print(json.dumps(result.as_dict()))
        if page is not None:
            from .view import write

            write(Path(replay), page, open_it=False)
        return EXIT_OK
    west, east = printable(result.home), printable(result.away)
    width = max(len(west), len(east))
    print(f"west  {west:<{width}}  {result.home_goals}")
    print(f"east  {east:<{width}}  {result.away_goals}")
    names = {"goal": "goal", "kick": "kick", "pass": "pass", "free_ball": "free ball"}
    counts = ", ".join(count(result.count(k), name) for k, name in names.items())
    print(f"{result.steps} steps, {result.sim_seconds:.1f} s of play in {wall:.2f} s; {counts}")
    if replay:
        print(f"replay written to {printable(replay)}")
    if page is not None:
        from .view import write

        write(Path(replay), page, open_it=False)
        print(f"viewer written to {printable(page)}")
    return EXIT_OK
