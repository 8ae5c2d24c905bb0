"""The strategy model: a team file's sections as frozen nodes with spans, beside the expression
AST (`dsl/nodes.py`) that their formulas hold.

The loader builds it, the checker reads it, the compiler lowers it. Nothing here changes after
loading; a node that could not be read is reported by the loader and left out, or (a formula
that does not parse) holds an `nodes.Invalid` node that the checker gives no type.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from . import nodes
from .nodes import Span


@dataclass(frozen=True, slots=True)
class Formula:
    """A formula as written: its text, its parsed expression and where the text starts."""

    text: str
    node: nodes.Node
    span: Span

    @property
    def line(self) -> int:
        return self.span.line


@dataclass(frozen=True, slots=True)
class Ref:
    """A name written in the file that refers to something: a role, a behaviour, a let."""

    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class Param:
    name: str
    value: float
    span: Span
    range: tuple[float, float] | None = None
    unit: str | None = None
    doc: str = ""


@dataclass(frozen=True, slots=True)
class Let:
    name: str
    formula: Formula
    span: Span


@dataclass(frozen=True, slots=True)
class LetFunction:
    """`name(a, b): formula`: a formula written once, with parameters, called like a built-in
    (`in_our_half(it)`); each call is the formula with its arguments in place of the names."""

    name: str
    params: tuple[str, ...]
    formula: Formula
    span: Span


# ------------------------------------------------------------------ behaviours


@dataclass(frozen=True, slots=True)
class Move:
    """Head along a vector; speed its length (at most 1) unless the behaviour gives `speed`."""

    vector: Formula


@dataclass(frozen=True, slots=True)
class Steer:
    """Turn to an absolute heading; speed 1 unless the behaviour gives `speed`."""

    heading: Formula


@dataclass(frozen=True, slots=True)
class Use:
    """Run another behaviour (or role) by name, with arguments for its parameters."""

    target: Ref
    args: tuple[Formula, ...] = ()


@dataclass(frozen=True, slots=True)
class Case:
    """One case of a `select`: the behaviour runs when `when` holds (None: always)."""

    when: Formula | None
    behaviour: Behaviour


@dataclass(frozen=True, slots=True)
class Select:
    cases: tuple[Case, ...]


@dataclass(frozen=True, slots=True)
class Table:
    """Run the action at index `state` (rounded down, clamped to the list)."""

    state: Formula
    actions: tuple[Use, ...]


@dataclass(frozen=True, slots=True)
class Idle:
    """Keep the heading and stop: a behaviour that gave nothing to do (reported)."""


Action = Move | Steer | Use | Select | Table | Idle


@dataclass(frozen=True, slots=True)
class Behaviour:
    """What a robot does this step. `speed` and `kick` are a motor's own (with `Move` and
    `Steer`), or override what the chosen behaviour says (with `Use`, `Select` and `Table`)."""

    name: str
    span: Span
    action: Action
    speed: Formula | None = None
    kick: Formula | None = None
    doc: str = ""
    params: tuple[str, ...] = ()  # `hold(zone)`: names its formulas read, given by each `use`

    @property
    def is_motor(self) -> bool:
        return isinstance(self.action, Move | Steer | Idle)

    def formulas(self) -> Iterator[Formula]:
        action = self.action
        if isinstance(action, Move):
            yield action.vector
        elif isinstance(action, Steer):
            yield action.heading
        elif isinstance(action, Use):
            yield from action.args
        elif isinstance(action, Table):
            yield action.state
            for use in action.actions:
                yield from use.args
        elif isinstance(action, Select):
            for case in action.cases:
                if case.when is not None:
                    yield case.when
                yield from case.behaviour.formulas()
        for f in (self.speed, self.kick):
            if f is not None:
                yield f

    def uses(self) -> Iterator[Use]:
        """The behaviours this one runs (`use`, table actions), in its cases too."""
        action = self.action
        if isinstance(action, Use):
            yield action
        elif isinstance(action, Table):
            yield from action.actions
        elif isinstance(action, Select):
            for case in action.cases:
                yield from case.behaviour.uses()

    def references(self) -> Iterator[Ref]:
        """The names of the behaviours this one runs."""
        for use in self.uses():
            yield use.target


# ------------------------------------------------------------------ assignment steps


@dataclass(frozen=True, slots=True)
class PlayerStep:
    """`role: {player: 0}` or `{players: [1, 2]}`: static roles by player number."""

    role: Ref
    players: tuple[int, ...]
    players_span: Span
    span: Span

    def roles_given(self) -> tuple[Ref, ...]:
        return (self.role,)

    def formulas(self) -> Iterator[Formula]:
        return iter(())


@dataclass(frozen=True, slots=True)
class ClosestStep:
    """`role: {closest: point}`: the robot(s) closest to a point, by sensing."""

    role: Ref
    point: Formula
    span: Span
    count: int | None = None
    below: Formula | None = None
    hysteresis: Formula | None = None

    def roles_given(self) -> tuple[Ref, ...]:
        return (self.role,)

    def formulas(self) -> Iterator[Formula]:
        yield self.point
        yield from (f for f in (self.below, self.hysteresis) if f is not None)


@dataclass(frozen=True, slots=True)
class LowestStep:
    """`role: {lowest: let}`: the robot(s) with the lowest value of a broadcast let."""

    role: Ref
    cost: Ref
    span: Span
    count: int | None = None
    below: Formula | None = None
    hysteresis: Formula | None = None
    fallback: Formula | None = None

    def roles_given(self) -> tuple[Ref, ...]:
        return (self.role,)

    def formulas(self) -> Iterator[Formula]:
        yield from (f for f in (self.below, self.hysteresis, self.fallback) if f is not None)


@dataclass(frozen=True, slots=True)
class RestStep:
    """`role: {rest: true}`: every robot not yet assigned."""

    role: Ref
    span: Span

    def roles_given(self) -> tuple[Ref, ...]:
        return (self.role,)

    def formulas(self) -> Iterator[Formula]:
        return iter(())


@dataclass(frozen=True, slots=True)
class OptimalStep:
    """`optimal: {role: cost_let, ...}`: the roles go to the robots that cost least in all."""

    roles: tuple[tuple[Ref, Ref], ...]  # (role, its broadcast cost let)
    span: Span
    hysteresis: Formula | None = None

    def roles_given(self) -> tuple[Ref, ...]:
        return tuple(role for role, _ in self.roles)

    def formulas(self) -> Iterator[Formula]:
        if self.hysteresis is not None:
            yield self.hysteresis


@dataclass(frozen=True, slots=True)
class MatchStep:
    """`role: {match: robots, at: point}`: up to `count` robots take the role, each matched to
    a distinct robot of the set, for the least total distance to the points `at` gives (a
    formula of `it`, the target; default the target itself)."""

    role: Ref
    targets: Formula
    span: Span
    at: Formula | None = None
    count: int | None = None
    hysteresis: Formula | None = None

    def roles_given(self) -> tuple[Ref, ...]:
        return (self.role,)

    def formulas(self) -> Iterator[Formula]:
        yield from (f for f in (self.hysteresis, self.targets, self.at) if f is not None)


@dataclass(frozen=True, slots=True)
class Feature:
    """One entry of a `learn` step's state: a formula, or one per robot of a set (`each`)."""

    name: str
    span: Span
    formula: Formula
    each: Ref | None = None
    range: tuple[float, float] | None = None
    tiles: int = 8


