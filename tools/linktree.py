"""Lay out the `teamplay` package as it is installed, as a tree of links, for tools that read
source files rather than import them (mypy): `python tools/linktree.py DIR` makes DIR/teamplay.

Each top-level folder is a subpackage (pyproject.toml's `package-dir`); the links follow it.
"""

from __future__ import annotations

import shutil
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def link_tree(target: Path) -> Path:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    mapping = config["tool"]["setuptools"]["package-dir"]
    if target.exists():
        shutil.rmtree(target)
    for package, folder in sorted(mapping.items(), key=lambda item: item[0].count(".")):
        place = target.joinpath(*package.split("."))
        if package.count(".") == 0:  # the facade: its files, beside the subpackages' links
            place.mkdir(parents=True)
            for item in (ROOT / folder).iterdir():
                if item.suffix in (".py", ".typed"):
                    (place / item.name).symlink_to(item)
        else:
            place.symlink_to(ROOT / folder, target_is_directory=True)
    return target / "teamplay"


if __name__ == "__main__":
    print(link_tree(Path(sys.argv[1]).resolve()))
