"""The JSON Schema of strategy files, for editors' YAML plugins (docs/editor.md).

It describes the structure (sections, fields, kinds of value); formulas are strings to it. The
checker is the authority: a file the schema accepts can still have formula errors.
"""

from __future__ import annotations

from typing import Any

from .kinds.base import KINDS, step_keys
from .load.fields import (
    BEHAVIOUR_KEYS,
    FORMULA_SCHEMA,
    NAME_SCHEMA,
    PARAM_KEYS,
    TOP_LEVEL,
    UNITS,
)
from .load.reader import SIGNED_PATTERN

_FORMULA = FORMULA_SCHEMA
_NAME = NAME_SCHEMA
# a name, or a name with parameters: `in_our_half(r)`, `hold(zone)`
_SIGNED = {"type": "string", "pattern": SIGNED_PATTERN}
# a behaviour to run: a name, or a call with arguments: `hold(north_zone)`
_USE = {"type": "string", "minLength": 1}

_BEHAVIOUR: dict[str, Any] = {
    "oneOf": [
        {"type": "string", "description": "shorthand for {move: <formula>}"},
        {
            "type": "object",
            "additionalProperties": False,
            "properties": {
                "doc": {"type": "string", "description": BEHAVIOUR_KEYS["doc"]},
                "move": {**_FORMULA, "description": BEHAVIOUR_KEYS["move"]},
                "heading": {**_FORMULA, "description": BEHAVIOUR_KEYS["heading"]},
                "speed": {**_FORMULA, "description": BEHAVIOUR_KEYS["speed"]},
                "kick": {**_FORMULA, "description": BEHAVIOUR_KEYS["kick"]},
                "use": {**_USE, "description": BEHAVIOUR_KEYS["use"]},
                "when": {**_FORMULA, "description": "in a `select` case: when it runs"},
                "select": {
                    "type": "array",
                    "minItems": 1,
                    "items": {"$ref": "#/$defs/behaviour"},
                    "description": BEHAVIOUR_KEYS["select"],
                },
                "table": {
                    "type": "object",
                    "additionalProperties": False,
                    "required": ["state", "actions"],
                    "properties": {
                        "state": _FORMULA,
                        "actions": {"type": "array", "minItems": 1, "items": _USE},
                    },
                    "description": BEHAVIOUR_KEYS["table"],
                },
            },
        },
    ]
}

# every key of a `role: {...}` step, from the assign-step kinds' entries (a key two kinds share
# is one field object, so it is described once)
_STEP_MODES: dict[str, Any] = {
    f.name: {**f.schema, "description": f.doc} for kind in KINDS.values() for f in kind.fields
}
assert set(_STEP_MODES) == step_keys()


SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "$id": "https://teamplay.invalid/strategy.schema.json",
    "title": "teamplay strategy file",
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "team": {"type": "string", "description": TOP_LEVEL["team"]},
        "description": {"type": "string", "description": TOP_LEVEL["description"]},
        "extends": {
            "oneOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}}],
            "description": TOP_LEVEL["extends"],
        },
        "params": {
            "type": "object",
            "description": TOP_LEVEL["params"],
            "propertyNames": _NAME,
            "additionalProperties": {
                "oneOf": [
                    {"type": "number"},
                    {
                        "type": "object",
                        "additionalProperties": False,
                        "required": ["value"],
                        "properties": {
                            "value": {"type": "number"},
                            "range": {
                                "type": "array",
                                "items": {"type": "number"},
                                "minItems": 2,
                                "maxItems": 2,
                            },
                            "unit": {"enum": list(UNITS)},
                            "doc": {"type": "string"},
                        },
                    },
                ]
            },
        },
        "let": {
            "type": "object",
            "description": TOP_LEVEL["let"],
            "propertyNames": _SIGNED,
            "additionalProperties": _FORMULA,
        },
        "broadcast": {"type": "array", "items": _NAME, "description": TOP_LEVEL["broadcast"]},
        "memory": {"type": "number", "minimum": 0, "description": TOP_LEVEL["memory"]},
        "behaviours": {
            "type": "object",
            "description": TOP_LEVEL["behaviours"],
            "propertyNames": _SIGNED,
            "additionalProperties": {"$ref": "#/$defs/behaviour"},
        },
        "roles": {
            "type": "object",
            "description": TOP_LEVEL["roles"],
            "propertyNames": _NAME,
            "additionalProperties": {"$ref": "#/$defs/behaviour"},
        },
        "assign": {
            "description": TOP_LEVEL["assign"],
            "oneOf": [
                {"type": "array", "items": {"$ref": "#/$defs/step"}},
                {
                    "type": "object",
                    "description": "extending: inherited steps replaced by role, or `remove`",
                    "propertyNames": _NAME,
                    "additionalProperties": {
                        "oneOf": [{"const": "remove"}, {"$ref": "#/$defs/how"}]
                    },
                },
            ],
        },
        "remove": {"type": "array", "items": _NAME, "description": TOP_LEVEL["remove"]},
    },
    "$defs": {
        "behaviour": _BEHAVIOUR,
        "how": {"type": "object", "additionalProperties": False, "properties": _STEP_MODES},
        "step": {
            "type": "object",
            "minProperties": 1,
            "maxProperties": 1,
            "properties": {
                kind.section: kind.schema
                for kind in KINDS.values()
                if kind.section is not None and kind.schema is not None
            },
            "additionalProperties": {"$ref": "#/$defs/how"},
        },
    },
}
assert set(SCHEMA["properties"]) == set(TOP_LEVEL)
assert set(_BEHAVIOUR["oneOf"][1]["properties"]) == {*BEHAVIOUR_KEYS, "when"}
assert set(SCHEMA["properties"]["params"]["additionalProperties"]["oneOf"][1]["properties"]) == (
    PARAM_KEYS
)
