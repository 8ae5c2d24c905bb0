"""What one robot's compiled controller remembers from step to step."""

from __future__ import annotations

from typing import Any

from .records import Encoded


class RobotState:
    """A robot's memory: what it heard and when, each assign step's last winners, its role."""

    __slots__ = (
        "heard",
        "step",
        "memory_steps",
        "role",
        "winners",
        "current",
        "marked",
        "sent",
        "since",
        "slots",
        "learn",
        "why",
        "branch",
    )

    def __init__(self, memory_steps: int, role: int = 0):
        self.heard: dict[
            int, tuple[int, dict[str, Any]]
        ] = {}  # player -> (step heard, its message)
        self.step = 0
        self.memory_steps = memory_steps
        self.role = role  # the role, when the assignment is fixed by player number
        # each ranked assign step's claimers, as heard this step (runtime/auction._claims)
        self.winners: dict[int, tuple[Any, ...]] = {}
        self.current = role  # the role chosen at the last step
        self.marked = -1  # the robot a `match` step matched me to at the last step
        self.sent: dict[str, Any] = {}  # what I broadcast at the last step (the team heard it)
        self.since = 0  # the step at which I took my current role
        self.slots: list[Any] = []  # memory formulas' values: prev, held_for, since
        self.learn: Any = None  # a `learn` step: this robot's RobotLearner
        # traced only: what each ranked assign step decided, and where the command came from
        self.why: list[Encoded] = []
        self.branch = -1

    def snapshot(self, learn: Any = None) -> RobotState:
        """A copy whose step does not change this state (what it heard, its memory, its
        claims...), with `learn` in place of its learn step's robot."""
        copy = RobotState(self.memory_steps, self.role)
        for name in self.__slots__:
            value = getattr(self, name)
            if isinstance(value, dict | list):
                value = value.copy()
            setattr(copy, name, value)
        copy.learn = learn
        return copy
