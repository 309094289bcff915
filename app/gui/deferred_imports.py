"""Imports the start-up does not wait for: ``matplotlib.pyplot`` and ``mypy``.

PyVista imports ``matplotlib.pyplot`` (0.2 s) at import time but reads it only when a
chart is made or a theme asks for matplotlib's colour cycler, and its typing helpers
import ``mypy.nodes`` (0.1 s) whenever mypy is installed, only to define a mypy plugin
that mypy itself loads in its own process. Neither is needed for the window's first
picture, and both come in the start-up's import thread, in front of it (the imports
hold the GIL: they cannot overlap).

Within :func:`first_picture_imports`, ``import matplotlib.pyplot`` binds a stand-in
module that imports the real one the first time any of its attributes is read, and mypy
counts as absent (``importlib.util.find_spec("mypy")`` is ``None``). After the first
picture :func:`finish` imports the real ``matplotlib.pyplot`` and puts it wherever the
stand-in was bound, so from then on every module holds the real one, as after a plain
import. The app never imports mypy; a process that does later gets the real one.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import threading
import types
from collections.abc import Iterator
from contextlib import contextmanager

DEFERRED = "matplotlib.pyplot"
HIDDEN = "mypy"

_lock = threading.RLock()


class DeferredModule(types.ModuleType):
    """Stands in ``sys.modules`` for a module not imported yet; the first attribute read
    imports the real module (:func:`finish`) and answers from it."""

    def __getattr__(self, name: str):  # only for attributes the stand-in lacks
        if name == "__path__":  # asked of packages only; a plain module has none
            raise AttributeError(name)
        return getattr(finish(), name)


def _stand_in(name: str) -> DeferredModule:
    spec = importlib.util.find_spec(name)  # finds the file; runs nothing
    if spec is None:
        raise ModuleNotFoundError(f"no module named {name!r}", name=name)
    module = DeferredModule(name)
    module.__spec__ = spec
    module.__loader__ = spec.loader
    module.__file__ = spec.origin  # read by module scanners (PySide's signature loader)
    module.__package__ = spec.parent
    return module


@contextmanager
def first_picture_imports() -> Iterator[None]:
    """Import what the first picture needs (VTK, PyVista, the first tab) within this
    block: ``matplotlib.pyplot`` is deferred and mypy hidden meanwhile (see the module's
    docstring). A module already imported is left as it is."""
    hide = HIDDEN not in sys.modules
    with _lock:
        if DEFERRED not in sys.modules:
            parent_name, _, child = DEFERRED.rpartition(".")
            parent = importlib.import_module(parent_name)  # PyVista needs it anyway
            stand_in = _stand_in(DEFERRED)
            sys.modules[DEFERRED] = stand_in
            setattr(parent, child, stand_in)  # what ``import matplotlib.pyplot`` binds
    if hide:
        sys.modules[HIDDEN] = None  # type: ignore[assignment]  # find_spec then says absent
    try:
        yield
    finally:
        if hide and HIDDEN in sys.modules and sys.modules[HIDDEN] is None:
            del sys.modules[HIDDEN]


def pending() -> bool:
    """Whether the real ``matplotlib.pyplot`` is still to be imported."""
    return isinstance(sys.modules.get(DEFERRED), DeferredModule)


def finish() -> types.ModuleType:
    """Import the real ``matplotlib.pyplot`` if a stand-in holds its place, and bind it
    wherever the stand-in was bound; return it. Safe from any thread, and again."""
    with _lock:
        module = sys.modules.get(DEFERRED)
        if not isinstance(module, DeferredModule):
            return importlib.import_module(DEFERRED)
        stand_in = module
        del sys.modules[DEFERRED]
        parent_name, _, child = DEFERRED.rpartition(".")
        parent = sys.modules[parent_name]
        if getattr(parent, child, None) is stand_in:
            delattr(parent, child)
        try:
            real = importlib.import_module(DEFERRED)
        except BaseException:
            sys.modules[DEFERRED] = stand_in
            setattr(parent, child, stand_in)
            raise
        # every module that bound the stand-in (pyvista's colours and charts) holds the
        # real module from now on, as if it had imported it itself
        for holder in list(sys.modules.values()):
            if not isinstance(holder, types.ModuleType) or holder is stand_in:
                continue
            namespace = holder.__dict__
            for key, value in list(namespace.items()):
                if value is stand_in:
                    namespace[key] = real
        return real
