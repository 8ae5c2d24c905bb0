"""Safe YAML loading that keeps the line and column of every key and value.

Both match files (engine) and strategy files (language) are read here, so that every message about
a user's file can point at the place. Only plain YAML is accepted: no tags, no merge keys, no
duplicate keys, and limits on size, nesting depth and alias expansion so that no file can make the
loader hang or exhaust memory.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import Any

import yaml

from .errors import Place, SourceError
from .numbers import EXPONENT_FLOAT, integer_too_long, too_large

MAX_BYTES = 1 << 20
MAX_DEPTH = 64
MAX_NODES = 200_000

_PLAIN_TAGS = {
    "tag:yaml.org,2002:str",
    "tag:yaml.org,2002:int",
    "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:null",
    "tag:yaml.org,2002:map",
    "tag:yaml.org,2002:seq",
}


class _Loader(yaml.SafeLoader):
    """The safe loader, reading `1e-3` and `1E5` as numbers (YAML 1.1 wants `1.0e-3`)."""


_Loader.add_implicit_resolver("tag:yaml.org,2002:float", EXPONENT_FLOAT, list("-+0123456789."))


class YamlMap(dict[Any, Any]):
    """A YAML mapping that remembers where it, each key and each value stand in the file.

    `text_origins[key]` is (place of the first character of a string value's text, exact): exact
    when each character of the value stands at its own column (single-line plain or quoted text).
    """

    place: Place
    key_places: dict[Any, Place]
    value_places: dict[Any, Place]
    text_origins: dict[Any, tuple[Place, bool]]

    def key_place(self, key: Any) -> Place:
        return self.key_places.get(key, self.place)

    def value_place(self, key: Any) -> Place:
        return self.value_places.get(key, self.place)


class YamlList(list[Any]):
    """A YAML sequence that remembers where it and each item stand in the file."""

    place: Place
    item_places: list[Place]
    text_origins: dict[int, tuple[Place, bool]]

    def item_place(self, index: int) -> Place:
        return self.item_places[index] if 0 <= index < len(self.item_places) else self.place


def place_of(path: str, mark: Any) -> Place:
    """The place of a PyYAML mark (None: the file as a whole)."""
    if mark is None:
        return Place(path)
    return Place(path, mark.line + 1, mark.column + 1)


def read_text(path: str | Path) -> str:
    """Read a user's file as UTF-8 text, with a clear error for missing, binary or huge files."""
    return decode(read_limited(path), str(path))


def read_limited(path: str | Path, limit: int = MAX_BYTES) -> bytes:
    """A regular file's bytes, never more than `limit` read (the size is checked first, and
    the read stops past it); a folder, a device, a pipe or a socket is refused without blocking
    (opened without waiting for a writer, and never read)."""
    name = str(path)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise SourceError("no such file", Place(name)) from None
    except IsADirectoryError:
        raise SourceError("is a folder, not a file", Place(name)) from None
    except OSError as exc:
        raise SourceError(f"cannot read: {exc.strerror}", Place(name)) from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise SourceError("is a folder, not a file", Place(name))
        if not stat.S_ISREG(info.st_mode):
            raise SourceError(
                "not a regular file (a device, a pipe or a socket): give a file", Place(name)
            )
        if info.st_size > limit:
            raise SourceError(f"file is {info.st_size} bytes; the limit is {limit}", Place(name))
        chunks, total = [], 0
        while total <= limit:  # (a file that grows while it is read stops here too)
            chunk = os.read(fd, min(1 << 20, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    except OSError as exc:
        raise SourceError(f"cannot read: {exc.strerror}", Place(name)) from None
    finally:
        os.close(fd)
    return b"".join(chunks)


def decode(raw: bytes, name: str) -> str:
    if len(raw) > MAX_BYTES:
        raise SourceError(f"file is {len(raw)} bytes; the limit is {MAX_BYTES}", Place(name))
    if b"\x00" in raw:
        raise SourceError("binary file (contains NUL bytes), expected YAML text", Place(name))
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = raw[: exc.start]
        line = before.count(b"\n") + 1
        column = exc.start - (before.rfind(b"\n") + 1) + 1
        raise SourceError(
            f"invalid UTF-8 (byte 0x{raw[exc.start]:02x}); save the file as UTF-8",
            Place(name, line, column),
        ) from None
    return text.removeprefix("\ufeff")


def load_yaml(text: str, path: str) -> Any:
    """Parse YAML text into plain values, `YamlMap` and `YamlList`; None for an empty document."""
    _check_shape(text, path)
    try:
        node = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        raise _yaml_error(exc, path, text) from None
    except yaml.YAMLError as exc:  # pragma: no cover - every PyYAML error we know is marked
        raise SourceError(f"not valid YAML: {exc}", Place(path)) from None
    if node is None:
        return None
    return _Builder(path, text).build(node, 0)


def load_yaml_file(path: str | Path) -> Any:
    return load_yaml(read_text(path), str(path))


def _check_characters(text: str, path: str) -> None:
    try:
        yaml.reader.Reader(text)  # checks every character is printable
    except yaml.reader.ReaderError as exc:
        before = text[: exc.position]
        line = before.count("\n") + 1
        column = exc.position - (before.rfind("\n") + 1) + 1
        raise SourceError(
            f"control character {exc.character:#06x} is not allowed in YAML text",
            Place(path, line, column),
        ) from None


def _check_shape(text: str, path: str) -> None:
    """Refuse deep nesting before composing: PyYAML's composer recurses once per level."""
    _check_characters(text, path)
    depth = 0
    try:
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(event, yaml.CollectionStartEvent):
                depth += 1
                if depth > MAX_DEPTH:
                    raise SourceError(
                        f"nesting deeper than {MAX_DEPTH} levels",
                        place_of(path, event.start_mark),
                    )
            elif isinstance(event, yaml.CollectionEndEvent):
                depth -= 1
    except yaml.MarkedYAMLError as exc:
        raise _yaml_error(exc, path, text) from None


def _yaml_error(exc: yaml.MarkedYAMLError, path: str, text: str = "") -> SourceError:
    """PyYAML's complaint in the file's terms, with what to do about it."""
    mark = exc.problem_mark or exc.context_mark
    problem = exc.problem or exc.context or "not valid YAML"
    context = exc.context or ""
    place = place_of(path, mark)
    lines = text.splitlines()
    line = lines[mark.line] if mark is not None and 0 <= mark.line < len(lines) else ""
    before = line[: mark.column] if mark is not None else ""
    hint = None
    if "'\\t'" in problem or "\\t" in problem:
        problem = "a tab character cannot indent YAML; use spaces"
    elif problem.startswith("found character"):
        problem = problem.replace("found character", "unexpected character")
    elif problem == "mapping values are not allowed here":
        if ": " in before.strip() or before.rstrip().endswith(":"):
            problem = "a `: ` inside an unquoted value"
            hint = 'quote the text, as in description: "a team: it chases"'
        else:
            problem = "this line is indented further than the key above it allows"
            hint = "line its key up with the keys beside it, or end the line above with `:`"
    elif problem.startswith("expected <block end>"):
        problem = "the indentation here matches no key above it"
        hint = "indent this line exactly as far as the keys of the mapping it belongs to"
    elif problem == "could not find expected ':'":
        problem = "a line without `key: value` inside a mapping"
        hint = "add the `:` after the key, or quote the line if it continues a text"
    elif "quoted scalar" in context:
        place = place_of(path, exc.context_mark or mark)  # where it opened
        problem = "a quoted text is not closed"
        hint = "end it with the same quote it began with"
    elif "flow mapping" in context or "flow sequence" in context:
        if problem.endswith("'<stream end>'"):
            place = place_of(path, exc.context_mark or mark)  # where it opened
        bracket = "}" if "mapping" in context else "]"
        problem = (
            f"a {'{...}' if bracket == '}' else '[...]'} is not closed, or has a stray character"
        )
        hint = f"check the commas and the closing `{bracket}`; quote a formula that has commas"
    return SourceError(f"YAML syntax: {problem}", place, hint)


class _Builder:
    """Turns composed YAML nodes into values with places, refusing anything but plain YAML."""

    def __init__(self, path: str, text: str):
        self.path = path
        self.text = text
        self.nodes = 0
        self.constructor = yaml.constructor.SafeConstructor()

    def build(self, node: yaml.Node, depth: int) -> Any:
        self.nodes += 1
        if self.nodes > MAX_NODES:
            raise SourceError(
                f"the document expands to more than {MAX_NODES} values (alias bomb?)",
                place_of(self.path, node.start_mark),
            )
        place = place_of(self.path, node.start_mark)
        if node.tag not in _PLAIN_TAGS:
            raise SourceError(f"YAML tag {node.tag!r} is not allowed; write plain values", place)
        if isinstance(node, yaml.MappingNode):
            return self._mapping(node, place, depth)
        if isinstance(node, yaml.SequenceNode):
            out = YamlList()
            out.place = place
            out.item_places = []
            out.text_origins = {}
            for index, item in enumerate(node.value):
                out.item_places.append(place_of(self.path, item.start_mark))
                value = self.build(item, depth + 1)
                if isinstance(value, str):
                    out.text_origins[index] = self._origin(item, value)
                out.append(value)
            return out
        if node.tag == "tag:yaml.org,2002:int":
            problem = integer_too_long(node.value)
            if problem is not None:
                raise SourceError(problem, place)
        try:
            value = self.constructor.construct_object(node)
        except yaml.constructor.ConstructorError as exc:
            raise SourceError(f"YAML value: {exc.problem}", place) from None
        except ValueError as exc:  # an integer Python will not convert
            raise SourceError(f"YAML value: {exc}", place) from None
        if isinstance(value, int | float) and not isinstance(value, bool):
            problem = too_large(node.value, value)
            if problem is not None:
                raise SourceError(problem, place)
        return value

    def _mapping(self, node: yaml.MappingNode, place: Place, depth: int) -> YamlMap:
        out = YamlMap()
        out.place = place
        out.key_places = {}
        out.value_places = {}
        out.text_origins = {}
        for key_node, value_node in node.value:
            key_place = place_of(self.path, key_node.start_mark)
            if key_node.tag == "tag:yaml.org,2002:merge":
                raise SourceError("merge keys (<<) are not supported; use `extends`", key_place)
            if not isinstance(key_node, yaml.ScalarNode):
                raise SourceError("a key must be a plain name, not a list or mapping", key_place)
            key = self.build(key_node, depth + 1)
            if key in out:
                first = out.key_places[key]
                raise SourceError(
                    f"duplicate key {key!r} (first given at line {first.line})", key_place
                )
            out.key_places[key] = key_place
            out.value_places[key] = place_of(self.path, value_node.start_mark)
            value = self.build(value_node, depth + 1)
            if isinstance(value, str):
                out.text_origins[key] = self._origin(value_node, value)
            out[key] = value
        return out

    def _origin(self, node: Any, value: str) -> tuple[Place, bool]:
        start, end = node.start_mark, node.end_mark
        raw = self.text[start.index : end.index]
        if node.style in ('"', "'"):
            inner = raw[1:-1]
            exact = inner == value and "\n" not in raw
            return Place(self.path, start.line + 1, start.column + 2), exact
        exact = node.style is None and raw == value and "\n" not in raw
        return Place(self.path, start.line + 1, start.column + 1), exact
