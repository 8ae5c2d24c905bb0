"""The auction: each robot runs the team's assign steps over its own view of the team.

`assign` is the Python reference of the native kernel of the same name (`dsl/_kernels.c`),
which gives the same result for the auctions it handles and hands any other to this code. The
interface both take: the team's `Plan` (one `PlanStep` per assign step, built once when the
strategy is compiled) and, on every call, a flat tuple of `VALUES_PER_STEP` values per step,
worked out by the compiled code from this robot's view: (its key, the `below` threshold, the
`hysteresis` margin, the `fallback` point).
"""

from __future__ import annotations

import itertools
from collections.abc import Collection, Iterable, Sequence
from typing import Any, NamedTuple

from teamplay.util.numbers import milli

from ..native import native, provide
from ..vocabulary import INF
from ..vocabulary.numbers import length
from .records import FIELDS, Encoded, MatchRecord, OptimalRecord, RankedRecord, encoded
from .state import RobotState

BIG = 1e12  # an unknown (inf) cost in a team-profit sum: never chosen over a known one
VALUES_PER_STEP = 4  # key, below, margin, fallback point
LEARN = -1  # the role of the robots a final `rest` step hands to a `learn` step


class PlanStep(NamedTuple):
    """One assign step as the auction runs it.

    kind "players" gives `role` to the player numbers in `players`; "rest" to everyone left;
    "keys" to the `winners` free robots with the lowest keys below `below`, each key the robot's
    value of the broadcast `heard` (a let, or a `closest` step's own distance), or (`heard`
    None) its sensed distance to the step's point; "optimal" gives `roles` together, each
    ranked by a broadcast cost let in `costs`; "match" gives `role` to up to `winners` robots,
    each matched to a distinct robot of a set, by the least total of the distances each robot
    broadcast (`heard`) to each target's point.
    """

    kind: str
    role: int = 0
    players: tuple[int, ...] = ()
    winners: int = 1
    heard: str | None = None
    fallback: bool = False
    roles: tuple[int, ...] = ()
    costs: tuple[str, ...] = ()


Plan = tuple[PlanStep, ...]
# (me, my teammates, everyone, my state, my teammates' vectors), as one auction sees them
Context = tuple[int, Sequence[int], Sequence[int], Any, Sequence[complex]]


def _heard(state: RobotState, player: int, name: str) -> Any:
    """A teammate's last broadcast value, or inf when it is unknown or older than `memory`."""
    entry = state.heard.get(player)
    if entry is None or state.step - entry[0] > state.memory_steps:
        return INF
    return entry[1].get(name, INF)


def _listen(state: RobotState, percept: Any, inbox: dict[int, Any]) -> None:
    step = state.step = percept.step
    heard = state.heard
    for player, message in inbox.items():
        heard[player] = (step, message)


CLAIM = "@role"  # the key of a robot's broadcast that says which role it gave itself
MARK = "@mark"  # and, given by a `match` step, which robot it was matched to


def _claims(
    state: RobotState, me: int, mates: Sequence[int], steps: Sequence[tuple[int, Any, str]]
) -> dict[int, tuple[Any, ...]]:
    """What the team claims, as this robot heard it: for each `(step index, role)` of `steps`,
    the robots that gave themselves that role at their last step (my own last role, and each
    teammate's `@role` as last heard within `memory`), in player order; for a "match" step the
    (robot, its target) pairs. This is whom a step's hysteresis favours (`memory` of `_assign`),
    so every robot that heard the same claims favours the same holders."""
    claim = {me: (state.current, state.marked)}
    now, memory_steps = state.step, state.memory_steps
    heard = state.heard
    for q in mates:
        entry = heard.get(q)
        if entry is not None and now - entry[0] <= memory_steps:
            message = entry[1]
            role = message.get(CLAIM) if type(message) is dict else None
            if role is not None:
                claim[q] = (role, message.get(MARK, -1))
    out: dict[int, tuple[Any, ...]] = {}
    for index, role, kind in steps:
        if kind == "match":
            out[index] = tuple(sorted((q, m) for q, (r, m) in claim.items() if r == role))
        elif kind == "optimal":
            out[index] = tuple(sorted((q, r) for q, (r, _) in claim.items() if r in role))
        else:
            out[index] = tuple(sorted(q for q, (r, _) in claim.items() if r == role))
    return out


