"""Former home of the dual file formats, now :mod:`core.io.dual` (kept as an alias)."""

from core.io.dual import (
    DUAL_KIND,
    DUAL_SUFFIXES,
    dual_from_lists,
    load_dual,
    register_dual_format,
    save_dual,
)

__all__ = [
    "DUAL_KIND",
    "DUAL_SUFFIXES",
    "dual_from_lists",
    "load_dual",
    "register_dual_format",
    "save_dual",
]
