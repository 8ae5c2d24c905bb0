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


# ---------------------------------------------------------------- scenario files as attacks

NEVER = """\
    team: idle
    rules: {{duration: 1}}
    expect:
      - at_end: goals_for >= 5
"""


def _failing(name: str) -> str:
    return f"  - name: {json.dumps(name)}\n" + NEVER.format()


def test_each_failing_scenario_gets_its_own_replay_whatever_its_name(tmp_path, capsys):
    """Names equal in their first 60 characters, names differing only in punctuation, and the
    same file name in two folders: each failing run its own replay and viewer page."""
    long = "x" * 60
    names = [f"{long} one", f"{long} two", "goal, then?", "goal; then!"]
    for folder in ("a", "b"):
        (tmp_path / folder).mkdir()
        text = "scenarios:\n" + "".join(_failing(n) for n in names)
        (tmp_path / folder / "same.scenario.yaml").write_text(text)
    failures = tmp_path / "failures"
    argv = ["test", str(tmp_path / "a"), str(tmp_path / "b"), "--workers", "1"]
    assert main([*argv, "--failures", str(failures), "--format", "json"]) == 1
    played = json.loads(capsys.readouterr().out)
    replays = [seed["replay"] for outcome in played for seed in outcome["seeds"]]
    assert len(replays) == 8 and len(set(replays)) == 8
    assert len(list(failures.glob("*.jsonl.gz"))) == 8 and len(list(failures.glob("*.html"))) == 8


@pytest.mark.parametrize("team", ["/etc/passwd", "../outside.yaml", "../../../../etc/hostname"])
def test_a_scenario_team_outside_its_folder_is_refused_unopened(tmp_path, capsys, team):
    """A scenario's `team:` is confined as `extends` is: a file in the scenario's folder tree
    or a shipped name; outside, the same error whether the file exists or not."""
    inside = tmp_path / "project"
    inside.mkdir()
    (tmp_path / "outside.yaml").write_text("team: Outside\n")
    path = inside / "t.scenario.yaml"
    path.write_text(
        f"scenarios:\n  - name: n\n    team: {team}\n    expect:\n      - at_end: goals_for >= 0\n"
    )
    assert main(["lint", str(path)]) == 1
    out = capsys.readouterr().out
    assert "TP124" in out and "outside this scenario's folder" in out
    assert out.count(" error") == 1 and "no such" not in out and "TP001" not in out


def test_a_scenario_team_in_a_subfolder_and_a_shipped_name_are_taken(tmp_path):
    (tmp_path / "teams").mkdir()
    source = (Path(__file__).parents[2] / "strategies" / "go-to-ball.yaml").read_text()
    (tmp_path / "teams" / "mine.yaml").write_text(source)
    path = tmp_path / "t.scenario.yaml"
    path.write_text(
        "scenarios:\n  - name: n\n    team: teams/mine.yaml\n    opponent: basic-team\n"
        "    expect:\n      - at_end: goals_for >= 0\n"
    )
    assert check_file(path).ok


def test_tp124_lists_the_errors_of_the_team_it_names(tmp_path, capsys):
    (tmp_path / "broken.yaml").write_text(
        "team: Broken\nroles:\n  chase: {move: toward(bal)}\nassign:\n  - chase: {rest: true}\n"
    )
    path = tmp_path / "t.scenario.yaml"
    path.write_text(
        "scenarios:\n"
        + "".join(
            f"  - name: n{i}\n    team: broken.yaml\n    expect:\n      - at_end: goals_for >= 0\n"
            for i in range(2)
        )
    )
    assert main(["test", str(path)]) == 2
    out = capsys.readouterr().out
    first = out.index("broken.yaml has 1 error (listed below)")
    error = out.index("broken.yaml:3:")
    assert first < error and "toward(bal)" in out  # the error, quoted, after the TP124
    assert "broken.yaml has 1 error (listed above)" in out  # the second scenario
    assert out.count("broken.yaml:3:") == 1


def _pytest(folder: Path, *options: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", *options],
        cwd=folder,
        capture_output=True,
        text=True,
    )