def _holders(claimed: Iterable[int], free: set[int], count: int) -> tuple[int, ...]:
    """The claimers a step's hysteresis favours: the `count` lowest-numbered free ones (two
    robots claiming one role are resolved the same way by every robot that heard both)."""
    return tuple(q for q in claimed if q in free)[:count]


def _keys(
    heard: str | None, key: Any, mates: Sequence[int], state: Any, robots: Sequence[complex]
) -> list[Any]:
    """Every robot's key, aligned with [me, *mates]: mine and each teammate's as last heard
    of a broadcast let; or each robot's sensed distance to a point."""
    if heard is None:
        return [length(key), *(length(key - m) for m in robots)]
    return [key, *(_heard(state, q, heard) for q in mates)]


def _cheapest(
    keys: Sequence[float],
    everyone: Sequence[int],
    free: set[int],
    below: float,
    previous: tuple[int, ...],
    margin: float,
    me: int,
) -> tuple[tuple[int, ...], bool]:
    """(the free robot with the lowest key below `below`, or none; whether some free teammate's
    key is known). Last step's winners get `margin` off; ties go to the lower player number."""
    best_q, best_k, known = None, 0.0, False
    for k, q in zip(keys, everyone):
        if q in free:
            if not known and k != INF and q != me:
                known = True
            if k < below:
                if q in previous:
                    k -= margin
                if best_q is None or k < best_k or (k == best_k and q < best_q):
                    best_q, best_k = q, k
    return (() if best_q is None else (best_q,)), known


def _ranked(
    step: PlanStep,
    key: Any,
    below: float,
    margin: float,
    fallback: Any,
    context: Context,
    free: set[int],
    previous: tuple[int, ...],
) -> tuple[tuple[int, ...], list[Any], bool]:
    """The winners of a "keys" step, the keys they were ranked by, and whether those were
    sensed distances to the fallback point (no free teammate heard)."""
    me, mates, everyone, state, robots = context
    keys = _keys(step.heard, key, mates, state, robots)
    if step.winners == 1:  # the common case: the one cheapest, ties to the lower number
        winners, known = _cheapest(keys, everyone, free, below, previous, margin, me)
        if not known and step.fallback:  # I hear no free teammate: my radio is out,
            keys = _keys(None, fallback, mates, state, robots)  # decide by what I sense
            winners, _ = _cheapest(keys, everyone, free, below, previous, margin, me)
            return winners, keys, True
        return winners, keys, False
    sensed = False
    if step.fallback:
        for k, q in zip(keys, everyone):
            if k != INF and q != me and q in free:
                break
        else:  # as above
            keys = _keys(None, fallback, mates, state, robots)
            sensed = True
    ranked = sorted(
        (k - margin if q in previous else k, q)
        for k, q in zip(keys, everyone)
        if q in free and k < below
    )
    return tuple(q for _, q in ranked[: step.winners]), keys, sensed


def _why_keys(
    index: int,
    winners: tuple[int, ...],
    keys: Sequence[float],
    everyone: Sequence[int],
    free: set[int],
    below: float,
    previous: tuple[int, ...],
    margin: float,
    sensed: bool,
) -> Encoded:
    """What a "keys" step decided, as the trace records it (a `RankedRecord`). Keys are the
    ranked ones (a last winner's with the margin off), in thousandths (`milli`: None for
    inf)."""
    adjusted = {
        q: (k - margin if q in previous else k)
        for k, q in zip(keys, everyone)
        if q in free and k < below
    }
    rivals = sorted((k, q) for q, k in adjusted.items() if q not in winners)
    rival, rival_key = (rivals[0][1], rivals[0][0]) if rivals else (-1, INF)
    return encoded(
        RankedRecord,
        (
            index,
            tuple(winners),
            tuple(milli(adjusted[q]) for q in winners),
            rival,
            milli(rival_key),
            milli(keys[0]),
            tuple(sorted(previous)),
            milli(margin),
            sensed,
        ),
    )


