"""The JSON Schema of scenario files, for editors (formulas are strings to it; the checker is
the authority). Built from the loader's tables of fields."""

from __future__ import annotations

from typing import Any

from .load import EXPECT_KEYS, FILE_KEYS, SCENARIO_KEYS, SETUP_KEYS

_FORMULA = {"type": ["string", "boolean"], "description": "a formula"}
_POINT = {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}
_ROBOT = {
    "oneOf": [
        {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 3},
        {
            "type": "object",
            "additionalProperties": False,
            "required": ["at"],
            "properties": {"at": _POINT, "heading": {"type": "number"}},
        },
    ]
}
_BALL = {
    "oneOf": [
        _POINT,
        {
            "type": "object",
            "additionalProperties": False,
            "required": ["at"],
            "properties": {"at": _POINT, "velocity": _POINT},
        },
    ]
}
_ROBOTS = {
    "type": "object",
    "propertyNames": {"pattern": "^[0-9]+$"},
    "additionalProperties": _ROBOT,
}
_EXPECTATION = {
    "type": "object",
    "additionalProperties": False,
    "minProperties": 1,
    "properties": {
        key: ({"type": "number", "minimum": 0} if key in ("within", "after", "until") else _FORMULA)
        | {"description": text}
        for key, text in EXPECT_KEYS.items()
    },
}
_FIELDS: dict[str, Any] = {
    "name": {"type": "string"},
    "doc": {"type": "string"},
    "team": {"type": "string"},
    "opponent": {"type": "string"},
    "side": {"enum": ["west", "east"]},
    "set": {"type": "object", "additionalProperties": {"type": "number"}},
    "opponent_set": {"type": "object", "additionalProperties": {"type": "number"}},
    "rules": {"type": "object"},
    "faults": {"type": "array", "items": {"type": "object"}},
    "setup": {
        "type": "object",
        "additionalProperties": False,
        "properties": {"ball": _BALL, "home": _ROBOTS, "away": _ROBOTS},
    },
    "seeds": {
        "oneOf": [
            {"type": "integer", "minimum": 1},
            {"type": "array", "items": {"type": "integer", "minimum": 0}, "minItems": 1},
        ]
    },
    "rate": {"type": "number", "exclusiveMinimum": 0, "maximum": 1},
    "each_seed": {"type": "boolean"},
    "expect": {"type": "array", "minItems": 1, "items": _EXPECTATION},
}
assert set(_FIELDS) == set(SCENARIO_KEYS) and set(SETUP_KEYS) == {"ball", "home", "away"}
_SCENARIO = {
    "type": "object",
    "additionalProperties": False,
    "properties": {k: v | {"description": SCENARIO_KEYS[k]} for k, v in _FIELDS.items()},
}
SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "$id": "https://teamplay.invalid/scenario.schema.json",
    "title": "teamplay scenario file",
    "type": "object",
    "additionalProperties": False,
    "required": ["scenarios"],
    "properties": {
        "scenarios": {
            "type": "array",
            "items": _SCENARIO | {"required": ["name", "expect"]},
            "description": FILE_KEYS["scenarios"],
        },
        "defaults": _SCENARIO | {"description": FILE_KEYS["defaults"]},
    },
}
