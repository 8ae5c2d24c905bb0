"""`teamplay teams`: the shipped teams, by the name that plays them, with what each is."""

from __future__ import annotations

import argparse
import shutil
import textwrap

from .common import EXIT_OK


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    commands.add_parser("teams", help="list the shipped teams and what each is")


def run(args: argparse.Namespace) -> int:
    from teamplay.dsl.load import load_strategy
    from teamplay.dsl.teams import shipped_teams

    rows = []
    for name, path in shipped_teams().items():
        strategy, _ = load_strategy(path)
        rows.append((name, strategy.team, " ".join(strategy.description.split())))
    width = max(len(name) for name, _, _ in rows)
    team_width = max(len(team) for _, team, _ in rows)
    room = max(30, shutil.get_terminal_size().columns - width - team_width - 5)
    for name, team, description in rows:
        print(f"{name:<{width}}  {team:<{team_width}}  {textwrap.shorten(description, room)}")
    print("\nplay one: teamplay match NAME NAME; the files are in the package's strategies folder")
    return EXIT_OK
