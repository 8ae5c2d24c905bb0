"""A strategy file made playable: the engine's `Team` protocol, one controller per robot.

A team with a `learn` step also holds its learner: the trained model it loads from the step's
`model` file (or `model=`, another file) the first time it plays, or the learner a trainer
gives it. `training` makes its robots explore and learn; otherwise they play the learned
values greedily and change nothing.
"""

from __future__ import annotations

import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from teamplay.engine.protocol import Command, Inbox, Percept
from teamplay.engine.rules import Rules
from teamplay.learn.qlambda import QLambda, Settings
from teamplay.learn.tiles import Feature
from teamplay.util.errors import CompileError, ModelError, Place, StrategyRuntimeError

from .check.kinds import Checked
from .check.learn import model_misfit, state_features
from .compile import Compiled, Generator, compile_step, source
from .kinds.base import kind_of
from .runtime.learner import RobotLearner, probe
from .runtime.records import Encoded, StepRecord, decoded
from .runtime.state import RobotState
from .shipped import strategies_folder
from .strategy import LearnStep, PlayerStep


class Explanation(NamedTuple):
    """A robot's decision at one step, as the trace records it (docs/engine.md)."""

    role: int  # index into the team's roles: the role it gave itself
    why: list[Encoded]  # what each ranked assign step decided, in plan order
    branch: int  # index into the compiled branches the command came from (-1: none)
    values: tuple[float, ...]  # the learned action values of the last `learn` decision, or ()

    def records(self) -> tuple[StepRecord, ...]:
        """`why` as typed records."""
        return tuple(decoded(entry) for entry in self.why)


def shown(path: str) -> str:
    """A file's name as a reader wants it: relative to the working folder when inside it, and
    `strategies/...` for a shipped file."""
    full = Path(path).resolve()
    for base, prefix in ((Path.cwd(), ""), (strategies_folder().resolve(), "strategies/")):
        if full.is_relative_to(base):
            return prefix + str(full.relative_to(base))
    return path


class CompiledController:
    """One robot's controller: the compiled step function and that robot's memory.

    `tracing(True)` switches it to the traced function, and `explain()` then says what it
    decided at its last step (the engine records it in replays)."""

    __slots__ = ("_fn", "_state", "_attack", "_lines", "_roles", "_traced")

    def __init__(
        self,
        compiled: Compiled,
        memory_steps: int,
        attack: float,
        roles: tuple[str, ...],
        role: int = 0,
        traced: Callable[[], Compiled] | None = None,
    ):
        self._fn = compiled.step
        self._lines = compiled.lines
        self._state = RobotState(memory_steps, role)
        self._state.slots = [None] * compiled.slots
        self._attack = attack
        self._roles = roles
        self._traced = traced

    @property
    def role(self) -> str:
        """The role this robot gave itself at its last step."""
        role: str = self._roles[self._state.current]
        return role

    def tracing(self, on: bool) -> None:
        """Record decisions from now on (a slower step function with the same commands)."""
        if on and self._traced is not None:
            compiled = self._traced()
            self._fn, self._lines = compiled.step, compiled.lines
            if self._state.learn is not None:
                self._state.learn.tracing = True

    def explain(self) -> Explanation:
        """What this robot decided at its last step (the engine records it in replays)."""
        state = self._state
        learned = state.learn.values if state.learn is not None else ()
        return Explanation(state.current, state.why, state.branch, learned)

    def step(self, percept: Percept, inbox: Inbox) -> Command:
        try:
            command: Command = self._fn(percept, inbox, self._state, self._attack)
            return command
        except Exception as exc:
            raise StrategyRuntimeError(_where(exc, self._lines)) from exc

    @property
    def learner(self) -> RobotLearner | None:
        """This robot's part of the team's `learn` step (None without one)."""
        learner: RobotLearner | None = self._state.learn
        return learner

    def upcoming(
        self, percept: Percept, inbox: Inbox
    ) -> tuple[tuple[float, ...], float, bool] | None:
        """(state vector, shaping reward, whether it begins an episode) of the decision its
        `learn` step would make at a step with this percept and inbox, or None when it would
        make none; nothing of the robot changes (the step is played on a copy of its
        memory)."""
        if self._state.learn is None or not self._state.learn.may_decide(percept.step):
            return None
        copy, decision = probe(self._state.learn)
        try:
            self._fn(percept, inbox, self._state.snapshot(copy), self._attack)
        except Exception as exc:
            raise StrategyRuntimeError(_where(exc, self._lines)) from exc
        if decision.state is None:
            return None
        return decision.state, decision.shaping, decision.starts


