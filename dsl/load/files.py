"""Reading a strategy file and the files it extends, and merging their sections in order."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from teamplay.util.errors import Place, SourceError
from teamplay.util.names import closest_name, did_you_mean
from teamplay.util.yamlsource import YamlList, YamlMap, load_yaml, read_text

from ..nodes import Span
from ..strategy import AssignStep, Behaviour, Let, LetFunction, Param, Ref, Strategy, step_roles
from .assign import edit_assign, read_assign
from .behaviours import read_behaviours
from .fields import TOP_LEVEL
from .reader import Reader
from .sections import read_broadcast, read_lets, read_memory, read_params


@dataclass
class Draft:
    """A strategy while its files are merged: later files replace what earlier ones gave."""

    path: str
    team: str = ""
    description: str = ""
    params: dict[str, Param] = field(default_factory=dict)
    lets: dict[str, Let] = field(default_factory=dict)
    functions: dict[str, LetFunction] = field(default_factory=dict)
    broadcast: tuple[Ref, ...] = ()
    memory: float = 0.5
    behaviours: dict[str, Behaviour] = field(default_factory=dict)
    roles: dict[str, Behaviour] = field(default_factory=dict)
    assign: tuple[AssignStep, ...] = ()
    assign_span: Span | None = None  # the `assign` key of the file whose steps these are
    files: list[str] = field(default_factory=list)
    is_base: bool = False
    misspelt: dict[str, frozenset[str]] = field(default_factory=dict)

    def freeze(self, sources: dict[str, str]) -> Strategy:
        return Strategy(
            path=self.path,
            team=self.team,
            description=self.description,
            params=self.params,
            lets=self.lets,
            functions=self.functions,
            broadcast=self.broadcast,
            memory=self.memory,
            behaviours=self.behaviours,
            roles=self.roles,
            assign=self.assign,
            assign_span=self.assign_span,
            sources=sources,
            files=tuple(self.files),
            is_base=self.is_base,
            misspelt=self.misspelt,
        )


def shipped_base(name: str) -> Path | None:
    """A shipped strategy file by name: a shipped team's name (with or without `.yaml`) or a
    path inside the shipped folder (`base/paper-roles.yaml`)."""
    from importlib import resources

    folder = Path(str(resources.files("teamplay.strategies"))).resolve()
    for candidate in (name, f"{name}.yaml"):
        try:
            path = (folder / candidate).resolve()
            if path.suffix == ".yaml" and path.is_relative_to(folder) and path.is_file():
                return path
        except OSError:
            return None
    return None


class Loader(Reader):
    """Reads files depth first, bases before the file that extends them."""

    def __init__(self) -> None:
        super().__init__()
        self.sources: dict[str, str] = {}
        self.tree: Path | None = None  # the folder of the file loaded first: bases stay in it

    def read(self, path: Path, chain: tuple[str, ...], at: Place | None) -> YamlMap | None:
        name = str(path)
        key = str(path.resolve())
        if key in chain:
            cycle = " -> ".join([*(Path(c).name for c in chain), path.name])
            self.report("TP003", f"`extends` cycle: {cycle}", at or Place(name))
            return None
        try:
            text = read_text(path)
            self.sources[name] = text
            data = load_yaml(text, name)
        except SourceError as exc:
            if at is not None and exc.message == "no such file":
                self.report(
                    "TP003",
                    f"`extends` names a file that does not exist: {name}",
                    at,
                    len(path.name),
                )
            else:
                hint = getattr(exc, "hint", None)
                self.report("TP001", exc.message, exc.place or Place(name), hint=hint)
            return None
        if data is None:
            self.report("TP001", "empty file: a strategy file needs at least `team:`", Place(name))
            return None
        if not isinstance(data, YamlMap):
            self.report(
                "TP001",
                "a strategy file must be a YAML mapping (`team: ...` and sections)",
                getattr(data, "place", Place(name, 1, 1)),
            )
            return None
        return data

    def load(
        self, path: Path, draft: Draft, chain: tuple[str, ...] = (), at: Place | None = None
    ) -> None:
        if self.tree is None:
            self.tree = path.resolve().parent
        data = self.read(path, chain, at)
        if data is None:
            return
        draft.files.append(str(path))
        chain = (*chain, str(path.resolve()))
        extends = data.get("extends")
        if extends is not None:
            bases = extends if isinstance(extends, YamlList) else [extends]
            for index, base in enumerate(bases):
                place = (
                    extends.item_place(index)
                    if isinstance(extends, YamlList)
                    else data.value_place("extends")
                )
                if not isinstance(base, str) or not base or "\x00" in base:
                    self.report("TP002", "`extends` takes a file name or a list of them", place)
                    continue
                found = self.base(path, base, place)
                if found is not None:
                    self.load(found, draft, chain, place)
        self.merge(data, draft, is_root=not chain[:-1])

    def base(self, path: Path, base: str, place: Place) -> Path | None:
        """The file `extends: base` names: a file in the first file's folder tree (relative to
        the file that names it), or a shipped one by name (`market`, `base/paper-roles.yaml`);
        anything else is TP003, and nothing outside is opened."""
        assert self.tree is not None
        local = path.parent / base
        try:
            inside = local.resolve().is_relative_to(self.tree)
            if inside and local.exists():
                return local
        except OSError:  # a name the system cannot look up (too long, say)
            self.report(
                "TP003",
                f"`extends` names a file that cannot be looked up: {base!r}",
                place,
                len(base),
            )
            return None
        shipped = shipped_base(base)
        if shipped is not None:
            return shipped
        if inside:
            return local  # (does not exist: TP003 when it is read)
        self.report(
            "TP003",
            f"`extends` names {base!r}, outside this strategy's folder ({self.tree}); a base "
            "is a file in that folder or below it, or a shipped file by name (such as "
            "`market` or `base/paper-roles.yaml`)",
            place,
            len(base),
        )
        return None

    def merge(self, data: YamlMap, draft: Draft, is_root: bool) -> None:
        """This file's sections over what its bases gave: same names replaced; `broadcast` and
        `assign` replaced when given; a let that is replaced moves after its inputs."""
        self.unknown_keys(data, TOP_LEVEL, "unknown section `{}`", "a strategy file")
        for key in data:
            meant = closest_name(key, TOP_LEVEL) if key not in TOP_LEVEL else None
            if meant is not None and meant not in data:
                value = data[key]
                names = value.keys() if isinstance(value, YamlMap) else ()
                draft.misspelt[meant] = frozenset(str(n).partition("(")[0] for n in names)
        if "team" in data:
            if isinstance(data["team"], str) and data["team"].strip():
                draft.team = data["team"].strip()
            else:
                self.report("TP002", "`team` must be the team's name", data.value_place("team"))
        elif is_root and not draft.team:
            draft.is_base = True
        if "remove" in data:
            self.remove(data, draft)
        if isinstance(data.get("description"), str):
            draft.description = data["description"]
        if "params" in data:
            draft.params.update(read_params(self, data))
        if "let" in data:
            for let in read_lets(self, data):
                draft.lets.pop(let.name, None)  # an override moves to the end: after its inputs
                draft.functions.pop(let.name, None)
                if isinstance(let, LetFunction):
                    draft.functions[let.name] = let
                else:
                    draft.lets[let.name] = let
        if "broadcast" in data:
            broadcast = read_broadcast(self, data)
            if broadcast is not None:
                draft.broadcast = broadcast
        if "memory" in data:
            memory = read_memory(self, data)
            if memory is not None:
                draft.memory = memory
        if "behaviours" in data:
            draft.behaviours.update(read_behaviours(self, data, "behaviours"))
        if "roles" in data:
            draft.roles.update(read_behaviours(self, data, "roles"))
        if "assign" in data:
            place = data.key_place("assign")
            if isinstance(data["assign"], YamlMap) and draft.assign:
                draft.assign = edit_assign(self, data, draft.assign)
            else:
                draft.assign = tuple(read_assign(self, data))
            draft.assign_span = Span.at(place, len("assign"))

    def remove(self, data: YamlMap, draft: Draft) -> None:
        """`remove: [name, ...]`: take inherited roles (with the assign steps that give them),
        behaviours, lets, let-functions and params away before this file's own sections."""
        names = data["remove"]
        if not (isinstance(names, YamlList) and all(isinstance(n, str) for n in names)):
            self.report("TP002", "`remove` takes a list of names", data.value_place("remove"))
            return
        for index, name in enumerate(names):
            found = False
            for section in (draft.roles, draft.behaviours, draft.lets, draft.functions):
                if name in section:
                    del section[name]
                    found = True
            if name in draft.params:
                del draft.params[name]
                found = True
            given = [s for s in draft.assign if name in [r.name for r in step_roles(s)]]
            if given:
                draft.assign = tuple(s for s in draft.assign if s not in given)
            if not found:
                known = [*draft.roles, *draft.behaviours, *draft.lets, *draft.functions]
                self.report(
                    "TP121",
                    f"`remove` names `{name}`, which no file this one extends defines",
                    names.item_place(index),
                    len(name),
                    did_you_mean(name, [*known, *draft.params]),
                )
