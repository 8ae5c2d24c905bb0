"""Every shipped strategy file and example lints clean, compiles and plays (smoke, fixed seed)."""

from __future__ import annotations

import math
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
    import jsonschema
    import yaml

    jsonschema.validate(yaml.safe_load(path.read_text()), SCHEMA)


class _Reach:
    """How far each west robot got from its kick-off spot, and how near the ball."""

    def __init__(self):
        self.spots = None
        self.moved = [0.0] * 5
        self.nearest = [math.inf] * 5

    def frame(self, world, step, time, score, events, notes):
        if self.spots is None:
            self.spots = [(world.x[i], world.y[i]) for i in range(5)]
        for i, (x0, y0) in enumerate(self.spots):
            x, y = world.x[i], world.y[i]
            self.moved[i] = max(self.moved[i], math.hypot(x - x0, y - y0))
            self.nearest[i] = min(self.nearest[i], math.hypot(x - world.ball_x, y - world.ball_y))

    def start(self, header, world):
        pass

    def finish(self, result):
        pass


@pytest.mark.parametrize("name", TEAMS)
def test_shipped_team_plays_a_few_hundred_steps(name):
    """15 s against GoToBall: the team's robots get going and one of them reaches the ball."""
    team = compile_file(shipped_teams()[name])
    opponent = compile_file(shipped_teams()["go-to-ball"])
    reach = _Reach()
    result = Match(team, opponent, rules=Rules(duration=15), seed=1, recorder=reach).run()
    assert result.steps == 301
    assert sum(moved > 0.1 for moved in reach.moved) >= 3, reach.moved
    assert min(reach.nearest) < 0.1, reach.nearest  # touching distance is 0.08


@pytest.mark.slow
@pytest.mark.parametrize("name", TEAMS)
def test_shipped_team_plays_a_full_match(name):
    team = compile_file(shipped_teams()[name])
    opponent = compile_file(shipped_teams()["schema-new-hetero"])
    result = Match(team, opponent, seed=1).run()
    assert result.steps == 12001


# examples that need an optional extra: run by `make test-slow`, which installs it
NEEDS_EXTRA = {"env_ppo.py": "rl"}
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))


def _run_example(script: Path, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(script), "--quick", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
    )


@pytest.mark.parametrize(
    "script", [p for p in EXAMPLES if p.name not in NEEDS_EXTRA], ids=lambda p: p.name
)
def test_example_runs(script, tmp_path):
    done = _run_example(script, tmp_path)
    assert done.returncode == 0, done.stderr


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(NEEDS_EXTRA))
def test_example_with_its_extra_runs(name, tmp_path):
    """PPO through the environment (the `rl` extra): it trains, then says how it did against
    random role choices."""
    done = _run_example(ROOT / "examples" / name, tmp_path)
    assert done.returncode == 0, done.stderr
    assert "PPO v riy over 1 matches" in done.stdout
    assert "random v riy over 1 matches" in done.stdout
