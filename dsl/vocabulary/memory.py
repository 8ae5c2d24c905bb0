"""Roles and memory: the role a robot holds and its teammates claim, and formulas remembered
from step to step.

`role` and `it.role` are what each robot claimed at its last step (the team's broadcasts carry
every robot's claim); a role's name written in a formula is that role. The memory functions
keep one value per robot from one step to the next: the compiler computes each one's formula
every step, whatever the branch taken, so "last step" always means the step before.
"""

from __future__ import annotations

import math

from .registry import BOOLEAN, NUMBER, ROLE, VECTOR, Source, constant, functions_of, p, value

function = functions_of("Roles and memory")

value(
    "role",
    ROLE,
    None,
    Source("state", "current"),
    "The role I gave myself at my last step (the one this step's assignment starts from); "
    "compare it with a role's name: `role == attacker`. A teammate's is `it.role`, as it "
    "claimed it in its last broadcast (no role when it is unheard).",
)
value(
    "role_time",
    NUMBER,
    "s",
    Source("state", "role_time"),
    "Seconds I have held `role` without a break, up to my last step.",
)
value(
    "marked",
    VECTOR,
    "m",
    Source("state", "marked"),
    "Vector to the robot a `match` assign step matched me to this step (me, the zero vector, "
    "when none did).",
)
value(
    "marked_player",
    NUMBER,
    None,
    Source("state", "marked_player"),
    "The player number of the robot `marked` points to, or -1.",
)
value("inf", NUMBER, None, constant(math.inf), "Infinity: larger than every number.")

function(
    "role_number",
    [p("role", ROLE)],
    NUMBER,
    None,
    "A role's place in the `roles` section, from 0: a number for learned states.",
    float,
)
function(
    "prev",
    [p("value", "number|vector|boolean")],
    "same",
    "same",
    "The value `value` had at my last step (its value now, at the first step).",
    memory="prev",
)
function(
    "held_for",
    [p("condition", BOOLEAN)],
    NUMBER,
    "s",
    "Seconds `condition` has held without a break, up to now: 0 at the step it becomes true "
    "and whenever it is false.",
    memory="held_for",
)
function(
    "since",
    [p("condition", BOOLEAN)],
    NUMBER,
    "s",
    "Seconds since `condition` last held: 0 while it holds, inf if it never has.",
    memory="since",
)
