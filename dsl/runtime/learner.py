"""A `learn` assignment step as one robot runs it: when to decide, what it earns, its role."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

from teamplay.learn.qlambda import Agent


class Decider(Protocol):
    """What a robot's learner asks of the one who decides: a Q(λ) `Agent`, or an outside
    policy standing in for it (the environment's `Steered`)."""

    active: bool
    learner: Any  # its action values are read for the trace

    def start(self, state: Any) -> int: ...

    def step(self, reward: float, state: Any) -> int | None: ...


class RobotLearner:
    """A `learn` assignment step as one robot runs it: when to decide, what it earns, its role.

    Robots of a team share the learner's weights; each has its own agent (traces). A decision
    is due every `every_steps`, at once when the robot comes back to the step (it was the
    attacker, say) or starts a new episode. A goal ends the episode of every robot whose episode
    is open, with `goal_for` or `goal_against` as the last reward; `shaping` is added at each
    decision.
    """

    __slots__ = (
        "agent",
        "actions",
        "every_steps",
        "goal_for",
        "goal_against",
        "role",
        "_last",
        "_seen",
        "tracing",
        "values",
    )

    def __init__(
        self,
        agent: Agent | Decider,
        actions: Sequence[int],
        every_steps: int,
        goal_for: float,
        goal_against: float,
    ):
        self.agent = agent
        self.actions = tuple(actions)  # action index -> role index
        self.every_steps = max(1, every_steps)
        self.goal_for = goal_for
        self.goal_against = goal_against
        self.role = self.actions[0]
        self._last = -(10**9)  # the step of the last decision
        self._seen = -(10**9)  # the last step this robot was covered by the learn step
        self.tracing = False  # keep each decision's action values (for the trace)
        self.values: tuple[float, ...] = ()  # those of the last decision, when tracing

    def goal(self, just_scored: int) -> None:
        if self.agent.active:
            self.agent.step(self.goal_for if just_scored > 0 else self.goal_against, None)

    def may_decide(self, step: int) -> bool:
        """Whether a decision could fall at `step` (if the step covers this robot then): False
        when it was covered at the step before and its last decision is still fresh."""
        return (
            self._seen != step - 1 or step - self._last >= self.every_steps or not self.agent.active
        )

    def due(self, step: int) -> bool:
        seen, self._seen = self._seen, step
        return seen != step - 1 or step - self._last >= self.every_steps or not self.agent.active

    def decide(self, step: int, state: tuple[float, ...], shaping: float) -> int:
        self._last = step
        agent = self.agent
        action = agent.step(shaping, state) if agent.active else agent.start(state)
        assert action is not None  # a decision is never the end of an episode
        if self.tracing:  # (after the decision, so that the tiles are numbered as ever)
            self.values = tuple(agent.learner.values(state))
        self.role = self.actions[action]
        return self.role


class Decision:
    """What a learn step would decide at a step, found without deciding (`RobotLearner.probe`)."""

    __slots__ = ("active", "state", "shaping", "starts")

    def __init__(self, active: bool):
        self.active = active
        self.state: tuple[float, ...] | None = None
        self.shaping = 0.0
        self.starts = False  # the decision begins an episode (the first, or after a goal)

    def start(self, state: Any) -> int:
        self.state, self.starts = tuple(state), True
        return 0

    def step(self, reward: float, state: Any) -> int | None:
        if state is None:  # (a goal: no decision)
            self.active = False
            return None
        self.state, self.shaping = tuple(state), reward
        return 0


def probe(learner: RobotLearner) -> tuple[RobotLearner, Decision]:
    """A copy of a robot's learn step that records its decision instead of making it."""
    decision = Decision(learner.agent.active)
    copy = RobotLearner(
        decision,  # type: ignore[arg-type]
        learner.actions,
        learner.every_steps,
        learner.goal_for,
        learner.goal_against,
    )
    copy.role, copy._last, copy._seen = learner.role, learner._last, learner._seen
    return copy, decision
