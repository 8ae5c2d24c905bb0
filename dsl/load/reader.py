"""What every section reader shares: collecting diagnostics, reading formulas and names, and
saying what is wrong with an unknown key."""

from __future__ import annotations

import math
import re
from collections.abc import Collection, Iterator
from typing import Any

from teamplay.util.errors import Place
from teamplay.util.names import did_you_mean
from teamplay.util.yamlsource import YamlList, YamlMap

from .. import nodes
from ..diagnostics import Diagnostic, diagnostic
from ..nodes import Span
from ..parser import FormulaSyntaxError, Origin, parse_formula
from ..strategy import Formula, Ref

FLOW_HINT = (
    "inside `{...}` a comma ends the value: quote text or formulas that have commas "
    '(move: "min(a, b)"), or write the mapping as an indented block'
)


_NAME = r"[A-Za-z_]\w*"
_SIGNATURE = re.compile(rf"^\s*({_NAME})\s*\(\s*({_NAME}(?:\s*,\s*{_NAME})*)\s*\)\s*$")
# a plain name or a signed one, for the JSON Schema
SIGNED_PATTERN = rf"^\s*{_NAME}\s*(\(\s*{_NAME}(\s*,\s*{_NAME})*\s*\))?\s*$"


def signature(key: str) -> tuple[str, tuple[str, ...]] | None:
    """`name(a, b)` as (name, (a, b)); None for anything else."""
    found = _SIGNATURE.match(key)
    if found is None or found.group(1).startswith("__"):
        return None
    return found.group(1), tuple(p.strip() for p in found.group(2).split(","))


def is_number(value: object) -> bool:
    """A YAML number: an int or a float, not a boolean (to Python, `true` is an int)."""
    return isinstance(value, int | float) and not isinstance(value, bool)


def is_whole(value: object) -> bool:
    """A YAML whole number, not a boolean."""
    return isinstance(value, int) and not isinstance(value, bool)


def place_in(container: YamlMap | YamlList, key: Any) -> Place:
    """Where the value at `key` (a mapping's key or a list's index) stands."""
    if isinstance(container, YamlMap):
        return container.value_place(key)
    return container.item_place(key)


def unknown_key_hint(key: object, allowed: Collection[str], kind: str) -> str:
    """What to say about a key that is not one of `allowed`: the likely cause first."""
    if isinstance(key, str) and not key.isidentifier():  # the tail of a formula split at a comma
        return FLOW_HINT
    return did_you_mean(str(key), allowed) or f"{kind} has {', '.join(sorted(allowed))}"


class Reader:
    """Collects the diagnostics of one loading; section readers report through it."""

    def __init__(self) -> None:
        self.diagnostics: list[Diagnostic] = []

    def report(
        self, code: str, message: str, place: Place, length: int = 1, hint: str | None = None
    ) -> None:
        self.diagnostics.append(diagnostic(code, message, Span.at(place, length), hint))

    def ref(self, name: str, place: Place) -> Ref:
        return Ref(name, Span.at(place, len(name)))

    def unknown_keys(
        self, mapping: YamlMap, allowed: Collection[str], message: str, kind: str
    ) -> None:
        """TP002 for every key of `mapping` not in `allowed`; `message` names the key `{}`."""
        for key in mapping:
            if key not in allowed:
                self.report(
                    "TP002",
                    message.format(key),
                    mapping.key_place(key),
                    len(str(key)),
                    unknown_key_hint(key, allowed, kind),
                )

    def entries(self, data: YamlMap, section: str) -> Iterator[tuple[str, Any, Place, Place]]:
        """(name, value, name's place, value's place) of each entry of a named section."""
        for name, _params, _key, item, place, vplace in self.signed_entries(data, section, False):
            yield name, item, place, vplace

    def signed_entries(
        self, data: YamlMap, section: str, with_params: bool = True
    ) -> Iterator[tuple[str, tuple[str, ...] | None, str, Any, Place, Place]]:
        """(name, parameters, key as written, value, name's place, value's place) of each entry
        of a section whose names may take parameters, `name(a, b)` (parameters None: a plain
        name)."""
        value = data[section]
        if not isinstance(value, YamlMap):
            self.report(
                "TP002",
                f"`{section}` must be a mapping of names to definitions",
                data.value_place(section),
            )
            return
        for key, item in value.items():
            place = value.key_place(key)
            signed = signature(key) if with_params and isinstance(key, str) else None
            if signed is not None:
                name, params = signed
                if len(set(params)) != len(params):
                    self.report("TP002", f"`{name}` names a parameter twice", place)
                    continue
                yield name, params, key, item, place, value.value_place(key)
                continue
            if not isinstance(key, str) or not key.isidentifier() or key.startswith("__"):
                shape = " or name(a, b) with parameters" if with_params else ""
                self.report(
                    "TP002",
                    f"{section} name {key!r} must be a plain name "
                    f"(letters, digits, _; not starting with a digit){shape}",
                    place,
                )
                continue
            yield key, None, key, item, place, value.value_place(key)

    def formula(self, container: YamlMap | YamlList, key: Any, what: str) -> Formula | None:
        """The formula at `key`: text, or a number or boolean written bare."""
        value = container[key]
        place = place_in(container, key)
        if isinstance(value, bool):
            value = "true" if value else "false"
        elif is_number(value):
            if not math.isfinite(value):
                self.report("TP113", f"{what} must be a finite number, not {value}", place)
                return None
            value = repr(float(value))
            return self.parse(value, Origin(place.path, place.line, place.column, exact=False))
        if not isinstance(value, str):
            self.report("TP002", f"{what} must be a formula", place)
            return None
        origin_place, exact = container.text_origins.get(key, (place, False))
        origin = Origin(origin_place.path, origin_place.line, origin_place.column, exact)
        return self.parse(value, origin)

    def parse(self, text: str, origin: Origin) -> Formula:
        length = max(1, len(text) if origin.exact else 1)
        span = Span(origin.path, origin.line, origin.column, origin.line, origin.column + length)
        try:
            node = parse_formula(text, origin)
        except FormulaSyntaxError as exc:
            self.diagnostics.append(diagnostic("TP100", exc.message, exc.span, exc.hint))
            node = nodes.Invalid(span)
        return Formula(text, node, span)
