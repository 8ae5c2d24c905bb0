"""Names a file gives (teams, roles, scenarios) reach the terminal shown, never obeyed: a name
that sets the terminal's title (`ESC ] 0 ; title BEL`), its colours (`ESC [ 31 m`), or turns the
line around (U+202E) is printed with those characters escaped, by every command."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from teamplay.cli.main import main
from teamplay.util.terminal import printable

ROOT = Path(__file__).parents[2]
# as a YAML double-quoted text writes them: ESC ] 0 ; title BEL, ESC [ 31 m, CSI (U+009B), RLO
HOSTILE = r"\e]0;title\a\e[31mEvil\x9b2J\u202e"
RAW = ("\x1b", "\x07", "\x9b", "\u202e")


def _clean(text: str) -> None:
    for char in RAW:
        assert char not in text, f"{char!r} printed raw: {text!r}"


@pytest.fixture
def evil_team(tmp_path: Path) -> Path:
    source = (ROOT / "strategies" / "go-to-ball.yaml").read_text()
    path = tmp_path / "evil.yaml"
    path.write_text(source.replace("team: GoToBall", f'team: "{HOSTILE}"', 1))
    return path


def test_printable_escapes_every_terminal_control_and_keeps_the_rest():
    assert printable("\x1b]0;title\x07") == "\\x1b]0;title\\x07"
    assert printable("a\x9bb\u202ec\u2066d") == "a\\x9bb\\u202ec\\u2066d"
    assert printable("line\nnext\ttab", lines=True) == "line\nnext\\x09tab"
    assert printable("line\nnext") == "line\\x0anext"
    assert printable("Équipe à 5 — ok 東京 ⚽") == "Équipe à 5 — ok 東京 ⚽"


def test_a_team_name_with_terminal_escapes_is_shown_escaped_by_match(evil_team, capsys):
    argv = ["match", str(evil_team), "basic-team", "--duration", "1"]
    assert main(argv) == 0
    captured = capsys.readouterr()
    _clean(captured.out + captured.err)
    assert "\\x1b]0;title\\x07\\x1b[31mEvil" in captured.out


def test_a_team_name_with_terminal_escapes_is_shown_escaped_by_tournament(
    evil_team, capsys, tmp_path
):
    argv = ["tournament", str(evil_team), "basic-team", "--seeds", "1", "--duration", "1"]
    assert main([*argv, "--workers", "1", "--out", str(tmp_path / "t")]) == 0
    captured = capsys.readouterr()
    _clean(captured.out + captured.err)
    assert captured.out.count("\\x1b[31mEvil") == 3  # the cross table's row and column, standings


def test_a_team_name_with_terminal_escapes_is_shown_escaped_in_an_error(evil_team, capsys):
    (evil_team.parent / "twin.yaml").write_text(evil_team.read_text())
    argv = ["tournament", str(evil_team), str(evil_team.parent / "twin.yaml")]
    assert main(argv) == 2
    err = capsys.readouterr().err
    _clean(err)
    assert "two teams share a name" in err and "\\x1b[31mEvil" in err


SCENARIO = f"""\
scenarios:
  - name: "{HOSTILE} scores five goals in a second"
    team: evil.yaml
    rules: {{duration: 1}}
    expect:
      - at_end: goals_for >= 5
"""


def test_a_scenario_name_with_terminal_escapes_is_shown_escaped_by_test(
    evil_team, capsys, tmp_path
):
    scenario = tmp_path / "evil.scenario.yaml"
    scenario.write_text(SCENARIO)
    argv = ["test", str(scenario), "--workers", "1", "--failures", str(tmp_path / "f")]
    assert main(argv) == 1
    captured = capsys.readouterr()
    _clean(captured.out + captured.err)
    assert "FAIL  \\x1b]0;title\\x07\\x1b[31mEvil" in captured.out


def test_role_names_with_terminal_escapes_are_shown_escaped_by_lint(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    role = r"\e[31mred\u202e"
    roles = f'roles:\n  "{role}": {{move: toward(ball)}}\n'
    bad.write_text(f'team: X\n{roles}assign:\n  - "{role}": {{rest: true}}\n')
    assert main(["lint", str(bad)]) == 1
    captured = capsys.readouterr()
    _clean(captured.out + captured.err)
    assert "no role named `\\x1b[31mred\\u202e`" in captured.out


def test_a_scenario_name_with_terminal_escapes_is_shown_escaped_by_pytest(evil_team, tmp_path):
    (tmp_path / "evil.scenario.yaml").write_text(SCENARIO)
    ran = subprocess.run(
        [sys.executable, "-m", "pytest", "-v", "-p", "no:cacheprovider", str(tmp_path)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert ran.returncode == 1, ran.stdout + ran.stderr
    _clean(ran.stdout + ran.stderr)
    assert "\\x1b[31mEvil" in ran.stdout
