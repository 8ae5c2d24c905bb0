"""Behaviour tests for strategies: scenario files (`*.scenario.yaml`).

A scenario sets up a situation (teams, rules, faults, where the ball and robots start, the
seeds) and says what the team under test should do in it, as expectations over the true state
of the field (`eventually`, `always`, `never`, `at_end`, with a `rate` over the seeds).
`check_file` reads and checks a file like the linter does a strategy file; `run` plays a
scenario's seeds (in parallel, the same outcome whatever the worker count) and `report` says
what failed, where, when and with what values. docs/testing.md has the language.
"""

from __future__ import annotations

from .check import check_file, is_scenario_file
from .model import Expectation, Placement, Scenario
from .report import report, summary_line
from .runner import Outcome, run

__all__ = [
    "Expectation",
    "Outcome",
    "Placement",
    "Scenario",
    "check_file",
    "is_scenario_file",
    "report",
    "run",
    "summary_line",
]
