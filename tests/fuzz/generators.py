"""Generators of teamplay's inputs for the fuzzer: formulas from the grammar (dsl/grammar.lark)
over the vocabulary's names, and strategy, rules, scenario, replay and model files, each either
generated or a shipped file mutated."""

from __future__ import annotations

import gzip
import io
import json
import re
from pathlib import Path

import numpy as np
from hypothesis import strategies as st

from teamplay.dsl import nodes
from teamplay.dsl.vocabulary import FUNCTIONS, VALUES
from teamplay.engine.rules import RANGES, Rules

ROOT = Path(__file__).parents[2]
SHIPPED_TEAMS = sorted((ROOT / "strategies").glob("*.yaml")) + sorted(
    (ROOT / "tests" / "fixtures").glob("*.yaml")
)
SHIPPED_SCENARIOS = sorted((ROOT / "tests" / "scenarios").glob("*.scenario.yaml"))
SHIPPED_MODEL = ROOT / "strategies" / "models" / "market-ql.npz"
SPAN = nodes.Span("f.yaml", 1, 1, 1, 2)

# numbers at the edges, as a formula or a YAML file writes them
EDGE_TEXT = [
    "0",
    "-0.0",
    "1",
    "-1",
    "1e-3",
    "1E5",
    "1e300",
    "-1e300",
    "1e-320",
    "1e400",
    ".inf",
    "-.inf",
    ".nan",
    "9" * 400,
    "9" * 5000,
    "0x1F",
    "1_000",
    "1:30",
    "2.5e+2",
    "nan",
    "inf",
    "-5",
    "1e9",
    "86400",
    "0.001",
    "1e-9",
    "true",
    "null",
    "'3'",
    "[1, 2]",
    "{a: 1}",
]
EDGE_NUMBERS = [0.0, -0.0, 1.0, -1.0, 1e-3, 1e300, -1e300, 1e-320, 5e-324, 3.0, 0.5, 1e9]

names = st.sampled_from(sorted(VALUES) + ["it", "me", "x", "nope", "ball_field", "c_es"])
numbers = st.one_of(st.sampled_from(EDGE_NUMBERS), st.floats(0, 10, allow_nan=False))
leaves = st.one_of(
    numbers.map(lambda v: nodes.Number(SPAN, v)),
    st.booleans().map(lambda v: nodes.Boolean(SPAN, v)),
    names.map(lambda n: nodes.Name(SPAN, n)),
)


def _call(children):
    def make(t):
        name, args, keyword = t
        fn = FUNCTIONS.get(name)
        params = fn.params if fn is not None else ()
        wanted = len(params) if params else len(args)
        args = (list(args) * 3)[:wanted] if args else []
        keywords = ()
        if keyword is not None and params:
            keywords = (nodes.Keyword(SPAN, params[-1].name, keyword),)
            args = args[:-1]
        return nodes.Call(SPAN, name, SPAN, tuple(args), keywords)

    return st.tuples(
        st.sampled_from(sorted(FUNCTIONS) + ["nofunc"]),
        st.lists(children, min_size=0, max_size=4),
        st.one_of(st.none(), children),
    ).map(make)


def _extend(children):
    binary = st.sampled_from(
        ["+", "-", "*", "/", "%", "^", "and", "or", "<", "<=", ">", ">=", "==", "!="]
    )
    return st.one_of(
        st.tuples(binary, children, children).map(lambda t: nodes.Binary(SPAN, *t)),
        st.tuples(st.sampled_from(["-", "not"]), children).map(lambda t: nodes.Unary(SPAN, *t)),
        st.tuples(children, children, children).map(lambda t: nodes.IfElse(SPAN, *t)),
        st.tuples(children, children).map(lambda t: nodes.Vector(SPAN, *t)),
        st.tuples(children, st.sampled_from(["x", "y", "c_es", "player"])).map(
            lambda t: nodes.Attribute(SPAN, *t)
        ),
        _call(children),
        _call(children),
    )


