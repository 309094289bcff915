"""app.schema: the checkers of shared files (issue 32) say what is wrong in plain words."""

from __future__ import annotations

import math

import pytest

from mesh_duality.app.schema import (
    Bool,
    Choice,
    Float,
    Int,
    Maybe,
    Press,
    SchemaError,
    Table,
    Text,
    Vector3,
    check_depth,
    nesting_depth,
)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (1e30, "k: must be a whole number from 0 to 100, got 1e+30"),
        (math.inf, "k: must be a whole number from 0 to 100, got inf"),
        (math.nan, "k: must be a whole number from 0 to 100, got nan"),
        (2.5, "k: must be a whole number from 0 to 100, got 2.5"),
        (True, "k: must be a whole number from 0 to 100, got true"),
        ("3", "k: must be a whole number from 0 to 100, got '3'"),
        (-1, "k: must be a whole number from 0 to 100, got -1"),
    ],
)
def test_int_refuses_what_is_not_a_whole_number_in_range(value, message):
    with pytest.raises(SchemaError) as info:
        Int(0, 100).check(value, "k")
    assert str(info.value) == message and info.value.field == "k"


def test_int_takes_a_whole_float_and_gives_an_int():
    assert Int(0, 100).check(10.0, "k") == 10 and type(Int(0, 100).check(10.0, "k")) is int
    assert Int(0, 2**31 - 1).words() == "a whole number from 0 to 2147483647"


def test_float_ranges_and_finiteness():
    lam = Float(0.0, 2.0, low_open=True)
    assert lam.check(1, "lambda") == 1.0
    with pytest.raises(
        SchemaError, match=r"^lambda: must be a number above 0 and at most 2, got 0$"
    ):
        lam.check(0, "lambda")
    with pytest.raises(SchemaError, match=r"^mu: must be a finite number, got nan$"):
        Float(-1.0, 0.0).check(math.nan, "mu")
    with pytest.raises(SchemaError, match=r"^mu: must be a number from -1 to 0, got 2.0$"):
        Float(-1.0, 0.0).check(2.0, "mu")


def test_other_checkers():
    assert Bool().check(False, "b") is False
    with pytest.raises(SchemaError, match="must be true or false, got 1"):
        Bool().check(1, "b")
    with pytest.raises(SchemaError, match=r"can only be true \(press it\), got false"):
        Press().check(False, "run")
    with pytest.raises(SchemaError, match="must be one of 'a', 'b', got 'c'"):
        Choice(("a", "b")).check("c", "x")
    with pytest.raises(SchemaError, match="is 5 characters long, more than the limit of 4"):
        Text(4).check("abcde", "t")
    assert Maybe(Int(0, 1)).check(None, "m") is None
    assert Vector3().check([1, 2, 3], "p") == (1.0, 2.0, 3.0)
    with pytest.raises(SchemaError, match=r"^p.2: must be a finite number, got inf$"):
        Vector3().check([1, 2, math.inf], "p")
    with pytest.raises(SchemaError, match="must be an array of 3 numbers, got an array"):
        Vector3().check([1, 2], "p")


def test_table_names_the_missing_and_the_unknown_key():
    table = Table({"a": Int(0, 1), "b": Bool()}, required=("a",))
    assert table.check({"a": 1}, "t") == {"a": 1}
    with pytest.raises(SchemaError, match=r"^t.a: is missing$"):
        table.check({"b": True}, "t")
    with pytest.raises(SchemaError, match=r"^t.c: is not a known key \(known: a, b\)$"):
        table.check({"a": 0, "c": 1}, "t")
    with pytest.raises(SchemaError, match=r"^t: must be a table, got an array$"):
        table.check([1], "t")


def test_nesting_depth_ignores_strings_and_comments():
    assert nesting_depth('{"a": [1, [2, {"b": 3}]]}') == 4
    assert nesting_depth('{"a": "[[[[[[[[[[[[[[[[[[[[[[[["}') == 1
    assert nesting_depth('{"a": "\\"[[[[["}') == 1
    toml = 'x = 1 # [[[[[[[[[[[[[[[[[[[[[\ny = \'[[[[[[[[[[[[[[[[[[[[[[\'\nz = """\n[[[[[[[[\n"""\n'
    assert nesting_depth(toml, toml=True) == 0
    assert nesting_depth("[[step]]\nparams = { a = [1, 2] }\n", toml=True) == 2
    assert nesting_depth("[" * 5000, limit=16) == 17  # (stops as soon as the limit is passed)
    with pytest.raises(SchemaError, match="nested more than 16 levels deep"):
        check_depth('{"a": ' + "[" * 17 + "]" * 17 + "}")
    check_depth('{"a": ' + "[" * 15 + "]" * 15 + "}")
