"""Parse one formula into the AST. The grammar is `grammar.lark`, built once at import."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from importlib import resources
from typing import Any

from lark import Lark, Token, Transformer, Tree, v_args
from lark.exceptions import (
    UnexpectedCharacters,
    UnexpectedEOF,
    UnexpectedInput,
    UnexpectedToken,
    VisitError,
)
from lark.lexer import PatternStr
from lark.tree import Meta

from teamplay.util.numbers import too_large

from . import nodes
from .nodes import Span

MAX_FORMULA = 4000  # characters; a formula is one line of arithmetic, not a program
MAX_NESTING = 40  # brackets deep; LALR itself is iterative, the AST passes are not
# operators deep, of any kind (`1+1+...+1`, `- - - 1`, calls in calls): every pass after the
# parser (the AST, the checker, the compiler, Python's own) walks a formula recursively
MAX_DEPTH = 100

_GRAMMAR = resources.files(__package__).joinpath("grammar.lark").read_text(encoding="utf-8")
_PARSER = Lark(_GRAMMAR, parser="lalr", propagate_positions=True, maybe_placeholders=False)

# The words of the grammar (`if`, `and`, `true`, ...), and `it`, the robot an aggregate looks at:
# none of them can name a param or a let.
KEYWORDS = frozenset(
    {
        t.pattern.value
        for t in _PARSER.terminals
        if isinstance(t.pattern, PatternStr) and t.pattern.value.isalpha()
    }
    | {"it"}
)

_TERMINAL_WORDS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "LPAR": "`(`",
    "RPAR": "`)`",
    "LSQB": "`[`",
    "RSQB": "`]`",
    "COMMA": "`,`",
    "DOT": "`.`",
    "EQUAL": "`=`",
    "ADD_OP": "`+` or `-`",
    "MINUS": "`-`",
    "PLUS": "`+`",
    "MUL_OP": "`*`, `/` or `%`",
    "CIRCUMFLEX": "`^`",
    "COMPARE": "a comparison",
    "IF": "`if`",
    "THEN": "`then`",
    "ELSE": "`else`",
    "AND": "`and`",
    "OR": "`or`",
    "NOT": "`not`",
    "TRUE": "`true`",
    "WHERE": "`where`",
    "FALSE": "`false`",
    "$END": "the end of the formula",
}
_OPERAND = {"NAME", "NUMBER", "LPAR", "LSQB", "MINUS", "PLUS", "NOT", "IF", "TRUE", "FALSE"}


@dataclass(frozen=True, slots=True)
class Origin:
    """Where a formula's text starts in its file; `exact` is False for folded multi-line text."""

    path: str
    line: int
    column: int
    exact: bool = True


class FormulaSyntaxError(Exception):
    """Raised when a formula does not parse; carries the message and the span for TP100."""

    def __init__(self, message: str, span: Span, hint: str | None = None):
        super().__init__(message)
        self.message = message
        self.span = span
        self.hint = hint


def _span(origin: Origin, line: int, column: int, end_line: int, end_column: int) -> Span:
    if not origin.exact:
        return Span(origin.path, origin.line, origin.column, origin.line, origin.column + 1)
    if line == 1:
        column += origin.column - 1
    if end_line == 1:
        end_column += origin.column - 1
    return Span(origin.path, origin.line + line - 1, column, origin.line + end_line - 1, end_column)


