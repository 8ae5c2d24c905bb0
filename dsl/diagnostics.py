"""Diagnostics: what the checker (and so the linter) reports, and how it is printed.

A `Diagnostic` is a value (code, severity, message, span); `render` turns it into
`path:line:col: CODE message`, the source line and a caret under the span. `RULES` lists every code
with what it catches, why it matters and a bad example; docs/lint-rules.md is generated from it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .nodes import Span

ERROR, WARNING = "error", "warning"
SHOWN = 160  # characters of a source line shown under a diagnostic


@dataclass(frozen=True, slots=True)
class Rule:
    code: str
    name: str
    severity: str
    what: str
    why: str
    example: str  # a strategy file (or fragment of one) that triggers the rule


@dataclass(frozen=True, slots=True)
class Diagnostic:
    code: str
    severity: str
    message: str
    span: Span
    hint: str | None = None

    def sort_key(self) -> tuple[str, int, int, str]:
        return (self.span.path, self.span.line, self.span.column, self.code)

    def as_dict(self) -> dict[str, Any]:
        out = {
            "path": self.span.path,
            "line": self.span.line,
            "column": self.span.column,
            "end_line": self.span.end_line,
            "end_column": self.span.end_column,
            "code": self.code,
            "severity": self.severity,
            "message": self.message,
        }
        if self.hint:
            out["hint"] = self.hint
        return out


RULES: dict[str, Rule] = {}


def _rule(code: str, name: str, severity: str, what: str, why: str, example: str) -> None:
    if code in RULES:
        raise ValueError(f"lint rule {code} registered twice")
    RULES[code] = Rule(code, name, severity, what, why, example.strip("\n") + "\n")


_HEAD = "team: Example\n"
_TAIL = "roles:\n  chase: {move: toward(ball), kick: can_kick}\nassign:\n  - chase: {rest: true}\n"


def _uses(let: str, formula: str) -> str:
    """A complete small team whose one let is `formula`, used by its one role."""
    return (
        f"team: Example\nlet:\n  {let}: {formula}\nroles:\n"
        f"  chase: {{move: toward(ball), speed: {let}}}\nassign:\n  - chase: {{rest: true}}\n"
    )


_rule(
    "TP001",
    "unreadable-file",
    ERROR,
    "The file cannot be read as a YAML mapping: missing, binary, not UTF-8, a YAML syntax "
    "error, a tag, an alias bomb, nesting too deep, or a duplicate key.",
    "Nothing else can be checked until the file is plain YAML.",
    "team: Example\nteam: Twice\n",
)
_rule(
    "TP002",
    "bad-structure",
    ERROR,
    "A section or field of the strategy file is unknown, missing or of the wrong kind.",
    "A misspelt section is silently ignored by most YAML tools; here it is an error.",
    _HEAD + "roles:\n  chase: {move: toward(ball), kik: can_kick}\nassign:\n"
    "  - chase: {rest: true}\n",
)
_rule(
    "TP003",
    "bad-extends",
    ERROR,
    "`extends` names a file that does not exist, or the files extend each other in a cycle.",
    "Reuse must be predictable: a base file is read once, in order, and never loops.",
    _HEAD + "extends: missing-base.yaml\n" + _TAIL,
)
_rule(
    "TP100",
    "syntax",
    ERROR,
    "A formula is not valid in the expression language.",
    "The message says what was expected at that point, in the language's own terms.",
    _uses("fast", "if dist(ball) < 0.3 then 1"),
)
_rule(
    "TP101",
    "unknown-name",
    ERROR,
    "A formula uses a name that is not a built-in value, a param, a let or `it`.",
    "A misspelt name would otherwise be a crash in the middle of a match.",
    _uses("fast", "dist(bal) / 2"),
)
_rule(
    "TP102",
    "unknown-function",
    ERROR,
    "A formula calls a function that the vocabulary does not have.",
    "Only registered functions can run; the list is in docs/vocabulary.md.",
    _uses("fast", "distance(ball)"),
)
_rule(
    "TP103",
    "argument-count",
    ERROR,
    "A function is called with too few or too many arguments.",
    "Each function's signature is in docs/vocabulary.md.",
    _uses("fast", "dist(ball, opp_goal)"),
)
_rule(
    "TP104",
    "unknown-keyword",
    ERROR,
    "A function is called with a keyword argument it does not take, or one given twice.",
    "Keywords are how motor schemas are tuned; a misspelt one would be ignored.",
    _uses("fast", "dist(avoid(teammates, sphere=1.0, safty=0.16))"),
)
_rule(
    "TP105",
    "type-mismatch",
    ERROR,
    "A value of one type (number, vector, boolean, robots, robot) is used where another is "
    "needed: a vector compared with `<`, a number where a condition is expected, and so on.",
    "Type errors found before the match are type errors that cannot stop it.",
    _uses("fast", "if ball < 0.3 then 1 else 0.5"),
)
_rule(
    "TP106",
    "unit-mismatch",
    WARNING,
    "Two quantities of different units are added, subtracted or compared: metres with "
    "seconds, seconds with radians.",
    "Cost functions mix units on purpose only through weights; a bare sum of metres and "
    "seconds is usually a missing weight or a wrong term.",
    _uses("fast", "dist(ball) + t_dist(ball)"),
)
_rule(
    "TP107",
    "let-cycle",
    ERROR,
    "Lets depend on each other in a cycle.",
    "Every let is computed once per step, in dependency order; a cycle has no order.",
    _HEAD + "let:\n  a: b + 1\n  b: a * 2\nroles:\n  chase: {move: toward(ball), speed: a}\n"
    "assign:\n  - chase: {rest: true}\n",
)
_rule(
    "TP108",
    "unknown-role",
    ERROR,
    "An assignment step, `use` or table names a role or behaviour that is not defined.",
    "A robot given an undefined role would have nothing to do.",
    _HEAD + "roles:\n  chase: {move: toward(ball)}\n  keeper: {use: guard}\nassign:\n"
    "  - keeper: {player: 0}\n  - chase: {rest: true}\n",
)
_rule(
    "TP109",
    "role-never-assigned",
    WARNING,
    "A role is defined but no assignment step can give it to a robot.",
    "Dead roles usually mean a misspelt assignment.",
    _HEAD + "roles:\n  chase: {move: toward(ball)}\n  guard: {move: toward(own_goal)}\n"
    "assign:\n  - chase: {rest: true}\n",
)
_rule(
    "TP110",
    "bad-broadcast",
    ERROR,
    "`broadcast` names something that is not a let, or `lowest:` (or `mate.x`) reads a value "
    "that is not broadcast.",
    "Teammates only know what is broadcast; reading anything else would always be missing.",
    _HEAD + "let:\n  cost: dist(ball)\nbroadcast: [cots]\nroles:\n  chase: {move: toward(ball)}\n"
    "  wait: {move: toward(own_goal)}\nassign:\n  - chase: {lowest: cost}\n"
    "  - wait: {rest: true}\n",
)
_rule(
    "TP111",
    "unused-param",
    WARNING,
    "A param is never used by any formula.",
    "Tuning a param that nothing reads wastes every trial.",
    _HEAD + "params:\n  gain: 2.0\n" + _TAIL,
)
_rule(
    "TP112",
    "unused-let",
    WARNING,
    "A let is never used by a formula, a role, an assignment or a broadcast.",
    "It costs time every step and is usually a leftover.",
    _HEAD + "let:\n  spare: dist(ball)\n" + _TAIL,
)
_rule(
    "TP113",
    "bad-value",
    ERROR,
    "A setting has a value it cannot take: a negative count, a player number outside the "
    "team, a param range that does not hold its value; in a scenario's `rules` or a match "
    "file (`*.rules.yaml`), a rule that does not exist or a value outside its range.",
    "Such a setting cannot mean anything sensible at run time.",
    _HEAD + "roles:\n  keeper: {move: toward(own_goal)}\n  chase: {move: toward(ball)}\n"
    "assign:\n  - keeper: {player: 7}\n  - chase: {rest: true}\n",
)
_rule(
    "TP114",
    "shadowed-name",
    WARNING,
    "A param or let has the name of a built-in value, so the built-in cannot be used.",
    "Shadowing `ball` or `time` changes the meaning of every formula that uses it.",
    _HEAD + "params:\n  time: 3\nroles:\n  chase: {move: toward(ball), speed: time / 3}\n"
    "assign:\n  - chase: {rest: true}\n",
)
_rule(
    "TP115",
    "it-outside-aggregate",
    ERROR,
    "`it` (the robot being looked at) is used outside the per-robot argument of an aggregate "
    "such as `count`, `any` or `min_of`.",
    "`it` only has a value while an aggregate looks at each robot in turn.",
    _uses("fast", "dist(it)"),
)

_rule(
    "TP116",
    "bad-learn-step",
    ERROR,
    "A `learn` assignment step that cannot work: not the last step, fewer than two actions, "
    "an action listed twice, or a state entry without the `range` a tile coder needs.",
    "The learner takes every robot the steps before it leave, chooses between its actions, "
    "and tiles each state value over its range; without these it has nothing to learn over.",
    _HEAD + "roles:\n  chase: {move: toward(ball)}\n  guard: {move: toward(own_goal)}\n"
    "assign:\n  - learn:\n      actions: [chase, guard]\n      state:\n"
    "        ball_distance: dist(ball)\n",
)

_rule(
    "TP117",
    "missing-model",
    WARNING,
    "A `learn` step names a `model` file that does not exist (yet).",
    "Training writes the model; until then the team lints clean but a match cannot play it.",
    _HEAD + "roles:\n  chase: {move: toward(ball)}\n  guard: {move: toward(own_goal)}\n"
    "assign:\n  - learn:\n      actions: [chase, guard]\n      state:\n"
    "        near: {value: dist(ball) < 0.5, range: [0, 2], tiles: 2}\n"
    "      model: not-trained-yet.npz\n",
)


_rule(
    "TP118",
    "use-cycle",
    ERROR,
    "Behaviours run each other in a cycle through `use`, `select` cases or `table` actions.",
    "A robot in such a behaviour would never reach a motor schema to give a command.",
    _HEAD + "behaviours:\n  clear:\n    use: attack_ball\n  attack_ball:\n    select:\n"
    "      - when: dist(ball) < 0.2\n        move: toward(ball)\n      - use: clear\n"
    "roles:\n  chase: {use: clear}\nassign:\n  - chase: {rest: true}\n",
)
_rule(
    "TP119",
    "dead-step",
    WARNING,
    "An assign step can never give its role: an earlier step (`rest`, or `players` naming the "
    "whole team) has already given every robot one.",
    "Steps run top to bottom over the robots still without a role; after a `rest` step there "
    "are none.",
    _HEAD + "roles:\n  keeper: {move: toward(own_goal)}\n  chase: {move: toward(ball)}\n"
    "assign:\n  - keeper: {rest: true}\n  - chase: {closest: ball}\n",
)
_rule(
    "TP120",
    "model-mismatch",
    ERROR,
    "The trained model a `learn` step names does not fit the step: other actions, another "
    "state, other learner settings, or a file numpy cannot read.",
    "A match would refuse to play it; the linter says so first, with what differs.",
    _HEAD + "roles:\n  chase: {move: toward(ball)}\n  guard: {move: toward(own_goal)}\n"
    "assign:\n  - learn:\n      actions: [chase, guard]\n      state:\n"
    "        near: {value: dist(ball) < 0.5, range: [0, 2], tiles: 2}\n"
    "      model: other-team.npz\n",
)
_rule(
    "TP121",
    "bad-remove",
    ERROR,
    "`remove` (or an `assign` mapping that edits inherited steps) names something that no "
    "file this one extends defines or assigns.",
    "A removal that removes nothing is usually a misspelt name, and the part stays.",
    "extends: base.yaml\nteam: Example\nremove: [suport]\n",
)
_rule(
    "TP122",
    "bad-memory",
    ERROR,
    "`prev`, `held_for` or `since` is given a formula that changes within a step: one that "
    "reads `it` (the robot an aggregate looks at) or a parameter of a let-function or a "
    "behaviour.",
    "A memory formula keeps one value per robot from step to step; a value that depends on "
    "which robot an aggregate is looking at, or on the caller's argument, has no single "
    "last value.",
    _uses("stuck", "held_for(count(opponents, prev(dist(it)) < 0.1) > 0)"),
)


_rule(
    "TP123",
    "bad-setup",
    ERROR,
    "A scenario's set-up cannot be played: a robot placed off the field or on another robot "
    "(the robots it does not place keep their kick-off spots), the ball off the field or inside "
    "a robot, a player number the team does not have.",
    "The engine would have to move things before the first step, and the scenario would test "
    "something else than it says.",
    "scenarios:\n  - name: a crowded spot\n    team: chaser.yaml\n    setup:\n"
    "      home: {1: [-0.5, 0.0], 2: [-0.45, 0.0]}\n    expect:\n"
    "      - eventually: dist(robot(1) - ball) < 0.1\n",
)
_rule(
    "TP124",
    "bad-team",
    ERROR,
    "A scenario names a team (or opponent) that is neither a strategy file nor a shipped team, "
    "or one that has errors, or sets a param it does not have.",
    "The scenario cannot be played without its teams.",
    "scenarios:\n  - name: the chaser chases\n    team: chaser.yml\n    expect:\n"
    "      - eventually: dist(robot(1) - ball) < 0.1\n",
)
_rule(
    "TP125",
    "too-big",
    ERROR,
    "A formula, with the let-functions it calls written out where they are called, nests "
    "operations more than 200 deep, or the team's formulas written out make more than 200,000 "
    "operations (a let-function that calls another twice, and so on, doubles each time).",
    "The compiler writes each let-function call out in place; past these limits the "
    "compiler, Python's own compiler or the checker's time would give out.",
    _HEAD + "let:\n  h0(x): x * 2\n  h1(x): h0(x) + h0(x)\n  h2(x): h1(x) + h1(x)\n"
    "  h3(x): h2(x) + h2(x)\n  h4(x): h3(x) + h3(x)\n  h5(x): h4(x) + h4(x)\n"
    "  h6(x): h5(x) + h5(x)\n  h7(x): h6(x) + h6(x)\n  h8(x): h7(x) + h7(x)\n"
    "  h9(x): h8(x) + h8(x)\n  h10(x): h9(x) + h9(x)\n  h11(x): h10(x) + h10(x)\n"
    "  h12(x): h11(x) + h11(x)\n  h13(x): h12(x) + h12(x)\n  h14(x): h13(x) + h13(x)\n"
    "  h15(x): h14(x) + h14(x)\n  h16(x): h15(x) + h15(x)\n  h17(x): h16(x) + h16(x)\n"
    "roles:\n  chase: {move: toward(ball), speed: h17(0.5)}\nassign:\n  - chase: {rest: true}\n",
)


def diagnostic(code: str, message: str, span: Span, hint: str | None = None) -> Diagnostic:
    return Diagnostic(code, RULES[code].severity, message, span, hint)


def render(diag: Diagnostic, sources: Mapping[str, str]) -> str:
    """`path:line:col: CODE message`, the source line, and a caret under the span."""
    s = diag.span
    where = f"{s.path}:{s.line}:{s.column}" if s.line else s.path
    label = "" if diag.severity == ERROR else " (warning)"
    lines = [f"{where}: {diag.code}{label} {diag.message}"]
    text = sources.get(s.path)
    if text is not None and s.line:
        source_lines = text.splitlines()
        if 0 < s.line <= len(source_lines):
            line = source_lines[s.line - 1].expandtabs(1)
            width = 1
            if s.end_line == s.line and s.end_column > s.column:
                width = s.end_column - s.column
            width = max(1, min(width, len(line) - s.column + 1))
            column = s.column
            if len(line) > SHOWN:  # a long line: the part around the place, not all of it
                start = max(0, s.column - 1 - SHOWN // 4)
                end = start + SHOWN
                before, after = ("…" if start else ""), ("…" if end < len(line) else "")
                column = s.column - start + len(before)
                width = max(1, min(width, end - s.column + 1))
                line = before + line[start:end] + after
            lines.append(f"    {line}")
            lines.append("    " + " " * (column - 1) + "^" * width)
    if diag.hint:
        lines.append(f"    hint: {diag.hint}")
    return "\n".join(lines)