formula_trees = st.recursive(leaves, _extend, max_leaves=16)
# a formula's text: from the grammar, sometimes with a deep chain (the depth limit's edge)
formulas = st.one_of(
    formula_trees.map(nodes.unparse),
    formula_trees.map(nodes.unparse),
    formula_trees.map(nodes.unparse),
    st.tuples(st.sampled_from(["+1", "-", "not ", "abs("]), st.integers(90, 400)).map(
        lambda t: (
            "1" + t[0] * t[1] if t[0] == "+1" else t[0] * t[1] + "1" + ")" * t[1] * (t[0] == "abs(")
        )
    ),
)

FORMULA_TEAM = """team: Fuzz
params:
  x: 1.5
let:
  a: {a}
roles:
  chase:
    move: {move}
    speed: {speed}
    kick: {kick}
assign:
  - chase: {{rest: true}}
"""


def formula_team(parts: tuple[str, str, str, str]) -> str:
    a, move, speed, kick = (json.dumps(p) for p in parts)
    return FORMULA_TEAM.format(a=a, move=move, speed=speed, kick=kick)


# ------------------------------------------------------------------ text mutations

_NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d+)?(e-?\d+)?(?![\w.])")


@st.composite
def mutated_text(draw, text: str, formulas_too: bool = True) -> str:
    """A shipped file's text with a few mutations: numbers at the edges, formulas from the
    grammar, lines dropped, doubled, swapped, indented or cut, characters inserted."""
    lines = text.splitlines()
    for _ in range(draw(st.integers(1, 4))):
        if not lines:
            break
        i = draw(st.integers(0, len(lines) - 1))
        kind = draw(st.integers(0, 9))
        line = lines[i]
        if kind <= 2:
            found = list(_NUMBER.finditer(line))
            if found:
                m = found[draw(st.integers(0, len(found) - 1))]
                edge = draw(st.sampled_from(EDGE_TEXT))
                lines[i] = line[: m.start()] + edge + line[m.end() :]
        elif kind <= 4 and formulas_too and ": " in line:
            key = line.split(": ", 1)[0]
            lines[i] = f"{key}: {json.dumps(draw(formulas))}"
        elif kind == 5:
            del lines[i]
        elif kind == 6:
            lines.insert(i, line)
        elif kind == 7:
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif kind == 8:
            lines[i] = draw(st.sampled_from(["  ", "\t", "- ", ""])) + line
        else:
            cut = draw(st.integers(0, len(line)))
            lines[i] = line[:cut] + draw(st.text(max_size=4)) + line[cut:]
    return "\n".join(lines) + "\n"


def _texts(paths: list[Path]) -> list[str]:
    return [p.read_text(encoding="utf-8") for p in paths]


strategy_files = st.one_of(
    st.sampled_from(_texts(SHIPPED_TEAMS)).flatmap(mutated_text),
    st.tuples(formulas, formulas, formulas, formulas).map(formula_team),
)
scenario_files = st.sampled_from(_texts(SHIPPED_SCENARIOS)).flatmap(mutated_text)

# ------------------------------------------------------------------ rules files

_rule_names = sorted(RANGES) + [
    "first_kickoff",
    "free_ball_spot",
    "corner_centre",
    "kickoff_positions",
    "bogus",
]
_values = st.one_of(
    st.sampled_from(EDGE_TEXT),
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
    st.sampled_from(["west", "east", "[[1.2, 0], [0.5, 0]]", "[2, 1]"]),
)
_fault = st.tuples(
    st.sampled_from(["home", "away", "us", "1"]),
    st.sampled_from(["0", "1", "4", "9", "-1", "1e400", ".nan"]),
    st.sampled_from(EDGE_TEXT),
    st.sampled_from(["stop", "mute", "explode"]),
).map(lambda t: f"  - {{team: {t[0]}, player: {t[1]}, at: {t[2]}, kind: {t[3]}}}")


@st.composite
def rules_files(draw) -> str:
    chosen = draw(st.lists(st.sampled_from(_rule_names), max_size=5, unique=True))
    lines = [f"{name}: {draw(_values)}" for name in chosen]
    if draw(st.booleans()):
        lines += ["faults:", *draw(st.lists(_fault, max_size=3))]
    text = "\n".join(lines) + "\n"
    return draw(mutated_text(text, formulas_too=False)) if draw(st.booleans()) else text


