"""PySide6's per-import source scan, made cheap.

Upstream behaviour: importing ``PySide6.QtCore`` replaces ``builtins.__import__`` with a
hook that serves PySide's opt-in ``from __feature__ import snake_case, true_property``.
After *every* module imported from then on it records whether the module's source
mentions ``PySide6`` (``shibokensupport.feature.feature_imported``), and it finds out
with :func:`inspect.getsource`: the file through :mod:`linecache` and, for each new file,
:func:`inspect.getmodule`, which walks every module in ``sys.modules``. The 3D stack and
the panels are ~690 modules imported after Qt, so the scan grows with the square of the
count (the same cost is traced in napari/napari#8584, "Very slow startup": PySide6's
``__feature__`` start-up tax).

:func:`lighten` swaps PySide's private ``_mod_uses_pyside`` for one that reads the
module's file and looks for the same bytes. A compiled extension module has no source, as
PySide's scan finds after its walk; anything else (a module in a zip, say) goes to
PySide's own. The answers are the same: the feature table PySide builds over the
application's imports is equal, module by module, with and without it
(``tests/gui/test_compat_pyside.py``).

Written against PySide6 6.6–6.12 (run with 6.12.1); outside :data:`TESTED`, when
``shibokensupport.feature`` or its ``_mod_uses_pyside`` is missing, or when
:func:`app._compat.enabled` says no, nothing is swapped and PySide's own scan runs.
Applied by the window's entry point (:func:`app.gui.application.run_application`) only.
Measured gain and the decision to keep it: ``docs/compat.md``.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from importlib.machinery import EXTENSION_SUFFIXES
from types import ModuleType

from . import enabled, within

TESTED = ((6, 6), (6, 13))
"""The PySide6 versions ``[low, high)`` the swap was written and tested against."""
FEATURE_MODULE = "shibokensupport.feature"
"""Where PySide keeps the hook's helpers (loaded with ``PySide6.QtCore``)."""
_EXTENSIONS = tuple(EXTENSION_SUFFIXES)


def lighten() -> bool:
    """Make PySide's per-import scan read the file instead of :func:`inspect.getsource`.

    Call it after PySide6 is imported. Returns whether the scan was swapped (``False``
    when switched off, outside :data:`TESTED`, when this PySide has no such scan, or when
    it is swapped already)."""
    if not enabled("pyside"):
        return False
    pyside = sys.modules.get("PySide6")
    if pyside is None or not within(getattr(pyside, "__version__", "0"), *TESTED):
        return False
    feature = sys.modules.get(FEATURE_MODULE)
    original = getattr(feature, "_mod_uses_pyside", None)
    if feature is None or not callable(original) or hasattr(original, "pyside_own"):
        return False
    feature._mod_uses_pyside = _file_scan(original)
    return True


def _file_scan(pyside_own: Callable[[ModuleType], bool]) -> Callable[[ModuleType], bool]:
    def mod_uses_pyside(module: ModuleType) -> bool:
        """Whether ``module``'s source mentions PySide6 (as PySide's own scan answers)."""
        path = getattr(module, "__file__", None)
        if isinstance(path, str):
            if path.endswith(".py"):
                try:
                    with open(path, "rb") as file:
                        return b"PySide6" in file.read()
                except OSError:
                    pass
            elif path.endswith(_EXTENSIONS):
                return False  # as PySide's own finds: no source (binary text)
        return pyside_own(module)

    mod_uses_pyside.pyside_own = pyside_own  # type: ignore[attr-defined]
    return mod_uses_pyside
