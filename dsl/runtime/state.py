"""What one robot's compiled controller remembers from step to step."""

from __future__ import annotations

from typing import Any


class RobotState:
    """A robot's memory: what it heard and when, each assign step's last winners, its role."""

    __slots__ = (
        "heard",
        "step",
        "memory_steps",
        "role",
        "winners",
        "current",
        "learn",
        "why",
        "branch",
    )

    def __init__(self, memory_steps: int, role: int = 0):
        self.heard: dict[int, tuple[int, dict]] = {}  # player -> (step heard, its message)
        self.step = 0
        self.memory_steps = memory_steps
        self.role = role  # the role, when the assignment is fixed by player number
        self.winners: dict[int, tuple[int, ...]] = {}  # each assign step's last winners
        self.current = role  # the role chosen at the last step
        self.learn: Any = None  # a `learn` step: this robot's RobotLearner
        # traced only: what each ranked assign step decided, and where the command came from
        self.why: list[tuple] = []
        self.branch = -1