def _assign(
    me: int,
    mates: Sequence[int],
    plan: Plan,
    values: Sequence[Any],
    memory: dict[int, Any] | None = None,
    state: Any = None,
    robots: Sequence[complex] = (),
    why: list[Encoded] | None = None,
) -> int:
    """Ordered assignment over this robot's view of the team; returns the index of my role.

    Each step works over the robots not yet assigned (see `PlanStep`); a robot whose key is
    unknown (inf: unheard, perhaps failed) cannot win, and when no free teammate's key is known
    a step with a fallback ranks by sensed distance to the fallback point instead. Ties go to
    the lower player number. `memory` holds, per step, the robots that claimed its role last
    step (`_claims`): the lowest-numbered free ones get the step's margin off (hysteresis). A
    robot that no step assigns takes the last step's role. A "match" step sets `state.marked`
    (the player matched to me, or -1). `why`, a list, receives what each ranked step decided
    (a `RankedRecord`, `OptimalRecord` or `MatchRecord` of `runtime/records.py`, as the trace
    holds it): the decision trace.
    """
    everyone = (me, *mates)
    context = (me, mates, everyone, state, robots)
    free = set(everyone)
    mine = None
    last = 0
    for index, step in enumerate(plan):
        if not free:
            break
        key, below, margin, fallback = values[
            VALUES_PER_STEP * index : VALUES_PER_STEP * (index + 1)
        ]
        if step.kind == "optimal":
            chosen = _optimal_step(step, index, key, margin, context, free, memory, why)
            if me in chosen and mine is None:
                mine = chosen[me]
            free.difference_update(chosen)
            last = step.roles[-1]
            continue
        last = step.role
        if step.kind == "match":
            winners, marks = _match(step, key, margin, fallback, context, free, memory, index)
            if why is not None:
                pairs = tuple((q, marks[q]) for q in winners)
                why.append(encoded(MatchRecord, (index, pairs, tuple(milli(k) for k in key))))
            if me in winners and mine is None:
                mine = step.role
                if state is not None:
                    state.marked = marks[me]
            free.difference_update(winners)
            continue
        if step.kind == "rest":  # everyone left
            if mine is None and me in free:
                mine = step.role
            free.clear()
            continue
        if step.kind == "players":
            winners = tuple(filter(free.__contains__, step.players))
        else:
            previous: tuple[int, ...] = ()
            if memory is not None and margin:
                previous = _holders(memory.get(index, ()), free, step.winners)
            winners, keys, sensed = _ranked(
                step, key, below, margin, fallback, context, free, previous
            )
            if why is not None:
                why.append(
                    _why_keys(index, winners, keys, everyone, free, below, previous, margin, sensed)
                )
        if me in winners and mine is None:
            mine = step.role
        free.difference_update(winners)
    return last if mine is None else mine


def _optimal_step(
    step: PlanStep,
    index: int,
    key: Any,
    margin: float,
    context: tuple[int, Sequence[int], tuple[int, ...], Any, Sequence[complex]],
    free: set[int],
    memory: dict[int, Any] | None,
    why: list[Encoded] | None,
) -> dict[int, int]:
    """An "optimal" step of `_assign`: robot -> role index, for the robots it assigns."""
    _, mates, everyone, state, robots = context
    costs = [
        _keys(name, mine_value, mates, state, robots) for name, mine_value in zip(step.costs, key)
    ]
    claimed = memory.get(index, ()) if memory is not None and margin else ()
    held = _held_pairs(claimed, free)
    chosen = _optimal(step.roles, costs, everyone, free, held, margin)
    if why is not None:
        given = tuple((chosen[q], q) for q in sorted(chosen))
        costed = tuple(milli(c[0]) for c in costs)
        why.append(encoded(OptimalRecord, (index, given, costed)))
    return chosen


