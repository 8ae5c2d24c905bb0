"""The vocabulary's entries hold together: every inline template computes what its
implementation computes, bit for bit, on any input, and every entry can be lowered."""

from __future__ import annotations

import ast
import builtins
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teamplay.dsl.vocabulary import FUNCTIONS, HELPERS, NUMBER, VALUES, VECTOR
from teamplay.dsl.vocabulary.numbers import length
from teamplay.engine.rules import Rules
from tests.bits import outcome

INLINED = sorted(name for name, fn in FUNCTIONS.items() if fn.inline is not None)
_ODD = st.sampled_from([0.0, -0.0, math.inf, -math.inf, math.nan, 1e308, -1e308, 5e-324, 1e-160])
_FLOAT = st.one_of(st.floats(-3.0, 3.0), st.floats(allow_nan=True, allow_infinity=True), _ODD)
_COMPLEX = st.builds(complex, _FLOAT, _FLOAT)


def _template_function(fn):
    """The template of `fn` made a Python function of the arguments and inputs it takes."""
    names = [f"a{k}" for k in range(len(fn.params) + len(fn.needs))]
    body = fn.inline("_t", *[ast.Name(id=n, ctx=ast.Load()) for n in names])
    lam = ast.Lambda(
        args=ast.arguments(
            posonlyargs=[],
            args=[ast.arg(arg=n) for n in names],
            kwonlyargs=[],
            kw_defaults=[],
            defaults=[],
        ),
        body=body,
    )
    tree = ast.fix_missing_locations(ast.Expression(body=lam))
    # the generated code's `abs` is the one that does not overflow
    scope = {**HELPERS, "__builtins__": {"abs": length, "complex": complex, "float": float}}
    return eval(compile(tree, "<template>", "eval"), scope)  # our own AST, no user text


def _argument(kind: str):
    if kind == VECTOR:
        return _COMPLEX
    if kind == NUMBER:
        return _FLOAT
    raise AssertionError(kind)


def _input(need: str):
    kind, _, detail = need.partition(":")
    if kind == "rule":
        return st.one_of(st.just(float(getattr(Rules(), detail))), _FLOAT)
    return _argument(VALUES[detail].type)


@pytest.mark.parametrize("name", INLINED)
def test_inline_template_is_its_implementation(name):
    fn = FUNCTIONS[name]
    template = _template_function(fn)
    arguments = [_argument(p.type) for p in fn.params] + [_input(n) for n in fn.needs]

    @settings(max_examples=400, deadline=None, derandomize=True)
    @given(st.tuples(*arguments))
    def same(args):
        assert outcome(template, *args) == outcome(fn.impl, *args), args

    same()


def test_the_templates_that_exist_are_tested():
    """The small built-ins the compiler writes out in place are the ones listed here."""
    assert set(INLINED) >= {"unit", "toward", "dot", "angle_between", "behind", "inverse_square"}


def test_every_function_can_be_called_or_expanded():
    for name, fn in FUNCTIONS.items():
        ways = [fn.impl is not None, fn.aggregate is not None, fn.memory is not None]
        assert ways.count(True) == 1, name  # called, written out as a loop, or remembered
        for need in fn.needs:
            kind, _, detail = need.partition(":")
            assert kind in ("value", "rule"), need
            assert detail in VALUES if kind == "value" else hasattr(Rules(), detail), need


def test_every_value_says_where_it_comes_from():
    sources = {"percept", "rule", "const", "context", "set", "state"}
    for name, value in VALUES.items():
        assert value.source.kind in sources, name
        if value.source.kind == "rule":
            assert hasattr(Rules(), value.source.detail), name


def test_no_built_in_function_is_shadowed_by_the_namespace_builtins():
    from teamplay.dsl.compile import namespace

    space = namespace()
    assert set(space["__builtins__"]) <= set(dir(builtins))
    assert all(f"F_{name}" in space for name, fn in FUNCTIONS.items() if fn.impl is not None)