# ------------------------------------------------------------------ replays


# strings a hostile replay carries: markup that would run a script if it reached the page
# as markup (each sets window.__pwned, which the view target checks), terminal escapes
HOSTILE = [
    '<img src=x onerror="window.__pwned=1">',
    "<!--<script>",
    "</script><script>window.__pwned=2</script>",
    "<svg onload=window.__pwned=3>",
    "\u2028\u2029",
    "\x1b]0;title\x07\x1b[31m",
    "{{TITLE}}",
    "²",
    "١",
    "",
]


def _edge_json():
    return st.sampled_from(
        [None, "x", -1, 0, 1e308, -1e308, 1e9, [], {}, [1], [[1]], True, "NaN", 2**70, *HOSTILE]
    )


def _hostile_text():
    return st.one_of(st.sampled_from(HOSTILE), st.text(max_size=12))


def _json_values():
    """Any JSON value, small: what a trace record or a mutated field may hold."""
    leaves = st.one_of(
        st.none(),
        st.booleans(),
        st.integers(-(2**70), 2**70),
        st.floats(allow_nan=False, allow_infinity=False),
        _hostile_text(),
    )
    return st.recursive(
        leaves,
        lambda inner: st.one_of(
            st.lists(inner, max_size=4), st.dictionaries(_hostile_text(), inner, max_size=3)
        ),
        max_leaves=12,
    )


def _record_values():
    """A decision record's changed fields: mostly the fields a record has, at times anything."""
    fields = {
        "role": st.one_of(st.integers(-2, 12), _json_values()),
        "branch": st.one_of(st.integers(-2, 40), _json_values()),
        "why": st.one_of(
            st.lists(st.lists(_json_values(), max_size=9), max_size=3), _json_values()
        ),
        "values": st.one_of(
            st.lists(st.one_of(st.none(), st.integers()), max_size=4), _json_values()
        ),
        "sent": st.one_of(
            st.dictionaries(_hostile_text(), _json_values(), max_size=3), _json_values()
        ),
        "stopped": st.just(True),
    }
    return st.one_of(
        st.fixed_dictionaries({}, optional=fields),
        _json_values(),
    )


def from_schema(info, edges: bool = True):
    """A hypothesis strategy for values of a msgspec type (`msgspec.inspect.type_info` of the
    replay schema's records, engine/replay_schema.py): within its constraints mostly, at and
    past them at times (`edges`), with hostile strings wherever a string goes."""
    from msgspec import inspect as mi

    def edged(strategy, *edge_values):
        if not edges or not edge_values:
            return strategy
        return st.one_of(strategy, strategy, strategy, st.sampled_from(edge_values))

    if isinstance(info, mi.IntType):
        lo = -(2**31) if info.ge is None else info.ge
        hi = 2**31 if info.le is None else info.le
        return edged(st.integers(lo, min(hi, lo + 1000)), lo - 1, hi + 1, 2**64, True)
    if isinstance(info, mi.FloatType):
        lo = -1e9 if info.ge is None else info.ge
        hi = 1e9 if info.le is None else info.le
        return edged(st.floats(lo, hi), lo - 1.0, hi + 1.0, 1e308, "0")
    if isinstance(info, mi.StrType):
        if info.pattern:
            return edged(st.from_regex(info.pattern, fullmatch=True), *HOSTILE[-3:])
        return _hostile_text()
    if isinstance(info, mi.BoolType):
        return edged(st.booleans(), 0, "true")
    if isinstance(info, mi.NoneType):
        return edged(st.none(), 0, "")
    if isinstance(info, mi.LiteralType):
        return edged(st.sampled_from(info.values), *HOSTILE[:2], True)
    if isinstance(info, mi.ListType):
        small = info.min_length or 0
        big = min(info.max_length if info.max_length is not None else small + 3, small + 3)
        return edged(st.lists(from_schema(info.item_type, edges), min_size=small, max_size=big), {})
    if isinstance(info, mi.TupleType):
        return edged(st.tuples(*(from_schema(t, edges) for t in info.item_types)).map(list), [])
    if isinstance(info, mi.DictType):
        keys = from_schema(info.key_type, edges)
        return st.dictionaries(keys, from_schema(info.value_type, edges), max_size=3)
    if isinstance(info, mi.RawType):
        return _record_values()
    if isinstance(info, mi.UnionType):
        return st.one_of(*(from_schema(t, edges) for t in info.types))
    if isinstance(info, mi.StructType):
        required = {f.encode_name: from_schema(f.type, edges) for f in info.fields if f.required}
        optional = {
            f.encode_name: from_schema(f.type, edges) for f in info.fields if not f.required
        }
        if info.tag_field is not None:
            required[info.tag_field] = st.just(info.tag)
        made = st.fixed_dictionaries(required, optional=optional)
        if edges:  # a field left out, or one the record does not have
            made = st.one_of(
                made,
                made,
                made,
                st.tuples(made, st.sampled_from(sorted(required) or ["x"])).map(
                    lambda pair: {k: v for k, v in pair[0].items() if k != pair[1]}
                ),
                made.map(lambda record: {**record, "frame": 999}),
            )
        return made
    return _json_values()


