"""`teamplay view REPLAY`: the replay as one HTML page that plays the match, in any browser."""

from __future__ import annotations

import argparse
import webbrowser
from pathlib import Path

from teamplay.util.files import cannot_write, check_not_inputs, check_output

from .common import EXIT_OK


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    view = commands.add_parser(
        "view",
        help="write a replay's match viewer: one HTML page, no network needed",
        description="Write one self-contained HTML page that plays the match: the field, the "
        "robots with their numbers and roles, the ball, score and clock; play, pause, speed, "
        "a scrubber and keys; the events, each a click away; and, for a replay recorded by "
        "`teamplay match --replay`, why each robot does what it does (click it): the auction "
        "that gave its role, its price against the best rival's, its behaviour's branch with "
        "file and line, its broadcasts and learned values.",
    )
    view.add_argument("replay", help="replay file written by `teamplay match --replay`")
    view.add_argument("-o", "--out", metavar="FILE.html", help="the page (default: beside REPLAY)")
    view.add_argument("--open", action="store_true", help="open it in the web browser")


def default_page(replay: Path) -> Path:
    stem = replay.name.removesuffix(".gz").removesuffix(".jsonl").removesuffix(".json")
    return replay.with_name(stem + ".html")


def write(replay: Path, out: Path, open_it: bool) -> Path:
    from teamplay.apps.viewer import write_viewer

    check_not_inputs([(out, "the viewer page")], [(replay, "the replay")])
    check_output(out, "the viewer page")
    try:
        write_viewer(replay, out)
    except OSError as exc:
        raise cannot_write(out, "the viewer page", exc, f"{replay} is kept") from None
    if open_it:
        webbrowser.open(out.resolve().as_uri())
    return out


def run(args: argparse.Namespace) -> int:
    replay = Path(args.replay)
    out = write(replay, Path(args.out) if args.out else default_page(replay), args.open)
    print(f"viewer written to {out}")
    return EXIT_OK
