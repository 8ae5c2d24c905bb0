"""Generate docs/vocabulary.md and docs/lint-rules.md from the registries.

    python -m teamplay.dsl.docgen [DOCS_FOLDER]

Tests fail when the committed files differ from what this writes.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .diagnostics import RULES
from .vocabulary import FUNCTIONS, SUBJECTS, VALUES, Function


def vocabulary_markdown() -> str:
    lines = [
        "# Vocabulary",
        "",
        "Every built-in name and function of the strategy language. Generated from",
        "`dsl/vocabulary/` by `python -m teamplay.dsl.docgen`; do not edit by hand.",
        "",
        "Types: `number`, `vector` (egocentric, global orientation, metres), `boolean`, `robots`",
        "(a set: `teammates` or `opponents`), `robot` (one robot of a set inside an aggregate,",
        "named `it`; usable wherever a vector is). A unit of `—` means none or mixed.",
        "",
        "## Values",
        "",
        "| name | type | unit | meaning |",
        "|---|---|---|---|",
    ]
    for v in VALUES.values():
        lines.append(f"| `{v.name}` | {v.type} | {v.unit or '—'} | {v.doc} |")
    lines += [
        "",
        "## Functions",
        "",
        "Arguments with a default may be left out or given by keyword (`name=value`).",
        "An argument marked *per robot* is evaluated once for each robot of the set, with",
        "`it` standing for that robot.",
    ]
    assert {f.subject for f in FUNCTIONS.values()} == set(SUBJECTS)
    for subject in SUBJECTS:
        lines += [
            "",
            f"### {subject}",
            "",
            "| call | returns | unit | meaning |",
            "|---|---|---|---|",
        ]
        lines += [_row(f) for f in FUNCTIONS.values() if f.subject == subject]
    return "\n".join(lines) + "\n"


def _row(f: Function) -> str:
    if f.variadic:
        signature = f"{f.name}(x, y, ...)"
    else:
        parts = []
        for p in f.params:
            text = f"{p.name}: {p.type}"
            if not p.required:
                text += f" = {p.default}"
            if p.per_robot:
                text += " *per robot*"
            parts.append(text)
        signature = f"{f.name}({', '.join(parts)})"
    returns = "as the per-robot value" if f.returns == "same" else f.returns
    unit = {
        "same": "as its first argument",
        "per_robot": "as the per-robot value",
        None: "—",
    }.get(f.unit, f.unit)
    return f"| `{signature}` | {returns} | {unit} | {f.doc} |"


def lint_rules_markdown() -> str:
    lines = [
        "# Lint rules",
        "",
        "Every diagnostic of `teamplay lint` (and of the compiler, which reports the same ones).",
        "Generated from `dsl/diagnostics.py` by `python -m teamplay.dsl.docgen`; each example is",
        "also a golden test in `tests/dsl/golden/`.",
        "",
        "| code | name | severity |",
        "|---|---|---|",
    ]
    for r in RULES.values():
        lines.append(f"| [{r.code}](#{r.code.lower()}) | {r.name} | {r.severity} |")
    for r in RULES.values():
        lines += [
            "",
            f"## {r.code}",
            "",
            f"**{r.name}** ({r.severity})",
            "",
            f"What: {r.what}",
            "",
            f"Why: {r.why}",
            "",
            "Example:",
            "",
            "```yaml",
            r.example.rstrip("\n"),
            "```",
        ]
    return "\n".join(lines) + "\n"


def write(folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in (
        ("vocabulary.md", vocabulary_markdown()),
        ("lint-rules.md", lint_rules_markdown()),
    ):
        path = folder / name
        path.write_text(text, encoding="utf-8")
        written.append(path)
    return written


if __name__ == "__main__":  # pragma: no cover
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("docs")
    for path in write(target):
        print(f"wrote {path}")
