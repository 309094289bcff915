"""Shared output helpers: JSON with ``schema_version``, plain-text tables, warnings."""

from __future__ import annotations

import json
import sys
from typing import Any

from app.json_values import plain

SCHEMA_VERSION = 1
"""Every ``--json`` output carries this; bump it when a key changes meaning."""


def emit_json(payload: dict[str, Any]) -> None:
    """Print ``payload`` as JSON with ``schema_version`` first; NaN/inf become null."""
    data = {"schema_version": SCHEMA_VERSION, **plain(payload)}
    json.dump(data, sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


def warn(message: str) -> None:
    print(f"warning: {message}", file=sys.stderr)
