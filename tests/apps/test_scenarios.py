"""Scenario files: checked like strategy files, played over their seeds, reported."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from teamplay.apps.scenarios import check_file, report
from teamplay.apps.scenarios.runner import run_many
from teamplay.cli.main import main

GOLDEN = Path(__file__).with_name("scenario_golden")


@pytest.mark.parametrize("name", sorted(p.name for p in GOLDEN.glob("*.scenario.yaml")))
def test_scenario_diagnostics_render_as_recorded(name, capsys, request, monkeypatch):
    """Every diagnostic a scenario file can have, in files written to have them."""
    monkeypatch.chdir(GOLDEN)
    expected = GOLDEN / name.replace(".scenario.yaml", ".txt")
    assert main(["lint", name]) == 1
    out = capsys.readouterr().out
    if request.config.getoption("--update-golden"):
        expected.write_text(out, encoding="utf-8")
    assert out == expected.read_text(encoding="utf-8")
    assert "Traceback" not in out


def test_a_bad_scenario_file_is_exit_2_and_nothing_is_played(capsys):
    assert main(["test", str(GOLDEN / "setup.scenario.yaml")]) == 2
    out = capsys.readouterr().out
    assert "TP124" in out and "nothing was played" in out


FAILING = """scenarios:
  - name: a goalie that never moves
    team: idle
    rules: {duration: 3}
    setup:
      ball: [-1.0, 0.2]
    expect:
      - eventually: dist(robot(0) - ball) < 0.1
        within: 2
  - name: go-to-ball scores from the spot, often
    team: go-to-ball
    rules: {duration: 8, noise: 0.01}
    setup:
      ball: [0.9, 0.0]
      home: {1: [0.75, 0.0, 0]}
    seeds: 4
    rate: 1.0
    expect:
      - eventually: goals_for >= 1
        within: 3
