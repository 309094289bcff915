"""qtpy's QtCore, QtGui and QtWidgets for PySide6, each name looked up when first used.

Upstream behaviour: pyvistaqt (the 3D views) imports its Qt classes through qtpy. qtpy's
QtCore, QtGui and QtWidgets begin with ``from PySide6.QtX import *``, which makes every
class of those modules at once (PySide6 otherwise makes a class the first time it is
used), and then patch Qt 5 spellings onto PySide6's classes (``exec_``,
``Qt.MidButton`` …) that neither pyvistaqt nor this application uses: ~0.15 s of the
window's start-up, for the few dozen classes pyvistaqt takes.

When qtpy's binding is PySide6, :func:`install` puts modules in front of those three
(in ``sys.modules`` and on the ``qtpy`` package) that answer each name from the PySide6
module qtpy takes it from, on first use: QtGui also from QtOpenGL, and QtWidgets also the
classes Qt 6 moved out of it (QAction, QActionGroup, QShortcut, QUndoCommand,
QOpenGLWidget), as qtpy does. qtpy's package and its other modules are the real ones.

Written against qtpy 2.4 (run with 2.4.3: the names :data:`MOVED` are those its three
modules take from elsewhere for PySide6); outside :data:`TESTED`, when qtpy's binding is
not PySide6, when one of the three is imported already, or when
:func:`app._compat.enabled` says no, qtpy is left as it is. Applied by the window's entry
point (:func:`app.gui.application.run_application`) only, before the views import
pyvistaqt; importing the views leaves qtpy alone. Measured gain and the decision to keep
it: ``docs/compat.md``.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import types

from . import enabled, within

TESTED = ((2, 4), (2, 5))
"""The qtpy versions ``[low, high)`` the lazy modules were written and tested against."""
SOURCES: dict[str, tuple[str, ...]] = {
    "QtCore": ("PySide6.QtCore",),
    "QtGui": ("PySide6.QtGui", "PySide6.QtOpenGL"),
    "QtWidgets": ("PySide6.QtWidgets",),
}
"""The PySide6 modules each qtpy module takes all the names of (its star imports)."""
MOVED: dict[str, dict[str, str]] = {
    "QtGui": {"QFileSystemModel": "PySide6.QtWidgets"},
    "QtWidgets": {
        "QAction": "PySide6.QtGui",
        "QActionGroup": "PySide6.QtGui",
        "QShortcut": "PySide6.QtGui",
        "QUndoCommand": "PySide6.QtGui",
        "QOpenGLWidget": "PySide6.QtOpenGLWidgets",
    },
}
"""The single names a qtpy module takes from elsewhere (classes Qt 6 moved)."""


class QtNames(types.ModuleType):
    """A qtpy module whose names are read from PySide6 modules the first time they are
    asked for (and kept: the next read is a plain attribute)."""

    def __init__(self, name: str, sources: tuple[str, ...], moved: dict[str, str]) -> None:
        super().__init__(name)
        self._sources = sources
        self._moved = moved

    def __getattr__(self, name: str):  # only for the names not read yet
        if name == "__all__":
            names = {n for s in self._sources for n in dir(importlib.import_module(s))}
            return sorted(n for n in names | set(self._moved) if not n.startswith("_"))
        if name.startswith("__") and name.endswith("__"):
            raise AttributeError(name)  # module probes (``__path__``, ``__wrapped__`` …)
        moved = self._moved.get(name)
        for source in (moved,) if moved else self._sources:
            value = getattr(importlib.import_module(source), name, _MISSING)
            if value is not _MISSING:
                setattr(self, name, value)
                return value
        raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")


_MISSING = object()


def install() -> bool:
    """Put the lazy QtCore, QtGui and QtWidgets in front of qtpy's when qtpy is installed,
    within :data:`TESTED`, its binding is PySide6 and none of the three is imported yet;
    returns whether it did (otherwise qtpy stays as it is)."""
    if (
        not enabled("qtpy")
        or importlib.util.find_spec("qtpy") is None
        or any(f"qtpy.{name}" in sys.modules for name in SOURCES)
    ):
        return False
    import qtpy  # the package alone: it picks the binding (PySide6 is imported already)

    if not getattr(qtpy, "PYSIDE6", False) or not within(
        getattr(qtpy, "__version__", "0"), *TESTED
    ):
        return False
    for name, sources in SOURCES.items():
        full = f"qtpy.{name}"
        module = QtNames(full, sources, MOVED.get(name, {}))
        spec = importlib.util.find_spec(full)  # finds the file; runs nothing
        if spec is not None:
            module.__file__ = spec.origin  # read by module scanners (PySide's signatures)
        module.__package__ = "qtpy"
        sys.modules[full] = module
        setattr(qtpy, name, module)
    return True
