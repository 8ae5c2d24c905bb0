"""The `teamplay` command line. Every user error is one clear line and exit 2, never a traceback.

Each command is a module of this package with `register(commands)`, which adds its parser, and
`run(args) -> exit code`.
"""

from __future__ import annotations

import argparse
import errno
import sys
from collections.abc import Sequence
from types import ModuleType

from teamplay.util.errors import TeamplayError
from teamplay.util.files import os_reason
from teamplay.util.stopping import exit_status, sigterm_raises, stop_word
from teamplay.util.terminal import printable

from . import (
    lint,
    match,
    render,
    reproduce,
    schema,
    teams,
    test,
    tournament,
    trace,
    train,
    tune,
    view,
)
from .common import EXIT_USAGE, Parser, UsageError

COMMANDS: dict[str, ModuleType] = {
    "match": match,
    "render": render,
    "lint": lint,
    "tournament": tournament,
    "train": train,
    "tune": tune,
    "reproduce": reproduce,
    "schema": schema,
    "teams": teams,
    "test": test,
    "trace": trace,
    "view": view,
}


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    from teamplay.dsl import native
    from teamplay.engine import world

    built = native.ACTIVE and world._move_robots is not None
    code = "native kernels" if built else "pure Python: no native kernels, slower, same results"
    try:
        installed = version("teamplay")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        installed = "unknown"
    return f"teamplay {installed} ({code})"


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="teamplay",
        description="Robot-soccer teams written as strategy files, played on SoccerBots rules.",
        epilog="examples:  teamplay teams                        (the shipped teams, by name)\n"
        "           teamplay match HOME AWAY --seed 3 --replay m.jsonl.gz\n"
        "           teamplay lint my-team.yaml\n"
        "           teamplay tournament TEAM TEAM TEAM --seeds 3 --both-sides\n"
        "           teamplay train LEARNING-TEAM --against TEAM TEAM --matches 100\n"
        "           teamplay reproduce --out out/reproduce\n"
        "a team is a strategy file or a shipped team's name; a learning team plays another "
        "model as TEAM=MODEL.npz\n"
        "docs: docs/language.md (the language), docs/teams.md (the shipped teams), "
        "docs/learning.md",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=_version())
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for module in COMMANDS.values():
        module.register(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except UsageError as exc:
        print(f"teamplay: error: {printable(exc)}", file=sys.stderr)
        return EXIT_USAGE
    except SystemExit as exc:  # --help
        return int(exc.code or 0)
    try:
        with sigterm_raises():
            code: int = COMMANDS[args.command].run(args)
            sys.stdout.flush()  # (a full disk under a redirected stdout shows here, not at exit)
        return code
    except TeamplayError as exc:
        for problem in getattr(exc, "problems", None) or [exc]:  # (a file with several)
            print(f"teamplay: error: {printable(problem, lines=True)}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt as exc:  # Ctrl-C or SIGTERM where the command keeps nothing
        print(f"teamplay: {stop_word(exc)}", file=sys.stderr)
        return exit_status(exc)
    except BrokenPipeError:
        # the reader (say `| head`) went away: stop quietly, as Unix tools do
        _drop_stdout()
        return 1
    except OSError as exc:  # a file no command foresaw, or stdout on a full disk
        reason = os_reason(exc)
        if exc.filename is None and exc.errno in _FULL:  # stdout, redirected to a full disk
            _drop_stdout()
            print(f"teamplay: error: the output: cannot write: {reason}", file=sys.stderr)
        elif exc.filename is None:  # (too many open files, no memory to start a worker...)
            print(f"teamplay: error: {reason}", file=sys.stderr)
        else:
            print(f"teamplay: error: {printable(exc.filename)}: {reason}", file=sys.stderr)
        return EXIT_USAGE


# errors of a write to a file that has no name here: stdout, redirected to a full disk
_FULL = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EIO, errno.EROFS}


def _drop_stdout() -> None:
    """Point stdout at /dev/null, so that nothing more is written to a reader that went away
    or a disk that is full (not even at exit)."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # pragma: no cover - stdout already closed
        pass


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
