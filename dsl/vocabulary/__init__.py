"""The vocabulary: every built-in name and function of the language, in one registry.

Each entry carries its type, unit, doc, implementation and how the compiler lowers it
(`registry.py`), so the checker, the compiler and docs/vocabulary.md all read the same table.
The entries live by subject: `values`, `geometry`, `numbers`, `schemas` (motor schemas and
fields), `costs` (the paper's cost terms) and `aggregates`. At run time a vector is a Python
`complex` (x + y·j): egocentric, in the field's global orientation, in metres.

Types: `number`, `vector`, `boolean`, `robots` (a set: teammates or opponents), `robot` (one robot
of a set, inside an aggregate; usable wherever a vector is), `role` (one of the team's roles).
Units: `m`, `s`, `rad`, their quotients (`m/s`, `rad/s`) and products, or none.
"""

from __future__ import annotations

from . import (  # noqa: F401  (registers)
    aggregates,
    costs,
    geometry,
    memory,
    numbers,
    schemas,
    values,
)
from .inline import HELPERS
from .numbers import INF, OPERATORS
from .registry import (
    BOOLEAN,
    FUNCTIONS,
    NUMBER,
    ROBOT,
    ROBOTS,
    ROLE,
    TYPES,
    VALUES,
    VECTOR,
    Function,
    Param,
    Source,
    Value,
)

__all__ = [
    "BOOLEAN",
    "FUNCTIONS",
    "HELPERS",
    "INF",
    "NUMBER",
    "OPERATORS",
    "ROBOT",
    "ROBOTS",
    "ROLE",
    "SUBJECTS",
    "TYPES",
    "VALUES",
    "VECTOR",
    "Function",
    "Param",
    "Source",
    "Value",
    "known_names",
]


# the sections of docs/vocabulary.md, in order
SUBJECTS = (
    "Geometry",
    "Numbers",
    "Motor schemas and fields",
    "The paper's cost terms",
    "Aggregates over robot sets",
    "Roles and memory",
)


def known_names() -> list[str]:
    return sorted([*VALUES, *FUNCTIONS])
