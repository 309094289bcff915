"""Every patch the application makes to another library, in one place, each guarded.

A patch here works around a cost of a dependency that the project cannot remove through
that library's public API. Each module names the upstream behaviour it works around, the
version range it was written against, and checks the attributes it relies on: outside that
range, or when an attribute is missing, it does nothing and the plain path runs (slower,
never broken). Only the application's entry points apply them (the command line and the
window own their process); ``core`` and a program importing the library get none.

``MESH_DUALITY_NO_COMPAT=1`` turns every patch off (``tests/gui/test_plain_path.py`` opens
the window that way), and :func:`enabled` is what each patch asks; a comma-separated list
of the modules' names (``MESH_DUALITY_NO_COMPAT=qtpy,pyvistaqt``) turns those off only (how
``benchmarks/bench_gui_timeline.py --off`` measures each patch against the plain path). The measured
gains and what was deleted: ``docs/compat.md``.
"""

from __future__ import annotations

import os

ENVIRONMENT = "MESH_DUALITY_NO_COMPAT"


def enabled(name: str | None = None) -> bool:
    """Whether the patches may be applied (not switched off by :data:`ENVIRONMENT`): all of
    them, or with ``name`` (a module of this package: ``"qtpy"``), that one."""
    value = os.environ.get(ENVIRONMENT, "").strip()
    if value.lower() in ("1", "true", "yes"):
        return False
    return name is None or name not in {part.strip() for part in value.split(",")}


def version_tuple(text: str) -> tuple[int, ...]:
    """``"0.61.2"`` → ``(0, 61, 2)``; a suffix such as ``rc1`` or ``.dev0`` ends it."""
    parts = []
    for piece in text.split("."):
        digits = ""
        for char in piece:
            if not char.isdigit():
                break
            digits += char
        if not digits:
            break
        parts.append(int(digits))
        if len(digits) < len(piece):
            break
    return tuple(parts)


def within(version: str, low: tuple[int, ...], high: tuple[int, ...]) -> bool:
    """Whether ``low <= version < high`` (the range a patch was written and tested against)."""
    return low <= version_tuple(version) < high
