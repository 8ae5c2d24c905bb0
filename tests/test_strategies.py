"""Every shipped strategy file and example lints clean, compiles and plays (smoke, fixed seed)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from teamplay.dsl.pipeline import check_file, compile_file
from teamplay.dsl.schema import SCHEMA
from teamplay.dsl.teams import shipped_teams
from teamplay.engine.match import Match
from teamplay.engine.rules import Rules

ROOT = Path(__file__).resolve().parents[1]
TEAMS = sorted(shipped_teams())
ALL_FILES = sorted((ROOT / "strategies").rglob("*.yaml"))


@pytest.mark.parametrize("path", ALL_FILES, ids=lambda p: p.name)
def test_shipped_file_lints_clean(path):
    checked = check_file(path)
    assert checked.diagnostics == []


@pytest.mark.parametrize("path", ALL_FILES, ids=lambda p: p.name)
def test_shipped_file_matches_the_json_schema(path):
    jsonschema = pytest.importorskip("jsonschema")
    import yaml

    jsonschema.validate(yaml.safe_load(path.read_text()), SCHEMA)


@pytest.mark.parametrize("name", TEAMS)
def test_shipped_team_plays_a_few_hundred_steps(name):
    team = compile_file(shipped_teams()[name])
    opponent = compile_file(shipped_teams()["go-to-ball"])
    result = Match(team, opponent, rules=Rules(duration=15), seed=1).run()
    assert result.steps == 301


@pytest.mark.slow
@pytest.mark.parametrize("name", TEAMS)
def test_shipped_team_plays_a_full_match(name):
    team = compile_file(shipped_teams()[name])
    opponent = compile_file(shipped_teams()["schema-new-hetero"])
    result = Match(team, opponent, seed=1).run()
    assert result.steps == 12001


def test_no_team_name_in_engine_or_language():
    names = [json.dumps(check_file(p).strategy.team) for p in shipped_teams().values()]
    for folder in ("engine", "dsl"):
        for source in (ROOT / folder).rglob("*.py"):
            text = source.read_text()
            for name in names:
                assert name.strip('"') not in text, f"{name} named in {source}"


@pytest.mark.parametrize("script", sorted((ROOT / "examples").glob("*.py")), ids=lambda p: p.name)
def test_example_runs(script, tmp_path):
    done = subprocess.run(
        [sys.executable, str(script), "--quick", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr
