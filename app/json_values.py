"""Plain Python values for JSON: what every ``--json`` output and figure report goes through.

numpy arrays become lists, numpy scalars Python numbers, dict keys strings, tuples lists,
and a non-finite float (NaN, ±inf) becomes ``None`` (printed as ``null``), so that
``json.dump(..., allow_nan=False)`` never fails and never prints ``NaN``.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def plain(value: Any) -> Any:
    """``value`` with every container and number made JSON-ready (NaN and ±inf: None)."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating | float):
        f = float(value)
        return f if np.isfinite(f) else None
    return value
