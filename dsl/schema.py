"""The JSON Schema of strategy files, for editors' YAML plugins (docs/editor.md).

It describes the structure (sections, fields, kinds of value); formulas are strings to it. The
checker is the authority: a file the schema accepts can still have formula errors.
"""

from __future__ import annotations

from typing import Any

from teamplay.learn.qlambda import Settings

from .load.fields import (
    ASSIGN_KEYS,
    BEHAVIOUR_KEYS,
    FEATURE_KEYS,
    LEARN_KEYS,
    PARAM_KEYS,
    REWARD_KEYS,
    TOP_LEVEL,
    UNITS,
)
from .load.reader import SIGNED_PATTERN

_FORMULA = {"type": ["string", "number", "boolean"], "description": "a formula"}
_NAME = {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_]*$"}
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

_STEP_MODES: dict[str, Any] = {
    "player": {"type": "integer", "minimum": 0, "description": "this player number"},
    "players": {"type": "array", "items": {"type": "integer", "minimum": 0}},
    "closest": {**_FORMULA, "description": "the robot(s) closest to this point (by sensing)"},
    "lowest": {**_NAME, "description": "the robot(s) with the lowest broadcast value"},
    "rest": {"const": True, "description": "every robot not yet assigned"},
    "match": {
        **_FORMULA,
        "description": "a robot set: each winner matched to a distinct one, least total distance",
    },
    "at": {**_FORMULA, "description": "`match`: the point of each target `it` (default: it)"},
    "count": {"type": "integer", "minimum": 1, "description": "how many robots win"},
    "hysteresis": {
        **_FORMULA,
        "minimum": 0,
        "description": "a margin the holder keeps: off the cost of the robot that claimed the role",
    },
    "fallback": {**_FORMULA, "description": "`lowest`: when a cost is unheard, closest to this"},
    "below": {**_FORMULA, "description": "only robots whose value is below this"},
}
assert set(_STEP_MODES) == ASSIGN_KEYS

_SETTING_KINDS = {float: {"type": "number"}, int: {"type": "integer"}, str: {"type": "string"}}
_LEARN: dict[str, Any] = {
    "type": "object",
    "additionalProperties": False,
    "required": ["actions", "state"],
    "description": "Q(λ) chooses a role for each robot the steps before it leave",
    "properties": {
        "actions": {
            "type": "array",
            "minItems": 2,
            "items": _NAME,
            "description": LEARN_KEYS["actions"],
        },
        "state": {
            "type": "object",
            "minProperties": 1,
            "propertyNames": _NAME,
            "description": LEARN_KEYS["state"],
            "additionalProperties": {
                "oneOf": [
                    _FORMULA,
                    {
                        "type": "object",
                        "additionalProperties": False,
                        "required": ["value"],
                        "properties": {
                            "value": {**_FORMULA, "description": FEATURE_KEYS["value"]},
                            "each": {**_NAME, "description": FEATURE_KEYS["each"]},
                            "range": {
                                "type": "array",
                                "items": {"type": "number"},
                                "minItems": 2,
                                "maxItems": 2,
                                "description": FEATURE_KEYS["range"],
                            },
                            "tiles": {
                                "type": "integer",
                                "minimum": 1,
                                "description": FEATURE_KEYS["tiles"],
                            },
                        },
                    },
                ]
            },
        },
        "reward": {
            "type": "object",
            "additionalProperties": False,
            "description": LEARN_KEYS["reward"],
            "properties": {
                "goal_for": {"type": "number", "description": REWARD_KEYS["goal_for"]},
                "goal_against": {"type": "number", "description": REWARD_KEYS["goal_against"]},
                "shaping": {**_FORMULA, "description": REWARD_KEYS["shaping"]},
            },
        },
        "every": {"type": "number", "exclusiveMinimum": 0, "description": LEARN_KEYS["every"]},
        "learner": {
            "type": "object",
            "additionalProperties": False,
            "description": LEARN_KEYS["learner"],
            "properties": {
                name: _SETTING_KINDS[type(getattr(Settings(), name))]
                for name in Settings.__dataclass_fields__
            },
        },
        "model": {"type": "string", "description": LEARN_KEYS["model"]},
    },
}
assert set(_LEARN["properties"]) == set(LEARN_KEYS)
assert set(_LEARN["properties"]["reward"]["properties"]) == set(REWARD_KEYS)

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
                "optimal": {
                    "type": "object",
                    "description": "roles to broadcast cost lets: least total cost wins",
                    "propertyNames": _NAME,
                    "properties": {"hysteresis": _FORMULA},
                    "additionalProperties": _NAME,
                },
                "learn": _LEARN,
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
