"""What `pip install teamplay` (a wheel, not the editable install the tests run on) ships."""

from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SETUP = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def _folders() -> dict[str, Path]:
    """Every folder the layout ships (packages and data folders), by its import name."""
    out = {}
    for name, top in SETUP["package-dir"].items():
        for folder in [ROOT / top, *(ROOT / top).rglob("*")]:
            if not folder.is_dir() or "__pycache__" in folder.parts:
                continue
            relative = folder.relative_to(ROOT / top)
            out[".".join([name, *relative.parts])] = folder
    return out


def test_every_package_folder_is_declared():
    assert sorted(_folders()) == sorted(SETUP["packages"])


def test_every_data_file_a_package_reads_is_declared():
    """Files other than Python and C sources ride along only when package-data names them."""
    data = SETUP["package-data"]
    for name, folder in _folders().items():
        for path in folder.iterdir():
            if path.is_dir() or path.suffix in {".py", ".c", ".h", ".so", ".pyc"}:
                continue
            patterns = data.get(name, [])
            assert any(path.match(p) for p in patterns), f"{path} is not in {name}'s package-data"
