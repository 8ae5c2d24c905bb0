"""The reader of a `learn` assignment step: actions, state, reward, every, learner, model."""

from __future__ import annotations

import math
from typing import Any

from teamplay.util.errors import Place
from teamplay.util.yamlsource import YamlList, YamlMap

from ..nodes import Span
from ..strategy import Feature, LearnStep, Ref, Reward, Setting
from .fields import EVERY, FEATURE_KEYS, GOAL_REWARD, LEARN_KEYS, REWARD_KEYS
from .reader import Reader, is_number, is_whole


def read_learn(read: Reader, how: Any, span: Span, value_place: Place) -> LearnStep | None:
    """`- learn: {actions, state, reward, every, learner, model}`: Q(λ) picks the roles."""
    if not isinstance(how, YamlMap):
        read.report(
            "TP002",
            "`learn` takes a mapping: {actions: [roles], state: {...}, learner: {...}}",
            value_place,
        )
        return None
    read.unknown_keys(how, LEARN_KEYS, "unknown field `{}` in a learn step", "a learn step")
    actions: tuple[Ref, ...] = ()
    given = how.get("actions")
    if isinstance(given, YamlList) and all(isinstance(a, str) for a in given):
        actions = tuple(read.ref(a, given.item_place(i)) for i, a in enumerate(given))
    else:
        where = how.value_place("actions") if "actions" in how else how.place
        read.report("TP002", "`learn` needs `actions`: a list of role names", where)
    state: list[Feature] = []
    if isinstance(how.get("state"), YamlMap) and how["state"]:
        for name, item, place, _ in read.entries(how, "state"):
            feature = _feature(read, how["state"], name, item, place)
            if feature is not None:
                state.append(feature)
    else:
        where = how.value_place("state") if "state" in how else how.place
        read.report("TP002", "`learn` needs `state`: a mapping of names to number formulas", where)
    every = 0.5
    if "every" in how:
        problem = EVERY.problem(how["every"])
        if problem is None:
            every = float(how["every"])
        else:
            read.report("TP113", f"`every` {problem}", how.value_place("every"))
    model = model_span = None
    if "model" in how:
        if isinstance(how["model"], str) and how["model"].strip():
            model = how["model"]
            model_span = Span.at(how.value_place("model"), len(model))
        else:
            read.report(
                "TP002", "`model` takes the path of a .npz model file", how.value_place("model")
            )
    return LearnStep(
        span,
        actions,
        tuple(state),
        every,
        _reward(read, how),
        _settings(read, how),
        model,
        model_span,
    )


def _reward(read: Reader, how: YamlMap) -> Reward:
    if "reward" not in how:
        return Reward()
    reward = how["reward"]
    if not isinstance(reward, YamlMap):
        read.report(
            "TP002",
            "`reward` takes {goal_for: 1, goal_against: -1, shaping: formula}",
            how.value_place("reward"),
        )
        return Reward()
    read.unknown_keys(reward, REWARD_KEYS, "unknown field `{}` in `reward`", "reward")
    goals = {"goal_for": 1.0, "goal_against": -1.0}
    for key in goals:
        if key in reward:
            problem = GOAL_REWARD.problem(reward[key])
            if problem is None:
                goals[key] = float(reward[key])
            elif not is_number(reward[key]):
                read.report("TP002", f"`{key}` must be a number", reward.value_place(key))
            else:
                read.report("TP113", f"`{key}` {problem}", reward.value_place(key))
    shaping = read.formula(reward, "shaping", "`shaping`") if "shaping" in reward else None
    return Reward(goals["goal_for"], goals["goal_against"], shaping)


def _settings(read: Reader, how: YamlMap) -> tuple[Setting, ...]:
    if "learner" not in how:
        return ()
    settings = how["learner"]
    if not isinstance(settings, YamlMap):
        read.report(
            "TP002",
            "`learner` takes a mapping of settings such as {alpha: 0.1, lam: 0.8}",
            how.value_place("learner"),
        )
        return ()
    return tuple(
        Setting(str(key), value, Span.at(settings.key_place(key), len(str(key))))
        for key, value in settings.items()
    )


def _feature(read: Reader, state: YamlMap, name: str, item: Any, place: Place) -> Feature | None:
    span = Span.at(place, len(name))
    if not isinstance(item, YamlMap):
        formula = read.formula(state, name, f"state `{name}`")
        return None if formula is None else Feature(name, span, formula)
    read.unknown_keys(item, FEATURE_KEYS, "unknown field `{}` in a state entry", "an entry")
    if "value" not in item:
        read.report("TP002", f"state `{name}` needs a `value` formula", item.place)
        return None
    formula = read.formula(item, "value", f"state `{name}`")
    if formula is None:
        return None
    each = None
    if "each" in item:
        if isinstance(item["each"], str) and item["each"].isidentifier():
            each = read.ref(item["each"], item.value_place("each"))
        else:
            read.report(
                "TP002", "`each` takes a robot set such as `opponents`", item.value_place("each")
            )
    bounds = None
    if "range" in item:
        low_high = item["range"]
        if (
            isinstance(low_high, YamlList)
            and len(low_high) == 2
            and all(is_number(v) for v in low_high)
            and math.isfinite(low_high[0])
            and math.isfinite(low_high[1])
            and low_high[0] < low_high[1]
        ):
            bounds = (float(low_high[0]), float(low_high[1]))
        else:
            read.report(
                "TP113", "`range` takes [low, high] with low < high", item.value_place("range")
            )
    tiles = 8
    if "tiles" in item:
        if is_whole(item["tiles"]) and 1 <= item["tiles"] <= 1000:
            tiles = item["tiles"]
        else:
            read.report(
                "TP113", "`tiles` must be a whole number, 1 to 1000", item.value_place("tiles")
            )
    return Feature(name, span, formula, each, bounds, tiles)
