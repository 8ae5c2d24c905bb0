"""Rules and match files."""

from __future__ import annotations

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
        ("duration: -5\n", "rule `duration`: must be greater than 0", 1, 11),
        ("noise: fast\n", "rule `noise` takes a number", 1, 8),
        ("message_loss: 1.5\n", "is a probability", 1, 15),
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