def _where(exc: Exception, lines: tuple[tuple[str, int], ...]) -> str:
    """`file:line: error` of the formula that failed, from the generated line numbers."""
    place = None
    for frame, lineno in traceback.walk_tb(exc.__traceback__):
        if frame.f_code.co_name == "step" and 0 < lineno < len(lines):
            place = lines[lineno]
    text = f"{type(exc).__name__}: {exc}"
    return f"{place[0]}:{place[1]}: {text}" if place else text


class CompiledTeam:
    """A checked strategy, compiled once per set of rules it plays under."""

    def __init__(self, checked: Checked, model: str | Path | None = None):
        if not checked.ok:
            raise CompileError(f"{checked.strategy.path} has errors; run `teamplay lint` on it")
        if checked.strategy.is_base:
            raise CompileError(
                f"{checked.strategy.path} is a base file (no `team:`): extend it "
                "from a team file to play it"
            )
        self.checked = checked
        self.name = checked.strategy.team
        self.path = checked.strategy.path
        self.learn_step: LearnStep | None = checked.strategy.learn_step
        if model is not None and self.learn_step is None:
            raise CompileError(f"{self.path} has no `learn` step, so it takes no model file")
        self.model = Path(model) if model is not None else None
        self.learner: QLambda | None = None
        self.training = False
        self._compiled: dict[tuple[Rules, bool], Compiled] = {}

    # -------------------------------------------------------------- learning

    def _learn(self) -> LearnStep:
        if self.learn_step is None:
            raise CompileError(f"{self.path} has no `learn` step")
        return self.learn_step

    @property
    def model_path(self) -> Path | None:
        """The model file this team plays with: `model=` if given, else the step's `model`."""
        if self.model is not None or self.learn_step is None:
            return self.model
        if self.learn_step.model is None:
            return None
        return Path(self.learn_step.span.path).parent / self.learn_step.model

    def features(self, rules: Rules) -> list[Feature]:
        """The state vector's features, `each` entries expanded for this team size."""
        return state_features(self._learn(), rules.team_size)

    def settings(self) -> Settings:
        return Settings(**self._learn().settings())  # type: ignore[arg-type]

    def new_learner(self, rules: Rules | None = None) -> QLambda:
        """An untrained learner for this team's `learn` step (all values 0)."""
        rules = rules or Rules()
        return QLambda(self.settings(), len(self._learn().actions), self.features(rules))

    def misfit(self, learner: QLambda, rules: Rules) -> str | None:
        """Why a learner does not fit this team's `learn` step under `rules` (None if it does)."""
        problem = model_misfit(self._learn(), learner, rules.team_size)
        return None if problem is None else f"this model does not fit {self.path}: {problem}"

    def _learner_for(self, rules: Rules) -> QLambda:
        if self.learner is None:
            step = self._learn()
            path = self.model_path
            if path is None:
                raise CompileError(
                    f"{self.path}: the `learn` step names no `model` file to play with; "
                    f"train one with `teamplay train {self.path} --against TEAM --out MODEL`",
                    step.span.place,
                )
            if not path.exists():
                raise CompileError(
                    f"no trained model at {path}; train one with "
                    f"`teamplay train {self.path} --against TEAM --out {path}`",
                    (step.model_span or step.span).place,
                )
            learner = QLambda.load(path)
            misfit = self.misfit(learner, rules)
            if misfit is not None:
                raise ModelError(f"{misfit}; train it again", Place(str(path)))
            self.learner = learner
        return self.learner

    # -------------------------------------------------------------- playing

    def compiled(self, rules: Rules, trace: bool = False) -> Compiled:
        found = self._compiled.get((rules, trace))
        if found is None:
            found = compile_step(self.checked, rules, self.path, trace=trace)
            self._compiled[(rules, trace)] = found
        return found

    def describe(self, rules: Rules) -> dict[str, Any]:
        """What a reader of this team's decision trace needs (the replay's header holds it):
        its roles, its assign steps, the branches a command can come from, its learn step."""
        steps = []
        for step in self.checked.strategy.assign:
            kind = kind_of(step)
            entry: dict[str, Any] = {"kind": kind.name, "roles": [r.name for r in kind.roles(step)]}
            entry["at"] = f"{shown(step.span.path)}:{step.span.line}"
            if kind.describe is not None:
                entry.update(kind.describe(step, rules))
            steps.append(entry)
        branches = [
            [b.path, shown(b.file), b.line] for b in self.compiled(rules, trace=True).branches
        ]
        learn = self.learn_step
        return {
            "team": self.name,
            "file": shown(self.path),
            "roles": list(self.checked.strategy.roles),
            "steps": steps,
            "branches": branches,
            "learn": None if learn is None else [a.name for a in learn.actions],
            "broadcast": [b.name for b in self.checked.strategy.broadcast],
        }

    def controllers(
        self, side: str, rules: Rules, rng: np.random.Generator
    ) -> list[CompiledController]:
        for step in self.checked.strategy.assign:
            missing = (
                [q for q in step.players if q >= rules.team_size]
                if isinstance(step, PlayerStep)
                else []
            )
            if missing:
                assert isinstance(step, PlayerStep)
                raise CompileError(
                    f"the strategy gives `{step.role.name}` to player {missing[0]}, but these "
                    f"rules field {rules.team_size} robots a side (players 0 to "
                    f"{rules.team_size - 1})",
                    step.players_span.place,
                )
        compiled = self.compiled(rules)
        memory_steps = round(self.checked.strategy.memory / rules.step)
        attack = 1.0 if side == "west" else -1.0
        roles = tuple(self.checked.strategy.roles)
        learner = self._learner_for(rules) if self.learn_step is not None else None
        generator = Generator(self.checked, rules)
        out = []
        for player in range(rules.team_size):
            role = generator.static_role(player, rules.team_size) if compiled.static else 0
            controller = CompiledController(
                compiled, memory_steps, attack, roles, role, lambda: self.compiled(rules, True)
            )
            if learner is not None:
                learn = self._learn()
                agent = learner.agent(np.random.default_rng(rng.integers(2**63)), self.training)
                controller._state.learn = RobotLearner(
                    agent,
                    [roles.index(a.name) for a in learn.actions],
                    round(learn.every / rules.step),
                    learn.reward.goal_for,
                    learn.reward.goal_against,
                )
            out.append(controller)
        return out

    def source(self, rules: Rules | None = None) -> str:
        """The generated code, for reading (never executed)."""
        return source(self.checked, rules or Rules())


def let_function(
    team: CompiledTeam, rules: Rules | None = None, side: str | None = None
) -> Callable[..., dict[str, Any]]:
    """`values(percept, inbox=None) -> {let: value}`: every let of the team for one percept,
    from the side the percept says (`side` overrides it).

    For testing formulas (a user's pytest, the equivalence tests); vectors come back as complex.
    """
    rules = rules or Rules()
    compiled = compile_step(team.checked, rules, team.path, lets_only=True)
    fn = compiled.step
    state = RobotState(round(team.checked.strategy.memory / rules.step))
    state.slots = [None] * compiled.slots

    def values(percept: Percept, inbox: dict[int, Any] | None = None) -> dict[str, Any]:
        attack = 1.0 if (side or percept.side) == "west" else -1.0
        got: dict[str, Any] = fn(percept, inbox or {}, state, attack)
        return got

    return values
