"""Docs follow the code: generated pages are current; every lint code is documented."""

from __future__ import annotations

from pathlib import Path

from teamplay.dsl.diagnostics import RULES
from teamplay.dsl.docgen import lint_rules_markdown, vocabulary_markdown
from teamplay.dsl.vocabulary import FUNCTIONS, VALUES

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_vocabulary_page_is_current():
    assert (DOCS / "vocabulary.md").read_text() == vocabulary_markdown(), (
        "docs/vocabulary.md is stale: run `make docs`"
    )


def test_lint_rules_page_is_current():
    assert (DOCS / "lint-rules.md").read_text() == lint_rules_markdown(), (
        "docs/lint-rules.md is stale: run `make docs`"
    )


def test_every_rule_and_name_is_on_its_page():
    rules = (DOCS / "lint-rules.md").read_text()
    assert all(f"## {code}" in rules for code in RULES)
    vocabulary = (DOCS / "vocabulary.md").read_text()
    assert all(f"`{name}`" in vocabulary for name in VALUES)
    assert all(f"`{name}(" in vocabulary for name in FUNCTIONS)


def test_language_reference_mentions_every_section():
    import re

    from teamplay.dsl.kinds.base import step_keys
    from teamplay.dsl.load.fields import (
        BEHAVIOUR_KEYS,
        FEATURE_KEYS,
        LEARN_KEYS,
        REWARD_KEYS,
        TOP_LEVEL,
    )

    prose = re.sub(r"```.*?```", "", (DOCS / "language.md").read_text(), flags=re.S)
    spans = " ".join(re.findall(r"`[^`\n]+`", prose))
    keys = [*TOP_LEVEL, *BEHAVIOUR_KEYS, *step_keys(), *LEARN_KEYS, *FEATURE_KEYS, *REWARD_KEYS]
    for key in keys:
        assert re.search(rf"\b{key}\b", spans), f"docs/language.md does not explain `{key}`"


def _yaml_blocks(text: str) -> list[str]:
    blocks, inside, current = [], False, []
    for line in text.splitlines():
        if line.startswith("```yaml"):
            inside, current = True, []
        elif line.startswith("```") and inside:
            inside = False
            blocks.append("\n".join(current) + "\n")
        elif inside:
            current.append(line)
    return blocks


def test_every_complete_team_in_the_docs_lints_clean_and_plays(tmp_path):
    from teamplay.dsl.pipeline import check_file, compile_file
    from teamplay.engine.match import Match
    from teamplay.engine.rules import Rules

    found = 0
    for page in [*DOCS.glob("*.md"), DOCS.parent / "README.md"]:
        if page.name == "lint-rules.md":
            continue  # its examples are bad on purpose
        for index, block in enumerate(_yaml_blocks(page.read_text())):
            if not block.startswith("team:"):
                continue
            found += 1
            path = tmp_path / f"{page.stem}-{index}.yaml"
            path.write_text(block)
            assert check_file(path).diagnostics == [], f"{page.name} example {index}"
            team = compile_file(path)
            assert Match(team, team, rules=Rules(duration=5)).run().steps == 101
    assert found >= 1


def test_the_assign_kinds_and_their_records_are_documented_as_the_registry_says():
    from teamplay.dsl.docgen import PARTS, with_part

    for name, source, part in PARTS:
        page = (DOCS / name).read_text()
        assert with_part(page, source, part()) == page, (
            f"docs/{name} is out of date: run `python -m teamplay.dsl.docgen`"
        )
