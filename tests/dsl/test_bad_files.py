"""Files that are not strategies: a clear message naming the file, exit 1 or 2, nothing run."""

from __future__ import annotations

import time

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from teamplay.cli.main import main
from teamplay.dsl.pipeline import check_file

BAD = {
    "empty": b"",
    "binary": b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR",
    "not a mapping": b"- just\n- a list\n",
    "a scalar": b"hello\n",
    "tabs": b"team: T\nroles:\n\tchase: {move: toward(ball)}\n",
    "unclosed bracket": b"team: T\nroles: {chase: {move: toward(ball)}\n",
    "python tag": b"team: !!python/object/apply:os.system [echo pwned]\n",
    "custom tag": b"team: !secret T\n",
    "alias bomb": b"a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
    b"c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, "
    b"*c, *c]\ne: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: [*e, *e, *e, *e, *e, "
    b"*e, *e, *e, *e]\n",
    "deep nesting": b"a: " + b"[" * 5000 + b"]" * 5000 + b"\n",
    "deep mapping": b"".join(b"  " * i + b"k:\n" for i in range(3000)),
    "duplicate keys": b"team: A\nteam: B\n",
    "invalid utf-8": b"team: caf\xe9\n",
    "huge": b"team: T\n" + b"# padding\n" * 200_000,
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_file_gets_one_clear_message_and_exit_1_or_2(name, tmp_path, capsys, monkeypatch):
    import os

    monkeypatch.setattr(os, "system", lambda *a: pytest.fail("os.system was called"))
    path = tmp_path / "bad.yaml"
    path.write_bytes(BAD[name])
    started = time.perf_counter()
    code = main(["lint", str(path)])
    elapsed = time.perf_counter() - started
    captured = capsys.readouterr()
    assert code in (1, 2)
    assert str(path) in captured.out
    assert "Traceback" not in captured.out + captured.err
    assert elapsed < 5, f"took {elapsed:.1f} s"  # generous: the point is that it does not hang


@pytest.mark.parametrize(
    "text, message, hint, place",
    [
        (
            "team: T\ndescription: a team: it chases\n",
            "a `: ` inside an unquoted value",
            "quote the text",
            (2, 20),
        ),
        (
            "team: T\nroles:\n  chase:\n    move: x\n     kick: y\n",
            "indented further than the key above it allows",
            "line its key up",
            (5, 10),
        ),
        (
            "team: T\nroles:\n  chase:\n    move: x\n   kick: y\n",
            "the indentation here matches no key above it",
            "indent this line exactly as far",
            (5, 4),
        ),
        ('team: "T\n', "a quoted text is not closed", "end it with the same quote", (1, 7)),
        (
            "team: T\nroles: {chase: {move: toward(ball)}\n",
            "a {...} is not closed",
            "the closing `}`",
            (2, 8),
        ),
        ("team: T\nroles\n  chase: 1\n", "a line without `key: value`", "add the `:`", (3, 8)),
    ],
)
def test_yaml_mistakes_are_said_in_the_files_terms(tmp_path, text, message, hint, place):
    path = tmp_path / "t.yaml"
    path.write_text(text)
    (found,) = check_file(path).diagnostics
    assert found.code == "TP001" and message in found.message
    assert hint in found.hint and (found.span.line, found.span.column) == place


def test_a_misspelt_section_is_one_mistake_not_six(tmp_path):
    path = tmp_path / "t.yaml"
    path.write_text(
        "team: T\nrolse:\n  chase: {move: toward(ball)}\n  guard: {move: toward(own_goal)}\n"
        "lets:\n  near: dist(ball) < 0.2\nassign:\n  - guard: {player: 0}\n"
        "  - chase: {rest: true}\nbroadcast: [near]\n"
    )
    found = [(d.code, d.message, d.hint) for d in check_file(path).diagnostics]
    assert found == [
        ("TP002", "unknown section `rolse`", "did you mean `roles`?"),
        ("TP002", "unknown section `lets`", "did you mean `let`?"),
        ("TP110", "`broadcast` names `near`, which is not a let", None),
    ]


def test_a_use_cycle_is_found_by_lint_and_refused_by_match(capsys):
    """The new user's file: `clear` uses `attack_ball`, whose last case uses `clear`."""
    from pathlib import Path

    cycle = str(Path(__file__).parents[1] / "fixtures" / "use-cycle.yaml")
    assert main(["lint", cycle]) == 1
    assert "TP118 behaviours run each other in a cycle: clear -> attack_ball -> clear" in (
        capsys.readouterr().out
    )
    assert main(["match", cycle, "riy", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "TP118" in err and "Traceback" not in err and "RecursionError" not in err


def test_missing_file_is_a_usage_error(capsys):
    assert main(["lint", "/nonexistent/team.yaml"]) == 2
    assert "no such strategy file" in capsys.readouterr().err


def test_unknown_shipped_name_suggests_the_closest(capsys):
    assert main(["lint", "go-to-bal"]) == 2
    assert "did you mean `go-to-ball`?" in capsys.readouterr().err


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(st.binary(max_size=300))
def test_random_bytes_never_raise(tmp_path, data):
    path = tmp_path / "random.yaml"
    path.write_bytes(data)
    checked = check_file(path)  # must not raise
    assert all(d.span.path == str(path) for d in checked.diagnostics)


yaml_values = st.recursive(
    st.one_of(
        st.none(), st.booleans(), st.integers(), st.floats(allow_nan=False), st.text(max_size=20)
    ),
    lambda children: st.one_of(
        st.lists(children, max_size=4), st.dictionaries(st.text(max_size=8), children, max_size=4)
    ),
    max_leaves=20,
)
sections = st.dictionaries(
    st.sampled_from(
        [
            "team",
            "params",
            "let",
            "roles",
            "assign",
            "broadcast",
            "behaviours",
            "extends",
            "memory",
            "description",
            "bogus",
        ]
    ),
    yaml_values,
    max_size=6,
)


@settings(
    max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(sections)
def test_random_yaml_never_raises(tmp_path, data):
    path = tmp_path / "random.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    check_file(path)  # must not raise
