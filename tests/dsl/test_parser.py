"""The expression language: round trips, precedence, and syntax errors in its own terms."""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teamplay.dsl import nodes
from teamplay.dsl.parser import KEYWORDS, FormulaSyntaxError, Origin, parse_formula

ORIGIN = Origin("t.yaml", 1, 1)


def shape(node):
    """A node without its spans, for comparing trees."""
    if isinstance(node, nodes.Node):
        return (type(node).__name__,) + tuple(
            shape(getattr(node, f.name))
            for f in dataclasses.fields(node)
            if f.name not in ("span", "function_span")
        )
    if isinstance(node, tuple):
        return tuple(shape(n) for n in node)
    return node


SPAN = nodes.Span("t.yaml", 1, 1, 1, 2)
names = st.from_regex(r"[a-z_][a-z0-9_]{0,6}", fullmatch=True).filter(lambda n: n not in KEYWORDS)
numbers = st.floats(min_value=0, max_value=1e6, allow_nan=False, allow_infinity=False)
leaves = st.one_of(
    numbers.map(lambda v: nodes.Number(SPAN, v)),
    st.booleans().map(lambda v: nodes.Boolean(SPAN, v)),
    names.map(lambda n: nodes.Name(SPAN, n)),
)


def _extend(children):
    binary_ops = st.sampled_from(
        ["+", "-", "*", "/", "%", "^", "and", "or", "<", "<=", ">", ">=", "==", "!="]
    )
    return st.one_of(
        st.tuples(binary_ops, children, children).map(lambda t: nodes.Binary(SPAN, *t)),
        st.tuples(st.sampled_from(["-", "not"]), children).map(lambda t: nodes.Unary(SPAN, *t)),
        st.tuples(children, children, children).map(lambda t: nodes.IfElse(SPAN, *t)),
        st.tuples(children, children).map(lambda t: nodes.Vector(SPAN, *t)),
        st.tuples(children, names).map(lambda t: nodes.Attribute(SPAN, *t)),
        st.tuples(
            names, st.lists(children, max_size=3), st.lists(st.tuples(names, children), max_size=2)
        ).map(
            lambda t: nodes.Call(
                SPAN, t[0], SPAN, tuple(t[1]), tuple(nodes.Keyword(SPAN, k, v) for k, v in t[2])
            )
        ),
    )


expressions = st.recursive(leaves, _extend, max_leaves=12)


@settings(max_examples=400, deadline=None)
@given(expressions)
def test_random_expressions_round_trip_through_print_and_parse(node):
    text = nodes.unparse(node)
    reparsed = parse_formula(text, ORIGIN)
    assert shape(reparsed) == shape(node), text
    assert nodes.unparse(reparsed) == text


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=60))
def test_any_text_parses_or_gives_a_syntax_error(text):
    try:
        parse_formula(text, ORIGIN)
    except FormulaSyntaxError as exc:
        assert exc.message and exc.span.line >= 1 and exc.span.column >= 1


@pytest.mark.parametrize(
    "text, expected",
    [
        ("1 + 2 * 3", "1 + 2 * 3"),
        ("(1 + 2) * 3", "(1 + 2) * 3"),
        ("-x ^ 2", "-x ^ 2"),
        ("2 ^ 3 ^ 2", "2 ^ 3 ^ 2"),
        ("not a and b", "not a and b"),
        ("a or b and c", "a or b and c"),
        ("a - (b - c)", "a - (b - c)"),
        ("if a then b else c + 1.5", "if a then b else c + 1.5"),
        ("count(opponents where x < 1e20)", "count(opponents where x < 1e+20)"),
    ],
)
def test_precedence(text, expected):
    assert nodes.unparse(parse_formula(text, ORIGIN)) == expected


def test_power_binds_tighter_than_negation_and_is_right_associative():
    node = parse_formula("-2 ^ 3 ^ 2", ORIGIN)
    assert isinstance(node, nodes.Unary)
    power = node.operand
    assert isinstance(power, nodes.Binary) and power.op == "^"
    assert isinstance(power.right, nodes.Binary) and power.right.op == "^"


@pytest.mark.parametrize(
    "text, message, column, hint",
    [
        ("dist(ball) <", "the formula ends too early", 13, None),
        ("a < b < c", "expected", 7, "comparisons do not chain"),
        ("a = b", "found `=`", 3, "compare with `==`"),
        ("f(x y)", "found `y`", 5, "arguments are separated by commas"),
        ("(1 + 2", "expected `)`", 7, None),
        ('__import__("os")', "unexpected character '\"'", 12, "no strings"),
        ("a && b", "unexpected character '&'", 3, "write `and` / `or`"),
        ("a.b(1)", "only a function name can be called", 1, None),
        ("f(a=1, 2)", "a positional argument cannot follow", 8, None),
        ("if a then b", "expected `else`", 12, None),
        ("", "empty formula", 1, None),
        ("(" * 60 + "1" + ")" * 60, "nested more than 40 deep", 41, None),
    ],
)
def test_syntax_errors_speak_the_language(text, message, column, hint):
    with pytest.raises(FormulaSyntaxError) as caught:
        parse_formula(text, Origin("t.yaml", 4, 1))
    error = caught.value
    assert message in error.message
    assert (error.span.line, error.span.column) == (4, column)
    if hint:
        assert hint in (error.hint or "")


def test_spans_are_file_positions():
    node = parse_formula("1 + dist(ball)", Origin("t.yaml", 7, 12))
    call = node.right
    assert (call.span.line, call.span.column, call.span.end_column) == (7, 16, 26)
