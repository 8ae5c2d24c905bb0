"""Tournaments: every pairing, identical whatever the worker count, standings 3-1-0."""

from __future__ import annotations

import csv
import json

from teamplay.apps import tournament as t
from teamplay.apps.results import standings
from teamplay.cli.main import main
from teamplay.dsl.teams import shipped_teams
from teamplay.engine.rules import Rules

TEAMS = [str(shipped_teams()[n]) for n in ("go-to-ball", "schema-demo", "riy")]
RULES = Rules(duration=20)


def test_fixtures_cover_every_pairing_and_seed():
    one_side = t.fixtures(TEAMS, 2, both_sides=False, rules=RULES)
    assert len(one_side) == 3 * 2
    both = t.fixtures(TEAMS, 2, both_sides=True, rules=RULES)
    assert len(both) == 6 * 2
    assert {(f.home, f.away) for f in both} == {(a, b) for a in TEAMS for b in TEAMS if a != b}
    assert [f.index for f in both] == list(range(12))


def test_results_are_identical_with_one_or_two_workers():
    fixtures = t.fixtures(TEAMS, 2, both_sides=True, rules=RULES)
    serial = t.run(fixtures, t.LocalPool(1))
    parallel = t.run(fixtures, t.LocalPool(2))
    assert [r.result for r in serial] == [r.result for r in parallel]
    assert [r.fixture.index for r in parallel] == list(range(len(fixtures)))


def test_standings_count_points_three_one_nothing():
    def played(home, away, hg, ag):
        fixture = t.Fixture(0, home, away, 1)
        return t.FixtureResult(fixture, home, away, hg, ag, 1, {})

    table = standings([played("A", "B", 2, 0), played("B", "C", 1, 1), played("C", "A", 0, 3)])
    rows = {
        s.team: (s.played, s.won, s.drawn, s.lost, s.goals_for, s.goals_against, s.points)
        for s in table
    }
    assert rows == {
        "A": (2, 2, 0, 0, 5, 0, 6),
        "B": (2, 0, 1, 1, 1, 3, 1),
        "C": (2, 0, 1, 1, 1, 4, 1),
    }
    assert [s.team for s in table] == ["A", "B", "C"]  # B beats C on goal difference


def test_tournament_command_prints_tables_and_writes_files(tmp_path, capsys):
    out = tmp_path / "results"
    code = main(
        [
            "tournament",
            "go-to-ball",
            "schema-demo",
            "--seeds",
            "2",
            "--duration",
            "10",
            "--workers",
            "2",
            "--out",
            str(out),
            "--quiet",
        ]
    )
    text = capsys.readouterr().out
    assert code == 0
    assert "Pts" in text and "GoToBall" in text and "SchemaDemo" in text
    assert "2 matches in" in text
    with open(out / "matches.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert [(r["home"], r["away"], r["seed"]) for r in rows] == [
        ("GoToBall", "SchemaDemo", "1"),
        ("GoToBall", "SchemaDemo", "2"),
    ]
    standings = json.loads((out / "standings.json").read_text())
    assert sum(s["played"] for s in standings) == 4
    assert len(list((out / "matches").glob("*.json"))) == 2


def test_tournament_json(capsys):
    assert (
        main(
            [
                "tournament",
                "go-to-ball",
                "schema-demo",
                "--seeds",
                "1",
                "--duration",
                "5",
                "--both-sides",
                "--json",
                "--workers",
                "1",
            ]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    assert len(data["matches"]) == 2
    assert {s["team"] for s in data["standings"]} == {"GoToBall", "SchemaDemo"}


def test_tournament_needs_two_teams(capsys):
    assert main(["tournament", "go-to-ball", "go-to-ball"]) == 2
    assert "at least two different teams" in capsys.readouterr().err


def test_ctrl_c_stops_a_tournament_and_its_workers_without_a_traceback():
    import os
    import signal
    import subprocess
    import time

    from tests.processes import TEAMPLAY, settle

    command = [
        *TEAMPLAY,
        "tournament",
        "aik-homog",
        "schema-new-hetero",
        "--seeds",
        "8",
        "--workers",
        "2",
        "--quiet",
    ]
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True
    )
    time.sleep(2.0)  # the workers are playing their first matches
    os.killpg(process.pid, signal.SIGINT)  # what a terminal's Ctrl-C sends: the whole group
    try:
        out, err = process.communicate(timeout=30)
        left = settle(process.pid)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == 130
    assert "interrupted" in err.decode()
    assert "Traceback" not in err.decode()
    assert left == [], f"processes still running: {left}"
    assert b"matches in" not in out  # cut short: no standings of matches never played


def test_tournament_rules_apply_the_match_files_faults_as_match_rules_does(tmp_path, capsys):
    rules = tmp_path / "faults.yaml"
    rules.write_text(
        "duration: 10\nfaults:\n"
        + "".join(f"  - {{team: home, player: {n}, at: 0}}\n" for n in range(1, 5))
    )
    assert (
        main(["match", "market", "basic-team", "--seed", "1", "--json", "--rules", str(rules)]) == 0
    )
    played = json.loads(capsys.readouterr().out)
    assert [e["player"] for e in played["events"] if e["kind"] == "fault"] == [1, 2, 3, 4]
    argv = ["tournament", "market", "basic-team", "--seeds", "1", "--workers", "1", "--json"]
    assert main([*argv, "--rules", str(rules)]) == 0
    (match,) = json.loads(capsys.readouterr().out)["matches"]
    assert match == played


def test_a_resumed_tournament_plays_again_a_match_whose_base_file_changed(tmp_path, capsys):
    """A team's result depends on every file it extends: editing only the base makes
    `--resume` play that team's matches again instead of keeping the old results."""
    base = tmp_path / "base.yaml"
    base.write_text((shipped_teams()["go-to-ball"]).read_text())
    (tmp_path / "mine.yaml").write_text("team: Mine\nextends: base.yaml\n")
    out = tmp_path / "out"
    argv = ["tournament", str(tmp_path / "mine.yaml"), "go-to-ball", "--seeds", "1"]
    argv += ["--duration", "5", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    capsys.readouterr()
    assert main([*argv, "--resume"]) == 0
    assert "(1 more kept from before)" in capsys.readouterr().out
    base.write_text(base.read_text() + "\n# a comment: the file changed\n")
    assert main([*argv, "--resume"]) == 0
    assert "kept from before" not in capsys.readouterr().out
