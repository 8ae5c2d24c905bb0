"""Reading a model file as input: its structure and sizes are checked before anything is
allocated, so that a damaged or hostile `.npz` is one clear error, never a traceback or a
runaway allocation (a zip bomb, a header that asks for terabytes, a float index table)."""

from __future__ import annotations

import json
import math
import os
import stat
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np
from numpy.lib import format as npy

from teamplay.util.errors import ModelError, Place

MAX_FILE = 256 << 20  # bytes of a model file on disk
MAX_META = 1 << 20  # bytes of its header (JSON)
MAX_WEIGHTS = (1 << 24) * 8 + 4096  # the largest table's weights, as float64, and a header
MAX_INDEX = 64 << 20  # bytes of the index table
MEMBERS = {"weights.npy": MAX_WEIGHTS, "index.npy": MAX_INDEX, "meta.npy": MAX_META}
HEADER_KEYS = ("settings", "actions", "features", "tiles_used", "overflowed")


def read_model(path: Path) -> tuple[dict[str, Any], np.ndarray, np.ndarray]:
    """(header, weights, index table) of a model file, each checked; `ModelError` otherwise."""
    place = Place(str(path))
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise ModelError("no such model file", place) from None
    except OSError as exc:
        raise ModelError(f"cannot read: {exc.strerror}", place) from None
    if not stat.S_ISREG(info.st_mode):
        raise ModelError("not a regular file (a folder, a device or a pipe)", place)
    if info.st_size > MAX_FILE:
        raise ModelError(f"file is {info.st_size} bytes; a model is at most {MAX_FILE}", place)
    try:
        with open(path, "rb") as handle, zipfile.ZipFile(handle) as archive:
            arrays = _members(archive, place)
    except (OSError, EOFError, zipfile.BadZipFile, zipfile.LargeZipFile) as exc:
        raise ModelError(f"not a teamplay model: {exc}", place) from None
    except zlib.error as exc:  # a deflate body that does not unpack
        raise ModelError(f"damaged model file: {exc}", place) from None
    except (ValueError, SyntaxError, RuntimeError, NotImplementedError) as exc:  # npy, zip
        raise ModelError(f"damaged model file: {exc}", place) from None
    return _header(arrays["meta.npy"], place), *_tables(arrays, place)


def _members(archive: zipfile.ZipFile, place: Place) -> dict[str, np.ndarray]:
    infos = {info.filename: info for info in archive.infolist()}
    missing = [name for name in MEMBERS if name not in infos]
    if missing:
        raise ModelError(f"not a teamplay model: it has no `{missing[0][:-4]}`", place)
    out = {}
    for name, limit in MEMBERS.items():
        info = infos[name]
        if info.file_size > limit:
            raise ModelError(
                f"damaged model file: `{name[:-4]}` unpacks to {info.file_size} bytes; "
                f"the limit is {limit}",
                place,
            )
        with archive.open(info) as member:
            try:
                version = npy.read_magic(member)
                one = version == (1, 0)
                shape, _, dtype = (npy.read_array_header_1_0 if one else npy.read_array_header_2_0)(
                    member
                )
            except (OSError, EOFError, zipfile.BadZipFile, zlib.error):
                raise
            except Exception:  # numpy parses the header as Python: any error it may raise
                raise ModelError(
                    f"damaged model file: `{name[:-4]}` has a damaged header", place
                ) from None
        if dtype.hasobject or dtype.kind not in "biufU":
            raise ModelError(f"damaged model file: `{name[:-4]}` holds {dtype}", place)
        count = math.prod(shape)
        if count * dtype.itemsize > info.file_size:  # what it says it holds is not there
            raise ModelError(
                f"damaged model file: `{name[:-4]}` says {shape} of {dtype}, "
                f"more than its {info.file_size} bytes",
                place,
            )
        with archive.open(info) as member:
            out[name] = npy.read_array(member, allow_pickle=False)
    return out


def _header(meta: np.ndarray, place: Place) -> dict[str, Any]:
    if meta.dtype.kind != "U" or meta.ndim != 0:
        raise ModelError("not a teamplay model: its header is not text", place)
    try:
        header = json.loads(str(meta))
    except (ValueError, RecursionError):
        raise ModelError("damaged model file: its header is not JSON", place) from None
    if not isinstance(header, dict):
        raise ModelError("damaged model file: its header is not a mapping", place)
    return header


def check_header(header: dict[str, Any], place: Place) -> None:
    """Every key a model's header must have, each of its kind."""
    for key in HEADER_KEYS:
        if key not in header:
            raise ModelError(f"damaged model file: the header has no `{key}`", place)
    kinds = {
        "settings": dict,
        "actions": int,
        "features": list,
        "tiles_used": int,
        "overflowed": bool,
    }
    for key, kind in kinds.items():
        value = header[key]
        if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
            raise ModelError(
                f"damaged model file: the header's `{key}` is {type(value).__name__}, "
                f"not {kind.__name__}",
                place,
            )
    if not all(isinstance(f, dict) for f in header["features"]):
        raise ModelError("damaged model file: each of the header's `features` is a mapping", place)
    if not 1 <= header["actions"] <= 1000:
        raise ModelError("damaged model file: `actions` must be 1 to 1000", place)
    extra = header.get("extra")
    if extra is not None and not isinstance(extra, dict):
        raise ModelError("damaged model file: the header's `extra` is not a mapping", place)


def _tables(arrays: dict[str, np.ndarray], place: Place) -> tuple[np.ndarray, np.ndarray]:
    weights, index = arrays["weights.npy"], arrays["index.npy"]
    if weights.ndim != 1 or weights.dtype.kind != "f":
        raise ModelError(
            f"damaged model file: weights must be one row of floats, not {weights.shape} of "
            f"{weights.dtype}",
            place,
        )
    if not np.isfinite(weights).all():
        raise ModelError(
            "damaged model file: some weights are nan or infinite (train it again)", place
        )
    if index.ndim != 2 or index.dtype.kind not in "iu":
        raise ModelError(
            f"damaged model file: the index table must be rows of whole numbers, not "
            f"{index.shape} of {index.dtype}",
            place,
        )
    return weights, index
