"""app.csv_columns: the one CSV writer (figures, noise --csv, the GUI's plot export)."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from mesh_duality.app.csv_columns import read_columns_csv, write_columns_csv


def test_cells_are_exact_floats_ints_and_flags_and_short_columns_are_padded(tmp_path):
    path = tmp_path / "t.csv"
    third = 1.0 / 3.0
    write_columns_csv(path, {"x": np.array([third, np.nan]), "k": [np.int64(7)], "ok": [True]})
    assert path.read_text("utf-8") == f"x,k,ok\n{third!r},7,1\nnan,,\n"
    assert float(read_columns_csv(path)["x"][0]) == third  # reads back to the same float


def test_text_with_commas_quotes_and_newlines_is_quoted_and_reads_back(tmp_path):
    path = tmp_path / "t.csv"
    label = 'dual, eq. (8) "λ|μ"\nsecond line'
    write_columns_csv(path, {"name": [label, "plain"]})
    with open(path, newline="", encoding="utf-8") as fh:
        assert list(csv.reader(fh)) == [["name"], [label], ["plain"]]


def test_a_failed_write_leaves_the_target_untouched_and_no_temporary(tmp_path, monkeypatch):
    path = tmp_path / "t.csv"
    path.write_text("keep")

    class Refused(Exception):
        pass

    def broken(self, *args, **kwargs):
        raise Refused

    monkeypatch.setattr("pathlib.Path.write_text", broken)
    with pytest.raises(Refused):
        write_columns_csv(path, {"a": [1.0]})
    monkeypatch.undo()
    assert path.read_text("utf-8") == "keep" and [p.name for p in tmp_path.iterdir()] == ["t.csv"]
