"""Golden tests: for each lint rule, a small bad file and its exact rendered diagnostics.

`pytest --update-golden` rewrites the .yaml fixtures from the rule table and the .txt outputs
from the current linter; review the diff before committing.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from teamplay.cli.main import main
from teamplay.dsl.diagnostics import RULES

GOLDEN = Path(__file__).parent / "golden"
# files the examples read beside themselves: a base to extend, a model of another team
COMPANIONS = {"base.yaml", "other-team.npz", "chaser.yaml"}


@pytest.mark.parametrize("code", sorted(RULES))
def test_rule_example_renders_exactly_as_recorded(code, capsys, request, monkeypatch):
    scenario = RULES[code].example.startswith("scenarios:")
    source = GOLDEN / f"{code}{'.scenario' if scenario else ''}.yaml"
    expected = GOLDEN / f"{code}.txt"
    if request.config.getoption("--update-golden"):
        source.write_text(RULES[code].example, encoding="utf-8")
    assert source.read_text(encoding="utf-8") == RULES[code].example, (
        f"{source.name} differs from the example in the rule table; run --update-golden"
    )
    monkeypatch.chdir(GOLDEN)
    exit_code = main(["lint", source.name])
    out = capsys.readouterr().out
    if request.config.getoption("--update-golden"):
        expected.write_text(out, encoding="utf-8")
    assert out == expected.read_text(encoding="utf-8")
    assert f": {code}" in out, f"the example for {code} does not trigger {code}"
    expected_exit = 0 if RULES[code].severity == "warning" else 1
    if code == "TP001":
        expected_exit = 2  # unreadable input
    assert exit_code == expected_exit


def test_every_golden_file_belongs_to_a_rule():
    names = {p.name.split(".")[0] for p in GOLDEN.iterdir() if p.name not in COMPANIONS}
    assert names == set(RULES), "stale golden files: " + ", ".join(sorted(names - set(RULES)))
