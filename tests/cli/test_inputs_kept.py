"""Outputs that would destroy inputs: a command never writes over a file it reads (nor one
output over another), and a folder a tournament, a training or an experiment is writing is
locked: a second run on it is one line and exit 2, the first run's files untouched."""

from __future__ import annotations

import gzip
from pathlib import Path

import pytest

from teamplay.cli.main import main
from teamplay.util.locks import lock_path, locked
from tests.cli.commands import experiment

ROOT = Path(__file__).parents[2]
SMALL = ["--duration", "1", "--quiet"]


def _copy(tmp_path: Path, name: str) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text((ROOT / "strategies" / f"{name}.yaml").read_text())
    return path


def test_match_refuses_a_viewer_page_written_over_its_own_replay(tmp_path, capsys):
    same = tmp_path / "m.jsonl.gz"
    same.write_bytes(gzip.compress(b"mine"))
    argv = ["match", "go-to-ball", "basic-team", *SMALL, "--replay", str(same), "--view", str(same)]
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and "it is the replay of the same command" in captured.err
    assert gzip.decompress(same.read_bytes()) == b"mine"


@pytest.mark.parametrize("output", ["--replay", "--view"])
def test_match_refuses_to_write_over_a_strategy_file_it_plays(tmp_path, capsys, output):
    team = _copy(tmp_path, "go-to-ball")
    before = team.read_bytes()
    assert main(["match", str(team), "basic-team", *SMALL, output, str(team)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "a strategy file of GoToBall" in err
    assert team.read_bytes() == before


def test_match_refuses_to_write_over_a_file_the_team_extends(tmp_path, capsys):
    (tmp_path / "base.yaml").write_text((ROOT / "strategies" / "go-to-ball.yaml").read_text())
    team = tmp_path / "mine.yaml"
    team.write_text("extends: base.yaml\nteam: Mine\n")
    before = (tmp_path / "base.yaml").read_bytes()
    link = tmp_path / "again.jsonl"
    link.symlink_to(tmp_path / "base.yaml")  # (another name for the same file)
    assert main(["match", str(team), "basic-team", *SMALL, "--replay", str(link)]) == 2
    assert "a strategy file of Mine" in capsys.readouterr().err
    assert (tmp_path / "base.yaml").read_bytes() == before


def test_match_refuses_to_write_over_its_match_file(tmp_path, capsys):
    rules = tmp_path / "m.rules.yaml"
    rules.write_text("duration: 1\n")
    argv = ["match", "go-to-ball", "basic-team", "--rules", str(rules), "--replay", str(rules)]
    assert main([*argv, "--quiet"]) == 2
    assert "it is the match file of the same command" in capsys.readouterr().err
    assert rules.read_text() == "duration: 1\n"


def test_a_second_tournament_into_a_folder_being_written_is_refused(tmp_path, capsys):
    out = tmp_path / "t"
    argv = ["tournament", "go-to-ball", "basic-team", "--seeds", "1", *SMALL, "--workers", "1"]
    with locked(out, "the results"):  # a tournament is writing there now
        assert main([*argv, "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "another teamplay run is writing there now" in err
        assert not (out / "matches").exists()
    assert main([*argv, "--out", str(out)]) == 0  # once it is done, the folder is free
    assert (out / "standings.csv").exists() and not lock_path(out).exists()


def test_a_second_reproduce_into_a_folder_being_written_is_refused(tmp_path, capsys):
    out = tmp_path / "r"
    argv = ["reproduce", str(experiment(tmp_path, 1, 1)), "--out", str(out), "--quiet"]
    with locked(out, "the report"):
        assert main([*argv, "--duration", "1"]) == 2
        assert "another teamplay run is writing there now" in capsys.readouterr().err
    assert not (out / "report.md").exists()


def test_a_second_training_of_a_model_being_written_is_refused(tmp_path, capsys):
    model = tmp_path / "m.npz"
    argv = ["train", "market-ql", "--against", "go-to-ball", "--matches", "1", *SMALL]
    with locked(model, "the model", folder=False):
        assert main([*argv, "--out", str(model)]) == 2
        assert "another teamplay run is writing there now" in capsys.readouterr().err
    assert not model.exists()
