"""Rules and match files."""

from __future__ import annotations

import math

import pytest

from teamplay.engine.rules import Fault, Rules, load_match_file
from teamplay.util.errors import MatchFileError, SourceError


def test_defaults_are_soccerbots():
    r = Rules()
    assert (r.field_length, r.field_width, r.goal_width) == (2.74, 1.525, 0.5)
    assert (r.robot_radius, r.ball_radius, r.robot_speed, r.kick_speed) == (0.06, 0.02, 0.3, 0.5)
    assert r.steps == 12001 and r.team_size == 5
    assert r.formation("west", True)[0] == (-1.2, 0.0)
    assert r.formation("east", False)[3] == (0.5, -0.25)


def test_match_file_overrides_rules_and_adds_faults(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text("duration: 30\nnoise: 0.02\nfaults:\n  - {team: away, player: 1, at: 2.5}\n")
    setup = load_match_file(path)
    assert setup.rules.duration == 30.0 and setup.rules.noise == 0.02
    assert setup.rules.steps == 601
    assert setup.faults == (Fault("away", 1, 2.5, "stop"),)


@pytest.mark.parametrize(
    "text, message, line, column",
    [
        ("duration: 10\nduraton: 5\n", "unknown rule `duraton`; did you mean `duration`?", 2, 1),
        (
            "duration: -5\n",
            "rule `duration`: must be a number greater than 0 and at most 86400 s",
            1,
            11,
        ),
        ("noise: fast\n", "rule `noise` takes a number", 1, 8),
        ("message_loss: 1.5\n", "is a probability", 1, 15),
        ("free_ball_spot: middle\n", "must be `quarter` or `centre`, got 'middle'", 1, 17),
        ("faults:\n  - {team: home, player: 9, at: 1}\n", "players are 0 to 4", 2, 26),
        ("faults:\n  - {team: us, player: 1}\n", "`home` or `away`", 2, 12),
        ("step: 0.05\nstep: 0.1\n", "duplicate key 'step'", 2, 1),
        ("- 1\n- 2\n", "must be a mapping", 0, 0),
        ("duration: [1\n", "YAML syntax: a [...] is not closed", 1, 11),
    ],
)
def test_bad_match_files_name_the_place(tmp_path, text, message, line, column):
    path = tmp_path / "m.yaml"
    path.write_text(text)
    with pytest.raises((MatchFileError, SourceError)) as caught:
        load_match_file(path)
    assert message in caught.value.message
    place = caught.value.place
    assert place.path == str(path)
    assert (place.line, place.column) == (line, column)


def test_missing_match_file():
    with pytest.raises(SourceError, match="no such file"):
        load_match_file("/nonexistent/m.yaml")


def test_a_match_file_reports_every_problem_it_has(tmp_path, capsys):
    from teamplay.cli.main import main

    path = tmp_path / "m.yaml"
    path.write_text(
        "kikc_speed: 1\nnoise: -1\nfaults:\n  - {team: home, player: 9}\n"
        "  - {team: nobody, player: 1}\nstep: 2\n"
    )
    assert main(["match", "riy", "riy", "--rules", str(path)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert [line.split(": ")[2] for line in lines] == [
        f"{path}:1:1",
        f"{path}:2:8",
        f"{path}:4:26",
        f"{path}:5:12",
        f"{path}:6:7",
    ]
    assert "did you mean `kick_speed`?" in lines[0] and "at most 1 s" in lines[4]


@pytest.mark.parametrize(
    "text, message, column",
    [
        ("step: 1e-9\n", "rule `step`: must be a number from 0.001 to 1 s, got 1e-09", 7),
        ("duration: 1e308\n", "number 1e308 is out of range", 11),
        ("duration: 1e300\n", "greater than 0 and at most 86400 s, got 1e+300", 11),
        ("duration: 1e9\n", "greater than 0 and at most 86400 s, got 1e+09", 11),
        ("noise: .nan\n", "rule `noise`: must be a number from 0 to 10 m, got .nan", 8),
        ("robot_speed: .inf\n", "from 0.001 to 100 m/s, got .inf", 14),
        ("ball_radius: 2.225073858507203e-309\n", "from 0.001 to 1 m, got 2.22507e-309", 14),
        ("field_length: " + "9" * 400 + "\n", "numbers are between -1e300 and 1e300", 15),
        ("field_length: " + "9" * 5000 + "\n", "numbers are between -1e300 and 1e300", 15),
        ("faults:\n  - {team: home, player: 1, at: .nan}\n", "fault `at` must be a number", 33),
        ("faults:\n  - {team: home, player: 1, at: -1}\n", "from 0 to 86400 s, got -1", 33),
        ("step: 0.001\nduration: 86400\n", "is 86400000 steps; a match has at most 1,728,000", 11),
    ],
)
def test_every_rule_takes_numbers_in_its_range(tmp_path, text, message, column):
    path = tmp_path / "m.yaml"
    path.write_text(text)
    with pytest.raises((MatchFileError, SourceError)) as caught:
        load_match_file(path)
    assert message in caught.value.message
    assert caught.value.place.column == column


def test_a_scientist_writes_exponents_in_a_match_file(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text("noise: 1e-3\nkick_noise: 5E-2\nduration: 1.2e2\n")
    rules = load_match_file(path).rules
    assert (rules.noise, rules.kick_noise, rules.duration) == (0.001, 0.05, 120.0)


def test_every_number_a_rule_holds_has_a_range():
    import dataclasses

    from teamplay.engine.rules import RANGES

    floats = {
        f.name for f in dataclasses.fields(Rules) if isinstance(getattr(Rules(), f.name), float)
    }
    assert floats == set(RANGES)
    assert all(allowed.contains(getattr(Rules(), name)) for name, allowed in RANGES.items())


def test_a_match_refuses_rules_out_of_range_given_in_python():
    from teamplay.engine.match import Match
    from teamplay.engine.rules import Fault
    from tests.pyteams import still

    with pytest.raises(MatchFileError, match="rule `duration`"):
        Match(still(), still(), rules=Rules(duration=1e308))
    with pytest.raises(MatchFileError, match="fault `at`"):
        Match(still(), still(), faults=[Fault("home", 1, math.nan)])