@st.composite
def schema_replays(draw, lines: list[str]) -> bytes:
    """A replay generated from the schema (engine/replay_schema.py): a header of the format's
    types (with a real match's rules and roster most of the time, so that frames get read),
    frames of the format's types (with the header's robots, mostly), a result line; each
    value within the schema mostly, at its edges and past them at times."""
    from msgspec import inspect as mi

    from teamplay.engine import replay_schema as schema

    real = json.loads(lines[0])
    version = draw(st.sampled_from([2, 2, 2, 1]))
    header_type, frame_type = schema.SCHEMAS[version]
    # every record within the schema (a third of the files), one frame past it (a third), or
    # any record with values at and past its edges
    mode = draw(st.integers(0, 2))
    header = draw(from_schema(mi.type_info(header_type), edges=mode == 2))
    mostly = st.sampled_from([True, True, True, True, False])  # (integers(0, n) favours 0)
    if draw(mostly):  # the real rules, roster and format: the frames are read
        header.update(format=real["format"], version=version, rules=real["rules"])
        header["robots"] = real["robots"][: draw(st.integers(1, len(real["robots"])))]
    robots = header.get("robots") if isinstance(header.get("robots"), list) else []
    frames = []
    frame_info = mi.type_info(frame_type)
    clean, edged = from_schema(frame_info, edges=False), from_schema(frame_info)
    count = draw(st.integers(1, 6))
    odd = draw(st.integers(0, count - 1)) if mode == 1 else -1
    for k in range(count):
        frame = draw(edged if k == odd or mode == 2 and draw(st.booleans()) else clean)
        if draw(mostly) and isinstance(frame, dict):
            frame["robots"] = [[0.1 * k, 0.0, 0.0] for k in range(len(robots))]
            if isinstance(frame.get("trace"), dict):
                frame["trace"] = {
                    str(draw(st.integers(0, max(0, len(robots) - 1)))): record
                    for record in frame["trace"].values()
                }
        frames.append(frame)
    records = [header, *frames]
    if draw(st.booleans()):
        result = from_schema(mi.type_info(schema.ResultRecord), edges=mode == 2)
        records.append({"result": draw(result)})
    raw = b"".join(json.dumps(r, ensure_ascii=False).encode() + b"\n" for r in records)
    return gzip.compress(raw, mtime=0) if draw(st.booleans()) else raw


def replays(lines: list[str]):
    """Hostile replays: a real one mutated, or one generated from the schema."""
    return st.one_of(replay_files(lines), schema_replays(lines))


