"""Model files as input: each damaged or hostile file is one clear line, exit 2, with the
structure and sizes checked before anything is allocated."""

from __future__ import annotations

import io
import json
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest

from teamplay.learn.qlambda import QLambda
from teamplay.util.errors import ModelError
from tests.bounded import run_bounded

SHIPPED = Path(__file__).parents[2] / "strategies" / "models" / "market-ql.npz"


def _parts():
    with np.load(SHIPPED, allow_pickle=False) as data:
        return json.loads(str(data["meta"])), data["weights"], data["index"]


def _write(path: Path, meta, weights, index) -> Path:
    np.savez_compressed(path, weights=weights, index=index, meta=np.array(json.dumps(meta)))
    return path


def _damaged(tmp_path: Path, kind: str) -> Path:
    meta, weights, index = _parts()
    path = tmp_path / "m.npz"
    if kind.startswith("no "):
        del meta[kind[3:]]
    elif kind == "2-D weights":
        weights = weights.reshape(1, -1)
    elif kind == "string weights":
        weights = np.array(["a"] * weights.size)
    elif kind == "nan weights":
        weights = weights.copy()
        weights[3] = np.nan
    elif kind == "table_size 1e12":
        meta["settings"]["table_size"] = 10**12
    elif kind == "float index table":
        index = index.astype(float)
    elif kind == "1-D index table":
        index = index.ravel()
    elif kind == "header a list":
        meta = [1, 2]
    elif kind == "deep header":
        path.write_bytes(b"")
        np.savez_compressed(path, weights=weights, index=index, meta=np.array("[" * 100_000))
        return path
    elif kind == "corrupt body":
        shutil.copy(SHIPPED, path)
        raw = bytearray(path.read_bytes())
        raw[200:400] = bytes(200)
        path.write_bytes(bytes(raw))
        return path
    elif kind == "corrupt deflate":
        shutil.copy(SHIPPED, path)
        raw = bytearray(path.read_bytes())
        middle = len(raw) // 2
        raw[middle : middle + 64] = bytes(range(64))
        path.write_bytes(bytes(raw))
        return path
    elif kind == "not a zip":
        path.write_bytes(b"\x93NUMPY junk")
        return path
    elif kind == "pickled":
        np.savez(path, weights=np.array([object()], dtype=object), index=index, meta=np.array("{}"))
        return path
    return _write(path, meta, weights, index)


KINDS = {
    "no settings": "the header has no `settings`",
    "no actions": "the header has no `actions`",
    "no features": "the header has no `features`",
    "no tiles_used": "the header has no `tiles_used`",
    "no overflowed": "the header has no `overflowed`",
    "2-D weights": "weights must be one row of floats",
    "string weights": "weights must be one row of floats",
    "nan weights": "some weights are nan or infinite",
    "table_size 1e12": "table_size must be a whole number from 1 to 16777216",
    "float index table": "the index table must be rows of whole numbers",
    "1-D index table": "the index table must be rows of whole numbers",
    "header a list": "its header is not a mapping",
    "deep header": "its header is not JSON",
    "corrupt body": "",
    "corrupt deflate": "",
    "not a zip": "not a teamplay model",
    "pickled": "holds object",
}


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_a_damaged_model_is_one_clear_error(tmp_path, kind):
    path = _damaged(tmp_path, kind)
    with pytest.raises(ModelError) as caught:
        QLambda.load(path)
    assert str(caught.value.place) == str(path)
    assert KINDS[kind] in caught.value.message


@pytest.mark.parametrize("kind", ["nan weights", "float index table", "table_size 1e12"])
def test_a_match_with_a_damaged_model_is_one_line_and_exit_2(tmp_path, kind):
    path = _damaged(tmp_path, kind)
    code, lines, _ = run_bounded(
        ["match", f"market-ql={path}", "static", "--duration", "1", "--quiet"]
    )
    assert code == 2 and len(lines) == 1, lines
    assert lines[0].startswith(f"teamplay: error: {path}") and KINDS[kind] in lines[0]


def test_a_zip_bomb_is_refused_before_it_is_unpacked(tmp_path):
    """512 MB of zeros in a file of a few MB: refused from the zip's own sizes, memory low."""
    meta, _, index = _parts()
    path = tmp_path / "bomb.npz"
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": (64 << 20,)}
    )
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as archive:
        with archive.open("weights.npy", "w", force_zip64=True) as member:
            member.write(header.getvalue())
            zeros = bytes(1 << 20)
            for _ in range(512):
                member.write(zeros)
        buffer = io.BytesIO()
        np.save(buffer, index)
        archive.writestr("index.npy", buffer.getvalue())
        buffer = io.BytesIO()
        np.save(buffer, np.array(json.dumps(meta)))
        archive.writestr("meta.npy", buffer.getvalue())
    assert path.stat().st_size < 4 << 20
    code, lines, peak = run_bounded(
        ["match", f"market-ql={path}", "static", "--duration", "1", "--quiet"]
    )
    assert code == 2 and len(lines) == 1, lines
    assert "`weights` unpacks to 536871040 bytes; the limit is" in lines[0]
    assert peak < 300, f"peak memory {peak} MB"


def test_the_shipped_model_still_loads():
    learner = QLambda.load(SHIPPED)
    assert learner.weights.size == learner.settings.table_size
