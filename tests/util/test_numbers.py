"""Numbers in YAML files: what a scientist writes is a number, and no literal overflows."""

from __future__ import annotations

import math

import pytest

from teamplay.util.errors import SourceError
from teamplay.util.numbers import Range
from teamplay.util.yamlsource import load_yaml


@pytest.mark.parametrize(
    "text, value",
    [
        ("1e-3", 1e-3),
        ("1E5", 1e5),
        ("+2e+3", 2e3),
        ("-.5e1", -5.0),
        ("1.5E-2", 0.015),
        ("1.0e-3", 1e-3),
        (".inf", math.inf),
        ("-.inf", -math.inf),
        ("12", 12),
    ],
)
def test_numbers_as_scientists_write_them(text, value):
    read = load_yaml(f"x: {text}\n", "f.yaml")["x"]
    assert read == value and type(read) is type(value)


def test_a_quoted_exponent_stays_text():
    assert load_yaml("x: '1e-3'\n", "f.yaml")["x"] == "1e-3"


@pytest.mark.parametrize(
    "literal",
    ["9" * 400, "9" * 5000, "-" + "9" * 400, "1e400", "-1e999", "0x" + "f" * 3000, "1" + "0" * 301],
)
def test_a_number_past_float_range_is_one_error_with_its_place(literal):
    with pytest.raises(SourceError) as caught:
        load_yaml(f"a: 1\nx: {literal}\n", "f.yaml")
    assert "out of range; numbers are between -1e300 and 1e300" in caught.value.message
    assert str(caught.value.place) == "f.yaml:2:4"


def test_the_largest_number_is_read():
    assert load_yaml("x: 1e300\ny: -1" + "0" * 300 + "\n", "f.yaml") == {
        "x": 1e300,
        "y": -(10**300),
    }


def test_a_range_names_its_bounds_and_refuses_nan():
    step = Range(0.001, 1.0, "s")
    assert step.problem(0.05) is None
    assert step.problem(1e-9) == "must be a number from 0.001 to 1 s, got 1e-09"
    assert step.problem(math.nan) == "must be a number from 0.001 to 1 s, got .nan"
    assert step.problem(True) == "must be a number from 0.001 to 1 s, got True"
    duration = Range(0.0, 86_400.0, "s", low_open=True)
    assert duration.problem(0.0) == "must be a number greater than 0 and at most 86400 s, got 0"
    assert duration.problem(math.inf) is not None
    assert Range(0.0, math.inf).problem(math.inf) is None
    assert Range(1, 10, whole=True).problem(2.5) == "must be a whole number from 1 to 10, got 2.5"
