"""The command line, called as `main([...])`: exit codes and what a user reads."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from teamplay.cli.main import main
from teamplay.dsl import native
from teamplay.engine.replay import read_replay


def test_match_prints_the_score_and_writes_a_replay(tmp_path, capsys):
    replay = tmp_path / "m.jsonl.gz"
    code = main(
        [
            "match",
            "schema-new-hetero",
            "go-to-ball",
            "--seed",
            "2",
            "--duration",
            "20",
            "--replay",
            str(replay),
            "--quiet",
        ]
    )
    out = capsys.readouterr().out
    assert code == 0
    lines = out.splitlines()
    assert lines[0].startswith("west  SchemaNewHetero")
    assert lines[1].startswith("east  GoToBall")
    assert "401 steps, 20.0 s of play" in out
    assert f"replay written to {replay}" in out
    frames = read_replay(replay).frames
    assert len(frames) == 402  # the kick-off formation, then the world after each step
    assert frames[0]["t"] == 0.0 and frames[0]["robots"][3] == [-0.15, 0.0, 0.0]
    assert frames[-1]["t"] == 20.05


def test_match_json_has_the_documented_fields(capsys):
    assert main(["match", "go-to-ball", "schema-demo", "--duration", "10", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["home"]["team"] == "GoToBall" and data["away"]["team"] == "SchemaDemo"
    assert {"goals"} <= data["home"].keys()
    assert (data["seed"], data["steps"], data["sim_seconds"]) == (0, 201, 10.0)
    assert data["events"][0] == {"step": 0, "time": 0.0, "kind": "kickoff", "side": "west"}


def test_same_seed_same_json(capsys):
    outputs = []
    argv = ["match", "schema-demo", "go-to-ball", "--duration", "15", "--seed", "9", "--json"]
    for _ in range(2):
        assert main(argv) == 0
        outputs.append(capsys.readouterr().out)
    assert outputs[0] == outputs[1]
    assert main([*argv[:-3], "--seed", "10", "--json"]) == 0
    assert capsys.readouterr().out != outputs[0]  # a different seed, a different match


def test_match_takes_a_rules_file(tmp_path, capsys):
    rules = tmp_path / "rules.yaml"
    rules.write_text("duration: 5\nnoise: 0\nfaults:\n  - {team: home, player: 1, at: 1}\n")
    assert main(["match", "go-to-ball", "go-to-ball", "--rules", str(rules), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["steps"] == 101
    assert {
        "step": 20,
        "time": 1.0,
        "kind": "fault",
        "side": "west",
        "player": 1,
        "fault": "stop",
    } in data["events"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["match", "nosuchteam", "go-to-ball"], "no strategy file or shipped team named"),
        (["match", "missing.yaml", "go-to-ball"], "missing.yaml: no such strategy file"),
        (["match", "go-to-ball", "go-to-ball", "--duration", "-5"], "must be more than 0"),
        (["match", "go-to-ball", "go-to-ball", "--seed", "x"], "expected a whole number"),
        (["match", "go-to-ball", "go-to-ball", "--rules", "nofile.yaml"], "nofile.yaml: no such"),
        (["render", "nofile.jsonl", "--gif", "x.gif"], "nofile.jsonl: no such file"),
        (["frobnicate"], "invalid choice"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err


def test_bad_rules_file_names_line_and_column(tmp_path, capsys):
    rules = tmp_path / "rules.yaml"
    rules.write_text("duration: 10\nspeed: 3\n")
    assert main(["match", "go-to-ball", "go-to-ball", "--rules", str(rules)]) == 2
    assert f"{rules}:2:1: unknown rule `speed`" in capsys.readouterr().err


def test_match_with_a_broken_strategy_reports_its_diagnostics(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("team: Bad\nroles:\n  r: {move: toward(bal)}\nassign:\n  - r: {rest: true}\n")
    assert main(["match", str(bad), "go-to-ball"]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:3:20: TP101 unknown name `bal`" in err


def test_render_writes_a_gif(tmp_path, capsys):
    replay = tmp_path / "m.jsonl"
    main(
        [
            "match",
            "go-to-ball",
            "schema-demo",
            "--duration",
            "5",
            "--replay",
            str(replay),
            "--quiet",
        ]
    )
    gif = tmp_path / "m.gif"
    assert main(["render", str(replay), "--gif", str(gif), "--every", "5"]) == 0
    assert "wrote 21 frames" in capsys.readouterr().out
    assert gif.read_bytes()[:6] == b"GIF89a"


def test_lint_clean_folder_and_json_format(capsys):
    assert main(["lint", "strategies"]) == 0
    assert "no problems" in capsys.readouterr().out


def test_lint_json(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "team: Bad\nlet:\n  x: dist(bal)\nroles:\n  r: {move: toward(ball), speed: x}\n"
        "assign:\n  - r: {rest: true}\n"
    )
    assert main(["lint", str(bad), "--format", "json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["errors"] == 1
    (d,) = data["diagnostics"]
    assert (d["code"], d["line"], d["column"], d["hint"]) == (
        "TP101",
        3,
        11,
        "did you mean `ball`?",
    )


def test_lint_checks_match_files_as_match_reads_them(tmp_path, capsys):
    """`*.rules.yaml` is a match file: lint reports each problem `match --rules` would, at its
    place, and a folder of examples (strategies, scenarios, a match file) lints clean."""
    assert main(["lint", "examples"]) == 0
    assert "no problems" in capsys.readouterr().out
    bad = tmp_path / "bad.rules.yaml"
    bad.write_text("noise: fast\nduraton: 5\nfree_ball_spot: middle\n")
    assert main(["lint", str(bad), "--format", "json"]) == 1
    found = json.loads(capsys.readouterr().out)["diagnostics"]
    assert [(d["code"], d["line"], d["column"]) for d in found] == [
        ("TP113", 1, 8),
        ("TP113", 2, 1),
        ("TP113", 3, 17),
    ]
    assert "did you mean `duration`?" in found[1]["message"]
    (tmp_path / "list.rules.yaml").write_text("- 1\n")
    assert main(["lint", str(tmp_path / "list.rules.yaml")]) == 1
    assert "TP002 a match file is a mapping" in capsys.readouterr().out


def test_schema_is_json(capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["title"] == "teamplay strategy file"
    assert "roles" in schema["properties"]


def test_a_team_naming_players_the_rules_do_not_field_is_refused(tmp_path, capsys):
    rules = tmp_path / "three.yaml"
    rules.write_text(
        "kickoff_positions: [[1.2, 0], [0.5, 0], [0.15, 0]]\n"
        "receiving_positions: [[1.2, 0], [0.5, 0.25], [0.5, -0.25]]\n"
    )
    assert main(["match", "static", "go-to-ball", "--rules", str(rules), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "static.yaml:10:24: the strategy gives `attacker` to player 3" in err
    assert (
        main(["match", "riy", "go-to-ball", "--rules", str(rules), "--duration", "3", "--quiet"])
        == 0
    )  # dynamic roles adapt to three robots


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.startswith("teamplay ")


def test_version_says_whether_the_native_kernels_run():
    """A user whose install had no C compiler (or who turned the kernels off) is told so."""
    command = [sys.executable, "-m", "teamplay.cli.main", "--version"]
    pure = subprocess.run(
        command, env={**os.environ, "TEAMPLAY_PURE_PYTHON": "1"}, capture_output=True, text=True
    )
    assert "pure Python: no native kernels" in pure.stdout
    if native.ACTIVE:
        built = subprocess.run(command, capture_output=True, text=True)
        assert "(native kernels)" in built.stdout


def test_set_plays_a_team_with_a_param_changed(capsys):
    """--set changes how a team plays without editing its file; a wrong name or a value
    outside the param's range is one line, exit 2."""
    argv = ["match", "market", "go-to-ball", "--duration", "30", "--seed", "3", "--json"]
    assert main(argv) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main([*argv, "--set", "mu1=0"]) == 0
    changed = json.loads(capsys.readouterr().out)
    assert main([*argv, "--set", "home.mu1=0"]) == 0
    assert json.loads(capsys.readouterr().out) == changed
    assert changed["events"] != plain["events"]
    for bad, message in [
        ("pass_margn=1", "no team here has a param `pass_margn`"),
        ("away.pass_margin=1", "has no param `pass_margin`"),
        ("mu3=99", "outside the range [0, 20]"),
        ("nobody.mu3=1", "no team is called `nobody`"),
        ("mu3", "expected NAME=NUMBER"),
    ]:
        assert main([*argv, "--set", bad]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert message in err[-1], (bad, err)


def test_set_reaches_every_match_of_a_tournament(tmp_path, capsys):
    base = ["tournament", "market", "go-to-ball", "--seeds", "2", "--duration", "20"]
    base += ["--workers", "2", "--json", "--quiet"]
    assert main(base) == 0
    plain = json.loads(capsys.readouterr().out)["matches"]
    assert main([*base, "--set", "market.mu1=5"]) == 0
    changed = json.loads(capsys.readouterr().out)["matches"]
    assert [m["events"] for m in plain] != [m["events"] for m in changed]