@dataclass(frozen=True, slots=True)
class Reward:
    goal_for: float = 1.0
    goal_against: float = -1.0
    shaping: Formula | None = None


@dataclass(frozen=True, slots=True)
class Setting:
    """A learner setting as written (checked against the learner's settings by the checker)."""

    key: str
    value: object
    span: Span


@dataclass(frozen=True, slots=True)
class LearnStep:
    """`learn: {...}`: Q(λ) chooses a role for each robot the steps before it leave."""

    span: Span
    actions: tuple[Ref, ...] = ()
    state: tuple[Feature, ...] = ()
    every: float = 0.5
    reward: Reward = field(default_factory=Reward)
    learner: tuple[Setting, ...] = ()
    model: str | None = None
    model_span: Span | None = None

    def settings(self) -> dict[str, object]:
        return {s.key: s.value for s in self.learner}

    def roles_given(self) -> tuple[Ref, ...]:
        return self.actions

    def formulas(self) -> Iterator[Formula]:
        yield from (f.formula for f in self.state)
        if self.reward.shaping is not None:
            yield self.reward.shaping


AssignStep = PlayerStep | ClosestStep | LowestStep | RestStep | OptimalStep | MatchStep | LearnStep


def step_roles(step: AssignStep) -> tuple[Ref, ...]:
    """The roles a step can give."""
    return step.roles_given()


# ------------------------------------------------------------------ the whole file


@dataclass(frozen=True)
class Strategy:
    """A team file with everything it extends merged in, in the order the compiler needs."""

    path: str
    team: str = ""
    description: str = ""
    params: Mapping[str, Param] = field(default_factory=dict)
    lets: Mapping[str, Let] = field(default_factory=dict)  # in definition order
    functions: Mapping[str, LetFunction] = field(default_factory=dict)
    broadcast: tuple[Ref, ...] = ()
    memory: float = 0.5
    behaviours: Mapping[str, Behaviour] = field(default_factory=dict)
    roles: Mapping[str, Behaviour] = field(default_factory=dict)
    assign: tuple[AssignStep, ...] = ()
    assign_span: Span | None = None  # the `assign` key of the file that gave the steps
    sources: Mapping[str, str] = field(default_factory=dict)  # file -> its text
    files: tuple[str, ...] = ()  # every file read, bases first
    is_base: bool = False  # a file without `team:`: parts for other files to extend
    # a section that seems misspelt (`rolse:` for `roles`) -> the names written under it: the
    # checker does not report them missing again (one mistake, one diagnostic)
    misspelt: Mapping[str, frozenset[str]] = field(default_factory=dict)

    @property
    def learn_step(self) -> LearnStep | None:
        """The `learn` step, when the assignment ends with one."""
        last = self.assign[-1] if self.assign else None
        return last if isinstance(last, LearnStep) else None

    def formulas(self) -> Iterator[Formula]:
        for let in self.lets.values():
            yield let.formula
        for function in self.functions.values():
            yield function.formula
        for b in [*self.behaviours.values(), *self.roles.values()]:
            yield from b.formulas()
        for step in self.assign:
            yield from step.formulas()
