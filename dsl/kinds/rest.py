"""`role: {rest: true}`: every robot not yet assigned."""

from __future__ import annotations

from teamplay.util.yamlsource import YamlMap

from ..check.kinds import Checks
from ..load.reader import Reader
from ..nodes import Span
from ..runtime.auction import PlanStep
from ..strategy import Ref, RestStep
from .base import Field, Kind, register


def _read(read: Reader, role: Ref, how: YamlMap, mode: str, span: Span) -> RestStep | None:
    if how["rest"] is not True:
        read.report("TP002", "write `rest: true`", how.value_place("rest"))
        return None
    return RestStep(role, span)


def _check(checker: Checks, step: RestStep, index: int, last: bool) -> None:
    checker.role(step.role)


def _plan(index: int, step: RestStep, roles: tuple[str, ...], team_size: int) -> PlanStep:
    return PlanStep("rest", roles.index(step.role.name))


REST = register(
    Kind(
        name="rest",
        doc="every robot still unassigned",
        step=RestStep,
        written="`role: {rest: true}`",
        modes=("rest",),
        fields=(Field("rest", "every robot not yet assigned", {"const": True}),),
        read=_read,
        check=_check,
        plan=_plan,
    )
)
