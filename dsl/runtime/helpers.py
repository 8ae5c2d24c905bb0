"""Small functions the generated code calls that are not built-ins of the language."""

from __future__ import annotations

from typing import Any

from .state import RobotState


def clamp_index(value: float, top: int) -> int:
    """A `table` index: rounded down, clamped to the table, 0 for nan."""
    if value != value:
        return 0
    return 0 if value < 0 else top if value >= top else int(value)


def reward(value: Any, learner: Any) -> float:
    """A `shaping` reward: when it is learned from, a finite number or an error (a nan or
    infinite reward would make every learned value nan); otherwise it is not used."""
    number = float(value)
    if number - number != 0.0 and learner.agent.active and getattr(learner.agent, "learning", 1):
        raise ValueError(f"the `shaping` reward is {number}; a reward must be a finite number")
    return number


def recall(state: RobotState, slot: int, first: Any) -> Any:
    """`prev(value)`, read at the top of a step: the value kept at the last step (`first`, the
    type's zero, at the first step)."""
    kept = state.slots[slot]
    return first if kept is None else kept[0]


def keep(state: RobotState, slot: int, value: Any) -> None:
    """`prev(value)`, at the end of a step: this step's value, for the next."""
    state.slots[slot] = (value,)


def held_for(state: RobotState, slot: int, condition: Any, step: int, dt: float) -> float:
    """`held_for(condition)`: seconds it has held without a break (0 when false)."""
    slots = state.slots
    if not condition:
        slots[slot] = None
        return 0.0
    start: int | None = slots[slot]
    if start is None:
        slots[slot] = start = step
    return (step - start) * dt


def since(state: RobotState, slot: int, condition: Any, step: int, dt: float) -> float:
    """`since(condition)`: seconds since it last held (0 while it holds, inf if never)."""
    slots = state.slots
    if condition:
        slots[slot] = step
        return 0.0
    last: int | None = slots[slot]
    return float("inf") if last is None else (step - last) * dt


def marked(state: RobotState, opponents: Any) -> complex:
    """`marked`: the vector to the opponent a `match` step matched me to (0j: none)."""
    index = state.marked
    found: complex = opponents[index] if 0 <= index < len(opponents) else 0j
    return found
