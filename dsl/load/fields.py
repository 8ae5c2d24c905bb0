"""The fields of a strategy file, each with what it means: the loader, the JSON Schema and the
docs read these tables, so a field is added in one place."""

from __future__ import annotations

from teamplay.util.numbers import Range

TOP_LEVEL = {
    "team": "the team's name (required)",
    "description": "one paragraph on what the team does",
    "extends": "a strategy file (or list of them) whose sections this file builds on",
    "params": "named constants, each a number or {value, range, unit, doc}",
    "let": "named per-robot formulas, computed every step",
    "broadcast": "lets sent to teammates every step",
    "memory": "seconds a teammate's broadcast is trusted after it stops arriving",
    "behaviours": "named behaviours that roles can `use`",
    "roles": "the roles; each is a behaviour",
    "assign": "the ordered steps that give each robot a role (extending: a mapping of the "
    "inherited steps to replace, by role, or to `remove`)",
    "remove": "names this file takes away from what it extends: roles (and their assign "
    "steps), behaviours, lets, let-functions, params",
}
BEHAVIOUR_KEYS = {
    "doc": "what the behaviour does",
    "move": "a vector: heading along it, speed its length (at most 1)",
    "heading": "an absolute heading in radians (instead of `move`)",
    "speed": "a speed fraction 0..1 (default: |move|, or 1 with `heading`)",
    "kick": "a condition: kick when it holds and the ball is in the kick spot",
    "use": "the name of another behaviour to run",
    "select": "a list of cases {when, ...}; the first whose `when` holds runs",
    "table": "{state: formula, actions: [behaviour, ...]}: the action at index state",
}
PARAM_KEYS = {"value", "range", "unit", "doc"}
LEARN_KEYS = {
    "actions": "the roles the learner chooses between (its actions)",
    "state": "the state vector: named formulas, each a number, in order",
    "reward": "{goal_for, goal_against, shaping}: what a decision earns",
    "every": "seconds between decisions (default 0.5); a goal or a return ends one early",
    "learner": "Q(λ) settings: alpha, gamma, lam, epsilon, traces, approximator, coding, "
    "tilings, table_size",
    "model": "the trained model file (.npz) that playing loads, relative to this file",
}
FEATURE_KEYS = {
    "value": "a formula, a number",
    "each": "a robot set: one value per robot, with `it` the robot (player order)",
    "range": "[low, high]: what the tile coder spans (values outside are clamped)",
    "tiles": "how many tiles span the range (default 8)",
}
REWARD_KEYS = {
    "goal_for": "reward when we score (default 1)",
    "goal_against": "reward when they score (default -1)",
    "shaping": "a formula added to the reward at every decision (default none)",
}
# the JSON Schema of a formula and of a name (dsl/schema.py, the assign-step kinds' fields)
FORMULA_SCHEMA: dict[str, object] = {
    "type": ["string", "number", "boolean"],
    "description": "a formula",
}
NAME_SCHEMA: dict[str, object] = {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_]*$"}
UNITS = ("m", "s", "rad", "m/s", "rad/s")
# the numbers the numeric fields take (docs/language.md): a day is the longest match there is
MEMORY = Range(0.0, 86_400.0, "s")
EVERY = Range(0.0, 86_400.0, "s", low_open=True)
GOAL_REWARD = Range(-1e6, 1e6)