def test_the_pytest_plugin_checks_its_failures_folder_before_playing(tmp_path):
    (tmp_path / "t.scenario.yaml").write_text("scenarios:\n" + _failing("never"))
    (tmp_path / "taken").write_text("a file")
    ran = _pytest(tmp_path, "-q", "--teamplay-failures", "taken")
    assert ran.returncode == 4, ran.stdout + ran.stderr
    assert "Traceback" not in ran.stdout + ran.stderr
    assert "--teamplay-failures: taken: cannot write the replays of failing runs" in ran.stderr
    assert "it is a file, not a folder" in ran.stderr and "failed" not in ran.stdout


def test_a_scenario_named_with_a_double_colon_is_selected_by_its_node_id(tmp_path):
    (tmp_path / "t.scenario.yaml").write_text(
        "scenarios:\n  - name: a::b\n    team: idle\n    rules: {duration: 1}\n"
        "    expect:\n      - at_end: goals_for == 0\n"
        "  - name: other\n    team: idle\n    rules: {duration: 1}\n"
        "    expect:\n      - at_end: goals_for == 0\n"
    )
    listed = _pytest(tmp_path, "--collect-only", "-q")
    node = next(line for line in listed.stdout.splitlines() if "a:" in line)
    ran = _pytest(tmp_path, "-q", node)
    assert ran.returncode == 0 and "1 passed" in ran.stdout, ran.stdout + ran.stderr


@pytest.mark.parametrize(
    "options, message",
    [
        ({"setup": "x"}, "setup: a mapping with ball, home and away, not 'x'"),
        ({"setup": {"home": {99: (0.1, 0.0)}}}, "setup['home']: player 99 does not exist"),
        ({"setup": {"away": {-1: (0.1, 0.0)}}}, "setup['away']: player -1 does not exist"),
        ({"setup": {"home": {"1": (0.1, 0.0)}}}, "setup['home']: player '1' is not a player"),
        ({"setup": {"ball": (0.1,)}}, "setup['ball']: (x, y) or"),
        ({"setup": {"ball": (float("nan"), 0.0)}}, "setup['ball']: (x, y) or"),
        ({"setup": {"home": {1: "ab"}}}, "setup['home'][1]: (x, y), (x, y, heading) or"),
        ({"setup": {"balls": (0.1, 0.0)}}, "setup: a mapping with ball, home and away"),
        ({"seed": -1}, "seed: a whole number from 0 to"),
        ({"seed": 2**64}, "seed: a whole number from 0 to"),
        ({"side": "north"}, "side: west or east"),
        ({"duration": -1}, "rules: rule `duration`: must be"),
        ({"rules": {"duration": 1}}, "rules: a teamplay Rules"),
    ],
)
def test_teamplay_testing_play_says_which_option_is_bad(options, message):
    from teamplay.testing import play
    from teamplay.util.errors import OptionError

    with pytest.raises(OptionError) as caught:
        play("go-to-ball", **{"duration": 1.0} | options)
    assert message in str(caught.value)


def test_teamplay_testing_play_refuses_a_fault_for_a_robot_the_team_does_not_have():
    from teamplay.engine.rules import Fault
    from teamplay.testing import play
    from teamplay.util.errors import OptionError

    with pytest.raises(OptionError, match="faults: a fault names player 99; players are 0 to 4"):
        play("go-to-ball", duration=1.0, faults=[Fault("home", 99, 0.5)])


def test_scenario_seeds_past_the_seed_range_are_refused(tmp_path, capsys):
    path = tmp_path / "t.scenario.yaml"
    path.write_text(
        "scenarios:\n  - name: n\n    team: idle\n    seeds: [1, 99999999999999999999999]\n"
        "    expect:\n      - at_end: goals_for >= 0\n"
    )
    assert main(["test", str(path), "--failures", str(tmp_path / "f")]) == 2
    out = capsys.readouterr().out
    assert "TP113 `seeds` takes" in out and "each a whole number from 0 to 9007199254740991" in out
