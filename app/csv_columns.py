"""Columns as CSV: the one writer of the figures, ``mesh-duality noise --csv`` and the GUI's
File → Export plot data.

A header row of column names, then one row per index; a shorter column is padded with
empty cells. Cells: floats at full precision (``repr``: the same float reads back), NaN as
``nan``, integers as integers, booleans as ``1``/``0``, anything else as its text, quoted
by the :mod:`csv` rules when it holds a comma, a quote or a newline. The file is written
atomically (:func:`core.io.atomic_write`): a failed write leaves the target untouched.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..core.io import atomic_write

Columns = Mapping[str, Sequence[Any] | np.ndarray]
"""Column name → values (a list, a tuple or a 1-D array; lengths may differ)."""


def cell_text(value: Any) -> str:
    """One cell: ``repr`` of a float, an int as an int, a bool as 1/0, else ``str``."""
    if isinstance(value, np.bool_ | bool):
        return "1" if value else "0"
    if isinstance(value, float | np.floating):
        return repr(float(value))
    if isinstance(value, np.integer):
        return str(int(value))
    return str(value)


def columns_csv(columns: Columns) -> str:
    """The CSV text of ``columns`` (see the module docstring)."""
    names = list(columns)
    data = [
        np.asarray(columns[n]).tolist() if isinstance(columns[n], np.ndarray) else list(columns[n])
        for n in names
    ]
    rows = max((len(c) for c in data), default=0)
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(names)
    for i in range(rows):
        writer.writerow([cell_text(c[i]) if i < len(c) else "" for c in data])
    return out.getvalue()


def write_columns_csv(path: str | Path, columns: Columns) -> None:
    """Write ``columns`` to ``path`` as CSV, atomically (an OSError names ``path``)."""
    text = columns_csv(columns)
    atomic_write(Path(path), lambda tmp: tmp.write_text(text, encoding="utf-8"))


def read_columns_csv(path: str | Path) -> dict[str, list[str]]:
    """The columns of a CSV written by :func:`write_columns_csv` (empty cells dropped)."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    names = rows[0]
    return {n: [r[i] for r in rows[1:] if i < len(r) and r[i] != ""] for i, n in enumerate(names)}