@st.composite
def replay_files(draw, lines: list[str]) -> bytes:
    """A real replay (given as its lines) mutated: JSON values at the edges in the header and
    the frames, lines dropped or doubled, bytes flipped, gzip or not."""
    records = [json.loads(line) for line in lines]
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(records) - 1))
        record = records[i]
        if isinstance(record, dict) and record:
            key = draw(st.sampled_from(sorted(record)))
            if key == "rules" and isinstance(record[key], dict):
                rule = draw(st.sampled_from(sorted(record[key])))
                record[key][rule] = draw(_edge_json())
            elif isinstance(record[key], list) and record[key] and draw(st.booleans()):
                j = draw(st.integers(0, len(record[key]) - 1))
                record[key][j] = draw(_edge_json())
            else:
                record[key] = draw(_edge_json())
        kind = draw(st.integers(0, 5))
        if kind == 0:
            del records[i]
        elif kind == 1:
            records.insert(i, records[i])
    raw = b"".join(json.dumps(r).encode() + b"\n" for r in records if r is not None)
    if draw(st.booleans()):  # bytes flipped, or cut
        at = draw(st.integers(0, max(0, len(raw) - 1)))
        raw = raw[:at] + draw(st.binary(max_size=8)) + raw[at + draw(st.integers(0, 8)) :]
    if draw(st.booleans()):
        raw = gzip.compress(raw, mtime=0)
        if draw(st.booleans()):
            at = draw(st.integers(10, max(10, len(raw) - 1)))
            raw = raw[:at] + bytes([draw(st.integers(0, 255))]) + raw[at + 1 :]
    return raw


# ------------------------------------------------------------------ models


def _model_parts():
    with np.load(SHIPPED_MODEL, allow_pickle=False) as data:
        return json.loads(str(data["meta"])), data["weights"], data["index"]


_META, _WEIGHTS, _INDEX = _model_parts()


@st.composite
def model_files(draw) -> bytes:
    """The shipped model rebuilt with its header, weights or index table at the edges, or its
    bytes flipped."""
    meta = json.loads(json.dumps(_META))
    weights, index = _WEIGHTS.copy(), _INDEX.copy()
    for _ in range(draw(st.integers(1, 3))):
        part = draw(st.integers(0, 5))
        if part == 0:
            if not meta:
                continue
            key = draw(st.sampled_from(sorted(meta)))
            if draw(st.booleans()):
                del meta[key]
            else:
                meta[key] = draw(_edge_json())
        elif part == 1 and isinstance(meta.get("settings"), dict) and meta["settings"]:
            key = draw(st.sampled_from(sorted(meta["settings"])))
            meta["settings"][key] = draw(
                st.one_of(_edge_json(), st.sampled_from([10**12, 0, 1.5, -3, "cmac"]))
            )
        elif part == 2 and meta.get("features"):
            feature = meta["features"][0] if isinstance(meta["features"], list) else {}
            if isinstance(feature, dict) and feature:
                feature[draw(st.sampled_from(sorted(feature)))] = draw(_edge_json())
        elif part == 3:
            change = draw(
                st.sampled_from(
                    [
                        lambda w: w.reshape(1, -1),
                        lambda w: np.full(w.size, np.nan),
                        lambda w: np.array(["a"] * 4),
                        lambda w: w[:10],
                        lambda w: w.astype(np.float32) if w.dtype.kind == "f" else w,
                        lambda w: np.zeros(0),
                    ]
                )
            )
            weights = change(weights)
        elif part == 4:
            change = draw(
                st.sampled_from(
                    [
                        lambda i: i.astype(float),
                        lambda i: i.ravel(),
                        lambda i: i[:, :1] if i.ndim == 2 else i,
                        lambda i: i[:3],
                    ]
                )
            )
            index = change(index)
    buffer = io.BytesIO()
    np.savez_compressed(buffer, weights=weights, index=index, meta=np.array(json.dumps(meta)))
    raw = buffer.getvalue()
    if draw(st.integers(0, 3)) == 0:
        at = draw(st.integers(0, len(raw) - 1))
        raw = raw[:at] + draw(st.binary(min_size=1, max_size=16)) + raw[at + 1 :]
    return raw


# (so that a rules file may name every rule a `Rules` has)
assert set(RANGES) <= {f for f in Rules.__dataclass_fields__}