"""


def test_a_scenario_that_cannot_hold_says_when_and_with_what_values(tmp_path):
    path = tmp_path / "t.scenario.yaml"
    path.write_text(FAILING)
    checked = check_file(path)
    assert checked.ok
    outcomes = run_many(checked.scenarios, workers=1, failures=tmp_path / "failures")
    goalie = report(outcomes[0])
    assert f"{path}:2: scenario 'a goalie that never moves'" in goalie
    assert f"{path}:8: expected eventually within 2 s: dist(robot(0) - ball) < 0.1" in goalie
    assert "it never held in 2 s; the closest it came was at" in goalie
    assert "dist(robot(0) - ball) = 0.2" in goalie  # the goalie stands 0.2 m away
    replay = next(line for line in goalie.splitlines() if "replay:" in line)
    assert (tmp_path / "failures").exists() and ".jsonl.gz" in replay and ".html" in replay


def test_a_rate_scenario_reports_the_rate_it_reached_with_its_seeds(tmp_path):
    path = tmp_path / "t.scenario.yaml"
    path.write_text(FAILING)
    checked = check_file(path)
    outcome = run_many(checked.scenarios[1:], workers=2)[0]
    passed = [s.seed for s in outcome.seeds if s.passed]
    text = report(outcome)
    if outcome.passed:
        assert passed == [1, 2, 3, 4] and text == ""
    else:
        assert f"passed in {outcome.rate:.0%} of 4 seeds (needs 100%; passed: " in text
        assert ", ".join(map(str, passed)) in text or "passed: none" in text


def test_the_outcome_is_the_same_whatever_the_worker_count(tmp_path, capsys):
    scenarios = Path(__file__).parents[1] / "scenarios"
    out = []
    for workers in ("1", "2"):
        argv = ["test", str(scenarios), "--workers", workers, "--format", "json"]
        argv += ["--failures", str(tmp_path)]
        assert main(argv) == 0
        out.append(json.loads(capsys.readouterr().out))
    assert out[0] == out[1]
    assert all(s["passed"] for s in out[0]) and len(out[0]) >= 10


def test_python_tests_read_what_happened_through_teamplay_testing():
    from teamplay.testing import play

    run = play("riy", setup={"ball": (-0.3, 0.45), "home": {2: (-0.4, 0.45, 0)}}, duration=2)
    assert run.roles(2)[-1] == "attacker"
    assert run.first(lambda s: abs(s.robot(2) - s.ball) < 0.12) is not None
    east = play("riy", side="east", setup={"ball": (-0.3, 0.45), "home": {2: (-0.4, 0.45, 0)}})
    assert east.at(0.05).robot(2) == pytest.approx(complex(-0.4, 0.45), abs=0.02)


def test_pytest_collects_scenario_files_in_a_project_of_its_own(tmp_path):
    """The plugin is registered by entry point: a project with one scenario file and no
    conftest runs it with plain `pytest`; broken, it fails with the scenario's message."""
    project = tmp_path / "project"
    project.mkdir()
    team = project / "mine.yaml"
    team.write_text(
        "team: Mine\nroles:\n  chase: {move: toward(ball)}\nassign:\n  - chase: {rest: true}\n"
    )
    scenario = project / "mine.scenario.yaml"
    scenario.write_text(
        "scenarios:\n  - name: my robots reach the ball\n    team: mine.yaml\n"
        "    rules: {duration: 4}\n    setup:\n      ball: [-0.3, 0.2]\n    expect:\n"
        "      - eventually: dist(robot(1) - ball) < 0.12\n        within: 3\n"
    )

    def pytest_in(folder):
        return subprocess.run(
            [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(folder)],
            cwd=folder,
            capture_output=True,
            text=True,
        )

    ran = pytest_in(project)
    assert ran.returncode == 0, ran.stdout + ran.stderr
    assert "1 passed" in ran.stdout
    team.write_text(team.read_text().replace("toward(ball)", "toward(own_goal)"))
    ran = pytest_in(project)
    assert ran.returncode == 1
    assert "mine.scenario.yaml:2: scenario 'my robots reach the ball'" in ran.stdout
    assert "expected eventually within 3 s: dist(robot(1) - ball) < 0.12" in ran.stdout
    assert "replay:" in ran.stdout and "teamplay-failures" in ran.stdout


@pytest.mark.slow
def test_a_fresh_install_collects_scenarios_with_plain_pytest(tmp_path):
    """The package built and installed into a new environment outside the repo: pytest there
    collects a scenario file with no conftest and no plugin option."""
    root = Path(__file__).parents[2]
    wheels = tmp_path / "wheels"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(wheels), str(root)],
        check=True,
    )
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    wheel = next(wheels.glob("teamplay-*.whl"))
    subprocess.run([str(python), "-m", "pip", "install", "-q", str(wheel), "pytest"], check=True)
    project = tmp_path / "project"
    project.mkdir()
    (project / "chase.scenario.yaml").write_text(
        "scenarios:\n  - name: go-to-ball reaches the ball\n    team: go-to-ball\n"
        "    rules: {duration: 4}\n    setup:\n      ball: [-0.3, 0.2]\n    expect:\n"
        "      - eventually: dist(robot(1) - ball) < 0.12\n        within: 3\n"
    )
    ran = subprocess.run(
        [str(python), "-m", "pytest", "-q"], cwd=project, capture_output=True, text=True
    )
    assert ran.returncode == 0 and "1 passed" in ran.stdout, ran.stdout + ran.stderr


def test_the_shipped_scenarios_match_the_json_schema(capsys):
    import jsonschema
    import yaml

    assert main(["schema", "--scenario"]) == 0
    schema = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator.check_schema(schema)
    for path in (Path(__file__).parents[1] / "scenarios").glob("*.scenario.yaml"):
        jsonschema.validate(yaml.safe_load(path.read_text()), schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"scenarios": [{"name": "x", "expect": [{"eventualy": "1"}]}]}, schema)
