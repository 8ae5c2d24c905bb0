"""`extends` stays inside the strategy's folder tree or names a shipped file; every file is read
with its size checked first, and special files are refused without blocking."""

from __future__ import annotations

import os

import pytest

from teamplay.cli.main import main

TAIL = "roles:\n  c: {move: toward(ball)}\nassign:\n  - c: {rest: true}\n"


@pytest.mark.parametrize("base", ["/etc/passwd", "../../../../../../etc/passwd", "/dev/zero"])
def test_extends_outside_the_folder_is_refused_and_not_read(tmp_path, capsys, base, monkeypatch):
    import teamplay.util.yamlsource as source

    opened = []
    real = source.read_limited
    monkeypatch.setattr(source, "read_limited", lambda p, *a: opened.append(str(p)) or real(p, *a))
    team = tmp_path / "t.yaml"
    team.write_text(f"team: T\nextends: {base}\n{TAIL}")
    assert main(["lint", str(team)]) == 1
    out = capsys.readouterr().out
    assert out.splitlines()[0].startswith(
        f"{team}:2:10: TP003 `extends` names '{base}', outside this strategy's folder"
    )
    assert "root:" not in out  # nothing of /etc/passwd is echoed
    assert opened == [str(team)]


def test_a_symlink_out_of_the_folder_is_outside(tmp_path, capsys):
    (tmp_path / "team").mkdir()
    (tmp_path / "secret.yaml").write_text("let:\n  x: 1\n")
    os.symlink(tmp_path / "secret.yaml", tmp_path / "team" / "base.yaml")
    team = tmp_path / "team" / "t.yaml"
    team.write_text(f"team: T\nextends: base.yaml\n{TAIL}")
    assert main(["lint", str(team)]) == 1
    assert "TP003 `extends` names 'base.yaml', outside" in capsys.readouterr().out


def test_bases_below_and_beside_inside_the_folder_are_read(tmp_path, capsys):
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "a.yaml").write_text("extends: ../b.yaml\nlet:\n  x: 1\n")
    (tmp_path / "b.yaml").write_text("let:\n  y: 2\n")
    team = tmp_path / "t.yaml"
    team.write_text(
        f"team: T\nextends: parts/a.yaml\n{TAIL.replace('{move', '{speed: x + y, move')}"
    )
    assert main(["lint", str(team)]) == 0, capsys.readouterr().out


@pytest.mark.parametrize("base", ["market", "market.yaml", "base/paper-roles.yaml"])
def test_a_shipped_file_by_name_from_any_folder(tmp_path, capsys, base):
    team = tmp_path / "t.yaml"
    team.write_text(f"team: Mine\nextends: {base}\n")
    if base.startswith("base/"):
        team.write_text(
            f"team: Mine\nextends: {base}\nremove: [defender, support]\n"
            "assign:\n  - goalie: {player: 0}\n  - attacker: {rest: true}\n"
        )
    assert main(["lint", str(team)]) == 0, capsys.readouterr().out
    assert main(["match", str(team), "static", "--duration", "1", "--quiet"]) == 0


@pytest.mark.parametrize("special", ["/dev/zero", "fifo"])
def test_special_files_are_refused_without_blocking(tmp_path, capsys, special):
    if special == "fifo":
        special = str(tmp_path / "fifo")
        os.mkfifo(special)
    assert main(["lint", special]) == 2
    assert f"{special}: TP001 not a regular file" in capsys.readouterr().out
    assert main(["match", "go-to-ball", "static", "--rules", special]) == 2
    assert f"{special}: not a regular file" in capsys.readouterr().err
    team = tmp_path / "t.yaml"
    team.write_text(f"team: T\nextends: {os.path.basename(special)}\n{TAIL}")
    if special.startswith(str(tmp_path)):  # a FIFO inside the folder: refused as it is opened
        assert main(["lint", str(team)]) == 2  # (an unreadable file)
        assert "TP001 not a regular file" in capsys.readouterr().out


def test_a_huge_file_is_refused_before_it_is_read(tmp_path, capsys):
    """A sparse file of 2 GB: its size is checked first, nothing is read."""
    big = tmp_path / "big.yaml"
    with open(big, "wb") as handle:
        handle.truncate(2 << 30)
    assert main(["lint", str(big)]) == 2
    assert f"{big}: TP001 file is {2 << 30} bytes; the limit is 1048576" in capsys.readouterr().out


def test_a_base_name_too_long_for_the_system_is_one_diagnostic(tmp_path, capsys):
    team = tmp_path / "t.yaml"
    name = "a" * 300 + ".yaml"
    team.write_text(f"team: T\nextends: {name}\n{TAIL}")
    assert main(["lint", str(team)]) == 1
    assert f"{team}:2:10: TP003 `extends` names a file that cannot be looked up" in (
        capsys.readouterr().out
    )


def test_a_scenario_team_name_too_long_for_the_system_is_one_diagnostic(tmp_path, capsys):
    path = tmp_path / "s.scenario.yaml"
    path.write_text(
        f"scenarios:\n  - name: n\n    team: {'x' * 300}\n    expect:\n"
        "      - eventually: dist(robot(1) - ball) < 0.1\n"
    )
    assert main(["lint", str(path)]) == 1
    out = capsys.readouterr().out
    assert f"{path}:3:11: TP124" in out and "Traceback" not in out


def test_a_team_name_too_long_for_the_system_is_one_line(capsys):
    assert main(["match", "x" * 300, "static", "--duration", "1", "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "teamplay: error: no strategy file or shipped team named "
        "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxx… (300 characters)': File name too long"
    ]
