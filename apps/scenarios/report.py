"""What a scenario's outcome says to its author: for each failing seed, the expectation with
its file and line, when it failed (or the closest it came), the values involved, and where the
replay of the failing run is."""

from __future__ import annotations

import math
from typing import Any

from .run import Outcome, SeedOutcome, Verdict


def _value(value: Any, roles: tuple[str, ...]) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, complex):
        return f"({value.real:.3f}, {value.imag:.3f})"
    if isinstance(value, float):
        return "inf" if value == math.inf else "-inf" if value == -math.inf else f"{value:.3f}"
    if isinstance(value, int):  # a role
        return roles[value] if 0 <= value < len(roles) else str(value)
    if value is None:
        return "none"
    return str(value)


def _values(verdict: Verdict, roles: tuple[str, ...]) -> str:
    seen: dict[str, str] = {}
    for text, value in verdict.values:
        if text not in seen and text not in roles and text not in ("inf", "pi"):
            seen[text] = _value(value, roles)
    return ", ".join(f"{k} = {v}" for k, v in seen.items())


def _verdict(verdict: Verdict, roles: tuple[str, ...]) -> str:
    e = verdict.expectation
    where = f"{e.formula.span.path}:{e.formula.span.line}"
    head = f"{where}: expected {e.describe()}"
    if e.kind == "eventually":
        when = f"it never held in {e.within:g} s" if e.within is not None else "it never held"
        detail = f"; the closest it came was at {verdict.best_at:.2f} s"
    elif e.kind == "at_end":
        when, detail = f"it did not hold at the end ({verdict.at or 0:.2f} s)", ""
    else:
        word = "stopped holding" if e.kind == "always" else "held"
        when, detail = f"it {word} at {verdict.at or 0:.2f} s", ""
    values = _values(verdict, roles)
    return f"{head}\n    {when}{detail}" + (f": {values}" if values else "")


def seed_report(outcome: Outcome, seed: SeedOutcome) -> str:
    lines = [f"seed {seed.seed} (score {seed.goals[0]}:{seed.goals[1]}):"]
    for verdict in seed.verdicts:
        if not verdict.held:
            lines.append("  " + _verdict(verdict, outcome.scenario.roles).replace("\n", "\n  "))
    if seed.replay:
        lines.append(f"  replay: {seed.replay}" + (f" (viewer: {seed.page})" if seed.page else ""))
    return "\n".join(lines)


def report(outcome: Outcome) -> str:
    """The failure message of a scenario (empty when it passed)."""
    s = outcome.scenario
    failed = [seed for seed in outcome.seeds if not seed.passed]
    if outcome.passed and not failed:
        return ""
    head = f"{s.path}:{s.line}: scenario {s.name!r}"
    if s.rate < 1 or len(outcome.seeds) > 1:
        passing = [str(x.seed) for x in outcome.seeds if x.passed]
        head += (
            f": passed in {outcome.rate:.0%} of {len(outcome.seeds)} seeds "
            f"(needs {s.rate:.0%}; passed: {', '.join(passing) or 'none'})"
        )
    body = [seed_report(outcome, seed) for seed in failed[:3]]
    if len(failed) > 3:
        body.append(f"(and {len(failed) - 3} more failing seeds)")
    return "\n".join([head, *body]) if not outcome.passed else ""


def summary_line(outcome: Outcome) -> str:
    s = outcome.scenario
    mark = "PASS" if outcome.passed else "FAIL"
    seeds = f"{sum(x.passed for x in outcome.seeds)}/{len(outcome.seeds)} seeds"
    return f"{mark}  {s.name}  ({seeds})"
