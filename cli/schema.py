"""`teamplay schema`: print the JSON Schema of strategy files (or scenario files), for
editors."""

from __future__ import annotations

import argparse
import json

from .common import EXIT_OK


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    schema = commands.add_parser("schema", help="print the JSON Schema of strategy files")
    schema.add_argument(
        "--scenario", action="store_true", help="the schema of scenario files instead"
    )


def run(args: argparse.Namespace) -> int:
    if args.scenario:
        from teamplay.apps.scenarios.schema import SCHEMA
    else:
        from teamplay.dsl.schema import SCHEMA

    print(json.dumps(SCHEMA, indent=2))
    return EXIT_OK
