"""The `learn` step's checks: the last step, roles as actions, number features with ranges,
learner settings the learner takes, and a model file that exists."""

from __future__ import annotations

from pathlib import Path

from teamplay.learn.qlambda import QLambda, Settings
from teamplay.learn.tiles import Feature
from teamplay.util.names import did_you_mean

from ..strategy import LearnStep
from ..vocabulary import BOOLEAN, NUMBER, ROBOTS, VALUES
from .kinds import ANY, Checks, Env

_KINDS = {float: "a number", int: "a whole number", str: "a word"}


def check_learn(checker: Checks, step: LearnStep, last: bool) -> None:
    if not last:
        checker.report(
            "TP116",
            "`learn` must be the last assign step: it takes every robot the steps before it leave",
            step.span,
        )
    for action in step.actions:
        checker.role(action)
    if 0 < len(step.actions) < 2:
        checker.report(
            "TP116", "`learn` needs at least two actions to choose between", step.actions[0].span
        )
    names = [a.name for a in step.actions]
    for i, action in enumerate(step.actions):
        if action.name in names[:i]:
            checker.report("TP116", f"action `{action.name}` is listed twice", action.span)
    values = _settings(checker, step)
    cmac = values.get("approximator", Settings().approximator) == "cmac"
    _features(checker, step, cmac)
    checker.formula(step.reward.shaping, NUMBER, "`shaping`")
    if step.model is not None and step.model_span is not None:
        path = Path(step.span.path).parent / step.model
        if not path.is_file():
            checker.report(
                "TP117",
                f"no trained model at `{step.model}` yet: matches cannot play this team",
                step.model_span,
                f"train one: teamplay train {checker.s.path} --against TEAM --out {path}",
            )
        elif not checker.out or all(d.severity != "error" for d in checker.out):
            _model(checker, step, path)


def _model(checker: Checks, step: LearnStep, path: Path) -> None:
    """TP120 when the model file does not fit the step (what a match would refuse)."""
    from teamplay.util.errors import ModelError

    problem: str | None
    try:
        learner = QLambda.load(path)
    except ModelError as exc:
        problem = exc.message
    else:
        problem = model_misfit(step, learner, checker.team_size)
    if problem is not None:
        checker.report(
            "TP120",
            f"the model `{step.model}` does not fit this `learn` step: {problem}",
            step.model_span or step.span,
            f"train one for it: teamplay train {checker.s.path} --against TEAM --out {path}",
        )


def state_features(step: LearnStep, team_size: int) -> list[Feature]:
    """The state vector's features, `each` entries expanded for this team size."""
    sizes = {"teammates": team_size - 1, "opponents": team_size, "others": 2 * team_size - 1}
    out = []
    for feature in step.state:
        low, high = feature.range or (0.0, 1.0)
        copies = 1 if feature.each is None else sizes[feature.each.name]
        out += [Feature(low, high, feature.tiles)] * copies
    return out


_STRUCTURE = ("approximator", "coding", "tilings", "table_size")  # what shapes a model


def model_misfit(step: LearnStep, learner: QLambda, team_size: int) -> str | None:
    """Why a learner does not fit a `learn` step (None if it does): its actions, its state
    (features and their tiles) and the settings that shape its table."""
    actions = len(step.actions)
    features = tuple(state_features(step, team_size))
    if learner.actions != actions or learner.features != features:
        return (
            f"it was trained for another state or action set ({learner.actions} actions and "
            f"{len(learner.features)} state values, where the step has {actions} and "
            f"{len(features)})"
        )
    given = {s.key: s.value for s in step.learner if s.key in _STRUCTURE}
    wanted = Settings(**given)  # type: ignore[arg-type]
    for key in _STRUCTURE:
        if getattr(learner.settings, key) != getattr(wanted, key):
            return (
                f"its `{key}` is {getattr(learner.settings, key)!r} where the step has "
                f"{getattr(wanted, key)!r}"
            )
    return None


def _settings(checker: Checks, step: LearnStep) -> dict[str, object]:
    """The settings that are valid, each checked against `Settings`."""
    defaults = Settings()
    known = set(Settings.__dataclass_fields__)
    values: dict[str, object] = {}
    for setting in step.learner:
        key, value = setting.key, setting.value
        if key not in known:
            checker.report(
                "TP002",
                f"unknown learner setting `{key}`",
                setting.span,
                did_you_mean(key, sorted(known)) or f"settings: {', '.join(sorted(known))}",
            )
            continue
        expected = type(getattr(defaults, key))
        if expected is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, expected) or isinstance(value, bool):
            checker.report(
                "TP113", f"learner setting `{key}` must be {_KINDS[expected]}", setting.span
            )
            continue
        try:
            Settings(**{key: value})
        except ValueError as exc:
            checker.report("TP113", f"learner setting {exc}", setting.span)
            continue
        values[key] = value
    return values


def _features(checker: Checks, step: LearnStep, cmac: bool) -> None:
    for feature in step.state:
        env = Env()
        if feature.each is not None:
            value = VALUES.get(feature.each.name)
            if value is None or value.type != ROBOTS:
                checker.report(
                    "TP105",
                    f"`each` takes a robot set, and `{feature.each.name}` is not one",
                    feature.each.span,
                    did_you_mean(
                        feature.each.name, [n for n, v in VALUES.items() if v.type == ROBOTS]
                    ),
                )
                continue
            env = Env(it=feature.each.name)
        t, _ = checker.expr(feature.formula.node, env)
        if t not in (NUMBER, BOOLEAN, ANY):
            checker.report(
                "TP105",
                f"state `{feature.name}` must be a number, but this is a {t}",
                feature.formula.node.span,
            )
        if cmac and feature.range is None:
            checker.report(
                "TP116",
                f"state `{feature.name}` needs a `range: [low, high]` for the tile coder",
                feature.span,
                "or use `approximator: tabular` in `learner`",
            )