@v_args(meta=True)
class _ToAst(Transformer[Token, nodes.Node]):
    """Turns lark's tree into AST nodes, and does nothing else."""

    def __init__(self, origin: Origin):
        super().__init__()
        self.origin = origin

    def _s(self, meta: Meta) -> Span:
        return _span(self.origin, meta.line, meta.column, meta.end_line, meta.end_column)

    def number(self, meta: Meta, children: list[Any]) -> nodes.Node:
        value = float(children[0])
        problem = too_large(str(children[0]), value)
        if problem is not None:
            raise FormulaSyntaxError(problem, self._s(meta))
        return nodes.Number(self._s(meta), value)

    def true(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Boolean(self._s(meta), True)

    def false(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Boolean(self._s(meta), False)

    def name(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Name(self._s(meta), str(children[0]))

    def vector(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Vector(self._s(meta), children[0], children[1])

    def attribute(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Attribute(self._s(meta), children[0], str(children[1]))

    def keyword(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Keyword(self._s(meta), str(children[0]), children[1])

    def arguments(self, meta: Meta, children: list[Any]) -> list[Any]:
        return list(children)

    def call(self, meta: Meta, children: list[Any]) -> nodes.Node:
        target = children[0]
        args = children[1] if len(children) > 1 else []
        if not isinstance(target, nodes.Name):
            raise FormulaSyntaxError("only a function name can be called", target.span)
        positional = tuple(a for a in args if not isinstance(a, nodes.Keyword))
        keywords = tuple(a for a in args if isinstance(a, nodes.Keyword))
        seen_keyword = False
        for a in args:
            if isinstance(a, nodes.Keyword):
                seen_keyword = True
            elif seen_keyword:
                raise FormulaSyntaxError(
                    "a positional argument cannot follow a keyword argument", a.span
                )
        return nodes.Call(self._s(meta), target.name, target.span, positional, keywords)

    def negate(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Unary(self._s(meta), "-", children[0])

    def plus(self, meta: Meta, children: list[Any]) -> nodes.Node:
        first: nodes.Node = children[0]
        return first

    def not_op(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Unary(self._s(meta), "not", children[0])

    def binary(self, meta: Meta, children: list[Any]) -> nodes.Node:
        left, op, right = children
        return nodes.Binary(self._s(meta), str(op), left, right)

    def power(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Binary(self._s(meta), "^", children[0], children[1])

    def compare(self, meta: Meta, children: list[Any]) -> nodes.Node:
        left, op, right = children
        return nodes.Binary(self._s(meta), str(op), left, right)

    def and_op(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Binary(self._s(meta), "and", children[0], children[1])

    def or_op(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Binary(self._s(meta), "or", children[0], children[1])

    def if_expr(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.IfElse(self._s(meta), children[0], children[1], children[2])

    def where(self, meta: Meta, children: list[Any]) -> nodes.Node:
        return nodes.Where(self._s(meta), children[0], children[1])


def parse_formula(text: str, origin: Origin) -> nodes.Node:
    """Parse `text`; raise `FormulaSyntaxError` with a message in the language's terms."""
    if not isinstance(text, str):
        raise FormulaSyntaxError("expected a formula", _span(origin, 1, 1, 1, 2))
    if not text.strip():
        raise FormulaSyntaxError("empty formula", _span(origin, 1, 1, 1, 2))
    if len(text) > MAX_FORMULA:
        raise FormulaSyntaxError(
            f"formula is {len(text)} characters long; the limit is {MAX_FORMULA}",
            _span(origin, 1, 1, 1, 2),
        )
    _check_nesting(text, origin)
    try:
        tree = _PARSER.parse(text)
    except UnexpectedInput as exc:
        raise _translate(exc, text, origin) from None
    _check_depth(tree, origin)
    try:
        node: nodes.Node = _ToAst(origin).transform(tree)
        return node
    except VisitError as exc:
        if isinstance(exc.orig_exc, FormulaSyntaxError):
            raise exc.orig_exc from None
        raise


def _check_depth(tree: Tree[Token] | Token, origin: Origin) -> None:
    """Refuse a formula whose operators nest deeper than `MAX_DEPTH`, walking the parse tree
    without recursion; the place is the operation that goes past the limit."""
    stack: list[tuple[Tree[Token] | Token, int]] = [(tree, 1)]
    while stack:
        node, depth = stack.pop()
        if not isinstance(node, Tree):
            continue
        if node.data != "arguments":  # a call's argument list is no level of its own
            if depth > MAX_DEPTH:
                meta = node.meta
                raise FormulaSyntaxError(
                    f"formula nests operations more than {MAX_DEPTH} deep",
                    _span(origin, meta.line, meta.column, meta.line, meta.column + 1),
                    "give parts of it names in `let`",
                )
            depth += 1
        stack.extend((child, depth) for child in reversed(node.children))  # leftmost first


def _check_nesting(text: str, origin: Origin) -> None:
    depth = 0
    for index, char in enumerate(text):
        if char in "([":
            depth += 1
            if depth > MAX_NESTING:
                line = text.count("\n", 0, index) + 1
                column = index - (text.rfind("\n", 0, index) + 1) + 1
                raise FormulaSyntaxError(
                    f"brackets nested more than {MAX_NESTING} deep",
                    _span(origin, line, column, line, column + 1),
                )
        elif char in ")]":
            depth -= 1


_OPERATORS = {
    "ADD_OP",
    "MUL_OP",
    "CIRCUMFLEX",
    "COMPARE",
    "AND",
    "OR",
    "DOT",
    "LPAR",
    "EQUAL",
    "WHERE",
}


def _words(given: Iterable[str]) -> str:
    names = set(given)
    lead = []
    if len(names) > 6 and names >= _OPERAND - {"IF", "NOT"}:
        lead.append("a value (a number, a name, a call, `(`, `[` or `-`)")
        names -= _OPERAND
    if {"ADD_OP", "MUL_OP"} <= names:
        lead.append("an operator")
        names -= _OPERATORS
    words = lead + sorted({_TERMINAL_WORDS.get(n, f"`{n.lower()}`") for n in names})
    if not words:
        return "something else"
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def _translate(exc: UnexpectedInput, text: str, origin: Origin) -> FormulaSyntaxError:
    line = getattr(exc, "line", 1) or 1
    column = getattr(exc, "column", 1) or 1
    if isinstance(exc, UnexpectedCharacters):
        at = exc.pos_in_stream or 0
        char = text[at] if at < len(text) else ""
        span = _span(origin, line, column, line, column + 1)
        hint = None
        if char in "\"'":
            hint = "the language has no strings; names are written bare"
        elif char == "&" or char == "|":
            hint = "write `and` / `or`"
        elif char == "!":
            hint = "write `not x`, or `!=` to compare"
        elif char == "=":
            hint = "compare with `==`"
        return FormulaSyntaxError(f"unexpected character {char!r}", span, hint)
    if isinstance(exc, UnexpectedEOF) or (
        isinstance(exc, UnexpectedToken) and exc.token.type == "$END"
    ):
        expected = getattr(exc, "expected", None) or getattr(exc, "accepts", None) or set()
        end_line = text.count("\n") + 1
        end_column = len(text) - (text.rfind("\n") + 1) + 1
        span = _span(origin, end_line, end_column, end_line, end_column + 1)
        return FormulaSyntaxError(f"the formula ends too early: expected {_words(expected)}", span)
    assert isinstance(exc, UnexpectedToken)
    token = exc.token
    expected = exc.accepts or exc.expected
    span = _span(
        origin,
        token.line,
        token.column,
        token.end_line or token.line,
        token.end_column or token.column + len(str(token)),
    )
    hint = None
    if token.type == "EQUAL":
        hint = "compare with `==`; `name=value` is only for keyword arguments"
    elif token.type == "NAME" and "COMMA" in expected:
        hint = "arguments are separated by commas"
    elif token.type == "COMPARE" and "COMPARE" not in expected:
        hint = "comparisons do not chain: write `a < b and b < c`"
    return FormulaSyntaxError(f"expected {_words(expected)}, found `{token}`", span, hint)