def _held_pairs(claimed: Iterable[tuple[int, int]], free: set[int]) -> set[tuple[int, int]]:
    """The (robot, role) pairs an "optimal" step's hysteresis favours: for each role, its
    lowest-numbered free claimer."""
    taken: dict[int, int] = {}
    for q, role in claimed:
        if q in free and role not in taken:
            taken[role] = q
    return {(q, role) for role, q in taken.items()}


def _optimal(
    roles: Sequence[int],
    costs: Sequence[Sequence[float]],
    everyone: Sequence[int],
    free: set[int],
    held: Collection[tuple[int, int]] = (),
    margin: float = 0.0,
) -> dict[int, int]:
    """The injective roles-to-robots assignment of least total cost (the paper's team profit);
    the `held` (robot, role) pairs cost `margin` less."""
    position = {q: i for i, q in enumerate(everyone)}
    robots = sorted(free)
    size = min(len(roles), len(robots))
    best: tuple[int, ...] = ()
    best_cost = INF
    for chosen in itertools.permutations(robots, size):
        total = 0.0
        for r, q in enumerate(chosen):
            cost = costs[r][position[q]]
            cost = cost if cost < BIG else BIG
            if (q, roles[r]) in held:
                cost -= margin
            total += cost
        if total < best_cost:
            best, best_cost = chosen, total
    return {q: roles[r] for r, q in enumerate(best)}


def _match(
    step: PlanStep,
    row: tuple[float, ...],
    margin: float,
    points: Sequence[complex | None],
    context: Context,
    free: set[int],
    memory: dict[int, Any] | None,
    index: int,
) -> tuple[tuple[int, ...], dict[int, int]]:
    """A "match" step: up to `step.winners` free robots, each matched to a distinct target,
    for the least total distance. `row` is my distance to each target's point (inf: not a
    target), as I broadcast it under `step.heard`; a teammate's row is its broadcast one, or,
    unheard, its distances to `points` as I sense them. Claimed pairs cost `margin` less.
    Returns the winners (in player order) and each one's target (a player number)."""
    me, mates, everyone, state, robots = context
    rows = {me: row}
    for q, where in zip(mates, robots):
        heard = _heard(state, q, step.heard) if state is not None and step.heard else INF
        if type(heard) is tuple:
            rows[q] = heard
        else:
            rows[q] = tuple(INF if p is None else length(p - where) for p in points)
    targets = [t for t in range(len(row)) if any(rows[q][t] < INF for q in free if q in rows)]
    claimed = set(memory.get(index, ())) if memory is not None and margin else set()
    held = {(q, t) for q, t in claimed if q in free}
    robots_free = sorted(q for q in free if q in rows)
    size = min(step.winners, len(robots_free), len(targets))
    best: tuple[int, ...] = ()
    best_pairs: tuple[int, ...] = ()
    best_cost = INF
    for chosen in itertools.combinations(robots_free, size):
        for aimed in itertools.permutations(targets, size):
            total = 0.0
            for q, t in zip(chosen, aimed):
                cost = rows[q][t]
                if cost >= INF:
                    break
                total += cost - margin if (q, t) in held else cost
            else:
                if total < best_cost:
                    best, best_pairs, best_cost = chosen, aimed, total
    marks = dict(zip(best, best_pairs))
    return best, marks


def static_values(plan: Plan) -> tuple[Any, ...]:
    """The values of a plan whose steps are all `players` and `rest`: none are needed."""
    return (None, INF, 0.0, None) * len(plan)


provide("ranked_record", FIELDS[RankedRecord])  # the C twin writes its decisions so
claims = native("claims", _claims)
heard = native("heard", _heard)
listen = native("listen", _listen)
assign = native("assign", _assign)
