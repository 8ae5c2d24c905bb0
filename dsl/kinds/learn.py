"""`- learn: {...}`: Q(λ) chooses a role for each robot the steps before it leave. Its reader
is `dsl/load/learn.py`, its checks `dsl/check/learn.py`, its decisions `dsl/runtime/learner.py`
(the compiled code calls the learner after the auction: `dsl/compile/assignment.py`)."""

from __future__ import annotations

from typing import Any

from teamplay.learn.qlambda import Settings

from ..check.kinds import Checks
from ..check.learn import check_learn
from ..load.fields import FEATURE_KEYS, LEARN_KEYS, REWARD_KEYS
from ..load.learn import read_learn
from ..runtime.auction import LEARN as TO_THE_LEARNER
from ..runtime.auction import PlanStep
from ..strategy import LearnStep
from .base import Kind, register
from .options import FORMULA, NAME

_SETTING_KINDS = {float: {"type": "number"}, int: {"type": "integer"}, str: {"type": "string"}}
SCHEMA: dict[str, Any] = {
    "type": "object",
    "additionalProperties": False,
    "required": ["actions", "state"],
    "description": "Q(λ) chooses a role for each robot the steps before it leave",
    "properties": {
        "actions": {
            "type": "array",
            "minItems": 2,
            "items": NAME,
            "description": LEARN_KEYS["actions"],
        },
        "state": {
            "type": "object",
            "minProperties": 1,
            "propertyNames": NAME,
            "description": LEARN_KEYS["state"],
            "additionalProperties": {
                "oneOf": [
                    FORMULA,
                    {
                        "type": "object",
                        "additionalProperties": False,
                        "required": ["value"],
                        "properties": {
                            "value": {**FORMULA, "description": FEATURE_KEYS["value"]},
                            "each": {**NAME, "description": FEATURE_KEYS["each"]},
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
                "shaping": {**FORMULA, "description": REWARD_KEYS["shaping"]},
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
assert set(SCHEMA["properties"]) == set(LEARN_KEYS)
assert set(SCHEMA["properties"]["reward"]["properties"]) == set(REWARD_KEYS)


def _check(checker: Checks, step: LearnStep, index: int, last: bool) -> None:
    check_learn(checker, step, last)


def _plan(index: int, step: LearnStep, roles: Any, team_size: int) -> PlanStep:
    return PlanStep("rest", TO_THE_LEARNER)  # the robots left go to the learner


LEARN = register(
    Kind(
        name="learn",
        doc="a role for each robot the steps before it leave, chosen by Q(λ) from its state "
        "(its action values are the record's `values`)",
        step=LearnStep,
        written="`learn: {actions, state, reward, every, learner, model}`",
        modes=(),
        fields=(),
        read=read_learn,
        check=_check,
        plan=_plan,
        section="learn",
        schema=SCHEMA,
    )
)
