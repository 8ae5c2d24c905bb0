"""A scenario's formula means what the same formula means in a strategy: the same operators at
their edges (`inf % 2` is nan, x/0 is ±inf by the divisor's sign, `^`), the same built-ins."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from teamplay import compile_file
from teamplay.apps.scenarios import check_file
from teamplay.apps.scenarios.formulas import Evaluator, FieldState, ScenarioChecker
from teamplay.apps.scenarios.runner import run_many
from teamplay.dsl.compiled import let_function
from teamplay.dsl.parser import Origin, parse_formula
from teamplay.dsl.strategy import Formula
from teamplay.engine.protocol import Percept
from teamplay.engine.rules import Rules

# formulas of numbers alone, each at an edge of an operator or a built-in
EDGES = [
    "(1/0) % 2",
    "(0 - 1/0) % 2",
    "2 % 0",
    "7 % (0 - 3)",
    "1 / 0",
    "(0 - 1) / 0",
    "0 / 0",
    "1 / (0 * -1)",
    "(0 - 8) ^ (0 / 0)",
    "(0 - 2) ^ 0.5",
    "10 ^ 400",
    "0 ^ (0 - 1)",
    "(1/0) ^ 2",
    "sqrt(0 - 1)",
    "wrap(1/0)",
    "dist(vec(1e300 * 1.7e8, 1))",
]


def _bits(value: float) -> tuple[str, float]:
    """A value compared as its bits: nan equals nan, -0.0 differs from 0.0."""
    return ("nan", 0.0) if value != value else (repr(value), math.copysign(1.0, value))


def _strategy_value(tmp_path: Path, formula: str) -> float:
    path = tmp_path / "t.yaml"
    path.write_text(
        f"team: T\nlet:\n  x: {formula}\nroles:\n  r:\n    move: toward(ball)\n    speed: x\n"
        "assign:\n  - r: {rest: true}\n"
    )
    values = let_function(compile_file(path))
    rules = Rules()
    percept = Percept(
        0, 0.0, "west", 0, (0.0, 0.0), 0.0, (0.5, 0.0), (-1.37, 0.0), (1.37, 0.0),
        [(0.3, 0.1)] * 4, (1, 2, 3, 4), [(0.6, 0.2)] * 5, False, 0, 0, 0, rules,
    )  # fmt: skip
    return float(values(percept)["x"])


STATE = FieldState(
    time=1.5,
    ball=0.5 + 0.25j,
    ball_velocity=0.1j,
    robots=[0j, 1 + 1j],
    opponents=[2j, -1 + 0j],
    headings=[0.1, 0.2],
    speeds=[0.0, 0.3],
    roles=[0, 1],
    stopped=[False, True],
    counts={"kicks": 2.0},
)


def _scenario_value(formula: str) -> object:
    roles = ("goalie", "attacker")
    node = parse_formula(formula, Origin("t.scenario.yaml", 1, 1))
    checker = ScenarioChecker("t.scenario.yaml", roles)
    checker.formula(Formula(formula, node, node.span), None)
    assert checker.out == []
    return Evaluator(roles, {}).value(node, STATE)


@pytest.mark.parametrize("formula", EDGES)
def test_a_scenario_formula_has_the_value_a_strategy_gives_it(tmp_path, formula):
    scenario = _scenario_value(formula)
    assert isinstance(scenario, float)
    assert _bits(scenario) == _bits(_strategy_value(tmp_path, formula))


def test_the_operators_edges_as_the_language_defines_them():
    assert math.isnan(_scenario_value("(1/0) % 2"))  # % of an infinite number: nan
    assert _scenario_value("1 / (0 * -1)") == -math.inf  # x / -0: the divisor's sign
    assert math.isnan(_scenario_value("(0 - 8) ^ (0 / 0)"))
    assert math.isnan(_scenario_value("(0 - 2) ^ 0.5"))  # no complex power: nan
    nowhere = _scenario_value("ball / 0")  # a vector over zero: nowhere, not an error
    assert isinstance(nowhere, complex) and math.isnan(nowhere.real)
    assert math.isnan(_scenario_value("heading(7) % 2"))  # no robot 7: nan


EDGE_SCENARIO = """scenarios:
  - name: a scenario's formulas at the operators' edges
    team: idle
    rules: {duration: 0.5}
    seeds: 1
    expect:
      - always: not ((1/0) % 2 == (1/0) % 2)
      - always: 1 / (0 * -1) < 0
      - always: dist(ball / 0) != dist(ball / 0)
      - at_end: (0 - 8) ^ (0 / 0) != 1
"""


def test_a_scenario_plays_formulas_at_the_edges(tmp_path):
    path = tmp_path / "t.scenario.yaml"
    path.write_text(EDGE_SCENARIO)
    checked = check_file(path)
    assert checked.ok
    outcome = run_many(checked.scenarios, workers=1)[0]
    assert outcome.passed
