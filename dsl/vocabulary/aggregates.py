"""Aggregates over robot sets: the per-robot argument is evaluated for each robot, with `it`.

The compiler writes each out as a plain loop (`aggregate` says which kind), so they have no
implementation to call.
"""

from __future__ import annotations

from .registry import BOOLEAN, NUMBER, ROBOTS, VECTOR, functions_of, p

function = functions_of("Aggregates over robot sets")

N, V, B, R = NUMBER, VECTOR, BOOLEAN, ROBOTS
function(
    "count",
    [p("robots", R), p("where", B, "true", per_robot=True)],
    N,
    None,
    "How many robots of the set satisfy `where` (all, by default).",
    aggregate="count",
)
function(
    "any",
    [p("robots", R), p("where", B, per_robot=True)],
    B,
    None,
    "True when some robot of the set satisfies `where`.",
    aggregate="any",
)
function(
    "all",
    [p("robots", R), p("where", B, per_robot=True)],
    B,
    None,
    "True when every robot of the set satisfies `where` (true for an empty set).",
    aggregate="all",
)
function(
    "min_of",
    [p("robots", R), p("value", N, per_robot=True)],
    N,
    "per_robot",
    "Smallest `value` over the set (inf when empty).",
    aggregate="min",
)
function(
    "max_of",
    [p("robots", R), p("value", N, per_robot=True)],
    N,
    "per_robot",
    "Largest `value` over the set (-inf when empty).",
    aggregate="max",
)
function(
    "lowest_of",
    [p("robots", R), p("value", N, per_robot=True)],
    V,
    "m",
    "The robot of the set with the smallest `value` (an argmin), as a vector; zero if the set "
    "is empty. With `it.cost`, the teammate with the best bid.",
    aggregate="argmin",
)
function(
    "highest_of",
    [p("robots", R), p("value", N, per_robot=True)],
    V,
    "m",
    "The robot of the set with the largest `value` (an argmax), as a vector.",
    aggregate="argmax",
)
function(
    "sum_of",
    [p("robots", R), p("value", "number|vector", per_robot=True)],
    "same",
    "per_robot",
    "Sum of `value` over the set: numbers, or vectors (fields).",
    aggregate="sum",
)
