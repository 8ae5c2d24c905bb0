"""The built-in values: what a robot senses, knows of itself, and the rules' constants."""

from __future__ import annotations

import math

from .registry import BOOLEAN, NUMBER, ROBOTS, VECTOR, Source, constant, percept, rule, value

value("ball", VECTOR, "m", percept("ball_z"), "Vector from me to the ball's centre (noisy).")
value(
    "me",
    VECTOR,
    "m",
    constant(0j),
    "The zero vector: where I am, as every other point is measured from me.",
)
value("own_goal", VECTOR, "m", percept("own_goal_z"), "Vector to the centre of the goal I defend.")
value("opp_goal", VECTOR, "m", percept("opp_goal_z"), "Vector to the centre of the goal I attack.")
value(
    "position",
    VECTOR,
    "m",
    percept("position_z"),
    "My absolute position on the field "
    "(the only absolute vector; origin at the centre spot, +x east, +y north).",
)
value("heading", NUMBER, "rad", percept("heading"), "My heading, counter-clockwise from east.")
value(
    "teammates",
    ROBOTS,
    "m",
    Source("set", "teammates_z", players="teammate_players"),
    "My teammates (not me), by player number.",
)
value(
    "opponents",
    ROBOTS,
    "m",
    Source("set", "opponents_z", players="range"),
    "The opponents, by player number.",
)
value(
    "others",
    ROBOTS,
    "m",
    Source("set", "others", parts=("teammates", "opponents")),
    "Every robot but me: teammates, then opponents.",
)
value("time", NUMBER, "s", percept("time"), "Seconds since the start of the match.")
value("player", NUMBER, None, percept("player", "float"), "My player number, 0 (goalie slot) to 4.")
value("can_kick", BOOLEAN, None, percept("can_kick"), "True when the ball is in my kick spot.")
value(
    "just_scored",
    NUMBER,
    None,
    percept("just_scored", "float"),
    "+1 the step after we scored, -1 after they scored, else 0.",
)
value("goals_for", NUMBER, None, percept("goals_for", "float"), "Goals my team has scored.")
value(
    "goals_against",
    NUMBER,
    None,
    percept("goals_against", "float"),
    "Goals scored against my team.",
)
value(
    "attack",
    NUMBER,
    None,
    Source("context", "attack"),
    "+1 when I attack east (west team), -1 "
    "otherwise: multiply an x by it to write side-independent formulas.",
)
value("pi", NUMBER, "rad", constant(math.pi), "π.")
value("robot_radius", NUMBER, "m", rule("robot_radius"), "Robot radius (0.06 m).")
value("ball_radius", NUMBER, "m", rule("ball_radius"), "Ball radius (0.02 m).")
value("field_length", NUMBER, "m", rule("field_length"), "Field length, goal line to goal line.")
value("field_width", NUMBER, "m", rule("field_width"), "Field width, wall to wall.")
value("goal_width", NUMBER, "m", rule("goal_width"), "Width of a goal mouth.")
value("top_speed", NUMBER, "m/s", rule("robot_speed"), "Top robot speed (m/s).")
value("turn_rate", NUMBER, "rad/s", rule("robot_turn_rate"), "Top turning rate (rad/s).")
value("kick_speed", NUMBER, "m/s", rule("kick_speed"), "Speed of a kicked ball (m/s).")
