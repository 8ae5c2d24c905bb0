"""Formulas of any shape and depth: one diagnostic at its place, never a RecursionError."""

from __future__ import annotations

import pytest

from teamplay.cli.main import main

TEAM = """team: T
roles:
  chase:
    move: toward(ball)
    kick: can_kick and {formula} > 0
assign:
  - chase: {{rest: true}}
"""


def _team(tmp_path, formula: str, lets: str = ""):
    path = tmp_path / "t.yaml"
    text = TEAM.format(formula=formula)
    if lets:
        text = text.replace("roles:", f"let:\n{lets}roles:")
    path.write_text(text)
    return path


def _refused(path, capsys, first_line: str) -> None:
    assert main(["lint", str(path)]) == 1
    out = capsys.readouterr().out
    assert out.splitlines()[0] == first_line
    assert main(["match", str(path), "static", "--duration", "1", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert first_line in err
    assert "Traceback" not in err and "RecursionError" not in err


@pytest.mark.parametrize(
    "formula, column",
    [
        ("+".join(["1"] * 331), 24),  # 330 `+` deep
        ("-" * 490 + "1", 122),  # the 99th minus: `and` and `>` are two levels above it
        ("*".join(["2"] * 150), 24),
        ("not " * 200 + "true", 420),
        ("abs(" * 39 + "1" + ")" * 39 + "+1" * 80, 92),  # the 18th call
    ],
)
def test_a_formula_nested_too_deep_is_one_diagnostic(tmp_path, capsys, formula, column):
    path = _team(tmp_path, formula)
    _refused(path, capsys, f"{path}:5:{column}: TP100 formula nests operations more than 100 deep")


def test_a_formula_just_under_the_limit_plays(tmp_path, capsys):
    path = _team(tmp_path, "+".join(["1"] * 97))
    assert main(["match", str(path), "static", "--duration", "1", "--quiet"]) == 0


def test_let_functions_written_out_too_deep_are_tp125(tmp_path, capsys):
    lets = "".join(f"  f{i}(x): {'-' * 95}{f'f{i - 1}(x)' if i else 'x'}\n" for i in range(3))
    path = _team(tmp_path, "f2(1)", lets)
    _refused(
        path,
        capsys,
        f"{path}:9:24: TP125 this formula, with the let-functions it calls written out, nests "
        "operations more than 200 deep",
    )


def test_let_functions_that_double_are_tp125_not_a_hang(tmp_path, capsys):
    lets = "  h0(x): x\n" + "".join(f"  h{i}(x): h{i - 1}(x) + h{i - 1}(x)\n" for i in range(1, 30))
    path = _team(tmp_path, "h29(1)", lets)
    _refused(
        path,
        capsys,
        f"{path}:36:24: TP125 this formula, with the let-functions it calls written out, makes "
        "the team's formulas more than 200,000 operations",
    )


def test_two_let_functions_deep_play(tmp_path, capsys):
    lets = "".join(f"  f{i}(x): {'-' * 95}{f'f{i - 1}(x)' if i else 'x'}\n" for i in range(2))
    path = _team(tmp_path, "f1(1)", lets)
    assert main(["match", str(path), "static", "--duration", "1", "--quiet"]) == 0


def test_a_chain_of_400_lets_plays(tmp_path, capsys):
    lets = "  l0: 1\n" + "".join(f"  l{i}: l{i - 1} + 1\n" for i in range(1, 400))
    path = _team(tmp_path, "l399", lets)
    assert main(["match", str(path), "static", "--duration", "1", "--quiet"]) == 0


SELF = {
    "a table that names its own role": (
        "team: T\nroles:\n  chase:\n    table:\n      state: 0\n      actions: [chase, idle]\n"
        "  idle:\n    move: toward(ball)\nassign:\n  - chase: {rest: true}\n"
        "  - idle: {rest: true}\n",
        "6:17: TP118 behaviours run each other in a cycle: chase -> chase",
    ),
    "a select case that uses its own role": (
        "team: T\nroles:\n  chase:\n    select:\n      - when: dist(ball) < 0.2\n"
        "        use: chase\n      - move: toward(ball)\nassign:\n  - chase: {rest: true}\n",
        "6:14: TP118 behaviours run each other in a cycle: chase -> chase",
    ),
    "a table of a behaviour that uses the role": (
        "team: T\nbehaviours:\n  other:\n    table:\n      state: 0\n      actions: [chase]\n"
        "roles:\n  chase:\n    select:\n      - when: dist(ball) < 0.2\n        use: other\n"
        "      - move: toward(ball)\nassign:\n  - chase: {rest: true}\n",
        "11:14: TP118 behaviours run each other in a cycle: other -> chase -> other",
    ),
}


@pytest.mark.parametrize("name", sorted(SELF))
def test_a_role_that_runs_itself_is_found_by_lint_and_refused_by_match(tmp_path, capsys, name):
    text, line = SELF[name]
    path = tmp_path / "t.yaml"
    path.write_text(text)
    _refused(path, capsys, f"{path}:{line}")


def test_a_long_line_is_shown_around_the_place(tmp_path, capsys):
    path = _team(tmp_path, "-" * 490 + "1")
    main(["lint", str(path)])
    shown, caret = capsys.readouterr().out.splitlines()[1:3]
    assert len(shown) < 200 and shown.startswith("    …") and shown.endswith("…")
    assert shown[caret.index("^")] == "-"
