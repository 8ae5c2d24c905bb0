"""`teamplay schema`: print the JSON Schema of strategy files, for editors."""

from __future__ import annotations

import argparse
import json

from .common import EXIT_OK


def register(commands) -> None:
    commands.add_parser("schema", help="print the JSON Schema of strategy files")


def run(args: argparse.Namespace) -> int:
    from teamplay.dsl.schema import SCHEMA

    print(json.dumps(SCHEMA, indent=2))
    return EXIT_OK
