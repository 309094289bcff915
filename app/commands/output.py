"""Shared output helpers: JSON with ``schema_version``, plain-text tables, warnings."""

from __future__ import annotations

import json
import sys
from collections.abc import Iterable
from typing import Any

from ...core.mesh import TriMesh
from ...core.table1 import CLASS_NAMES, CLASS_RANGES
from ..json_values import plain

SCHEMA_VERSION = 1
"""Every ``--json`` output carries this; bump it when a key changes meaning."""


def emit_json(payload: dict[str, Any]) -> None:
    """Print ``payload`` as JSON with ``schema_version`` first; NaN/inf become null."""
    data = {"schema_version": SCHEMA_VERSION, **plain(payload)}
    json.dump(data, sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


def warn(message: str) -> None:
    print(f"warning: {message}", file=sys.stderr)


def warn_problems(mesh: TriMesh, prefix: str = "") -> None:
    """One ``warning:`` line for each of ``mesh.warnings()`` (suspicious but valid)."""
    for problem in mesh.warnings():
        warn(prefix + problem.message)


def print_fields(fields: Iterable[tuple[str, object]], width: int) -> None:
    """One line per ``(label, value)``: the label in a column ``width`` characters wide,
    then the value."""
    for label, value in fields:
        print(f"{label:<{width}}{value}")


def print_table1(heading: str, counts: dict[str, int]) -> None:
    """``heading``, then one line per Table 1 class: its name, its range of k, ``counts``."""
    print(heading)
    for name in CLASS_NAMES:
        print(f"  {name:<7} {CLASS_RANGES[name]:<10} {counts[name]}")
