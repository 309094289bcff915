"""Imports of matplotlib that PyVista makes and the window's first picture does not wait for.

Upstream behaviour: PyVista imports ``matplotlib.pyplot`` and
``matplotlib.backends.backend_agg`` (matplotlib's whole drawing stack) at import time
(``pyvista.plotting.colors``, ``pyvista.plotting.charts``) but uses them only when a chart
is made or a theme asks for matplotlib's colour cycler. PyVista's import time is reported
upstream in pyvista/pyvistaqt#736 (closed there: "the vast majority is in pyvista, and
then a lot of that in matplotlib"). The window's first picture needs neither, and in the
start-up's import thread they come in front of it (imports hold the GIL: they cannot
overlap; what this saves: ``docs/compat.md``).

Within :func:`first_picture_imports` an import of one of :data:`DEFERRED` binds a
stand-in: a module that imports the real one the first time an attribute is read from
it, whose names in :data:`DEFERRED` are callables that import it when called. When the
block ends the stand-ins leave ``sys.modules``, so any later import is a plain one; only
the modules imported in the block (PyVista's) still hold them. After the first picture
:func:`finish` imports the real modules and binds them wherever a stand-in was bound, so
every module then holds what a plain import would have given it.

Written against PyVista 0.44–0.49 (run with 0.49.3; the names :data:`DEFERRED` lists are
what its modules import from them) and matplotlib 3.8–3.11 (run with 3.11.2); outside
:data:`TESTED`, with PyVista imported already, or when :func:`app._compat.enabled` says
no, the block imports plainly. Used by the window's start-up (``app/gui/startup.py``)
only. (PyVista's ``pooch`` and, where mypy is installed, ``mypy.nodes`` were deferred
too, and are no longer: each saved under 0.1 s, ``docs/compat.md``.)
"""

from __future__ import annotations

import importlib
import importlib.metadata
import importlib.util
import sys
import threading
import types
from collections.abc import Iterator
from contextlib import contextmanager

from . import enabled, within

TESTED: dict[str, tuple[tuple[int, ...], tuple[int, ...]]] = {
    "pyvista": ((0, 44), (0, 50)),
    "matplotlib": ((3, 8), (3, 12)),
}
"""The versions ``[low, high)`` of the importer (PyVista) and of the deferred library
this was written and tested against."""
DEFERRED: dict[str, tuple[str, ...]] = {
    "matplotlib.pyplot": (),
    "matplotlib.backends.backend_agg": ("FigureCanvasAgg",),
}
"""Deferred modules, with the names imported from them by ``from … import`` at PyVista's
import time (only ever called later: ``FigureCanvasAgg(figure)`` in a chart)."""

_lock = threading.Lock()
_stand_ins: list[DeferredModule] = []
"""Stand-ins still bound somewhere: :func:`finish` replaces them."""
_holders: list[str] = []
"""The modules imported within the block: the only ones that can hold a stand-in."""


class DeferredModule(types.ModuleType):
    """Stands for a module not imported yet; the first attribute read imports the real
    module and answers from it."""

    def __getattr__(self, name: str):  # only for attributes the stand-in lacks
        if name.startswith("__") and name.endswith("__") and name != "__all__":
            # probes such as ``__path__`` (packages only) or ``__wrapped__`` (PySide's
            # import hook reads every imported module's source): these modules have none
            raise AttributeError(name)
        return getattr(_real(self), name)


class DeferredName:
    """Stands for ``module.name`` (a class, say) imported from a deferred module; calling
    it imports the module and calls the real one."""

    def __init__(self, module: DeferredModule, name: str) -> None:
        self.module, self.name = module, name

    def __call__(self, *args, **kwargs):
        return getattr(_real(self.module), self.name)(*args, **kwargs)

    def __repr__(self) -> str:
        return f"<deferred {self.module.__name__}.{self.name}>"


def _stand_in(name: str, names: tuple[str, ...]) -> DeferredModule:
    spec = importlib.util.find_spec(name)  # finds the file; runs nothing
    if spec is None:
        raise ModuleNotFoundError(f"no module named {name!r}", name=name)
    module = DeferredModule(name)
    module.__spec__ = spec
    module.__loader__ = spec.loader
    module.__file__ = spec.origin  # read by module scanners (PySide's signature loader)
    module.__package__ = spec.parent
    for attribute in names:
        setattr(module, attribute, DeferredName(module, attribute))
    return module


def _unbind(stand_in: DeferredModule) -> None:
    """Take ``stand_in`` out of ``sys.modules`` and off its package, if it is there."""
    name = stand_in.__name__
    if sys.modules.get(name) is stand_in:
        del sys.modules[name]
    parent_name, _, child = name.rpartition(".")
    parent = sys.modules.get(parent_name) if parent_name else None
    if parent is not None and parent.__dict__.get(child) is stand_in:
        delattr(parent, child)


def _real(stand_in: DeferredModule) -> types.ModuleType:
    """The real module ``stand_in`` stands for (imported now if it is not yet)."""
    _unbind(stand_in)  # used within the block: a plain import from now on
    return importlib.import_module(stand_in.__name__)


@contextmanager
def first_picture_imports() -> Iterator[None]:
    """Import what the first picture needs (VTK, PyVista, the first tab) within this
    block: the modules of :data:`DEFERRED` are stand-ins meanwhile (see the module's
    docstring). A module already imported is left as it is; with the patch switched off,
    PyVista imported already, or PyVista or matplotlib outside :data:`TESTED`, the block
    imports plainly."""
    if (
        not enabled("imports")
        or "pyvista" in sys.modules
        or not all(_tested(name) for name in TESTED)
    ):
        yield
        return
    before = set(sys.modules)
    installed = []
    for name, names in DEFERRED.items():
        if name in sys.modules:
            continue
        parent_name, _, child = name.rpartition(".")
        # (a package's parent: PyVista imports it anyway)
        parent = importlib.import_module(parent_name) if parent_name else None
        try:
            stand_in = _stand_in(name, names)
        except ModuleNotFoundError:  # not installed: PyVista then imports without it too
            continue
        sys.modules[name] = stand_in
        if parent is not None:
            setattr(parent, child, stand_in)  # what ``import package.module`` binds
        installed.append(stand_in)
    with _lock:
        _stand_ins.extend(installed)
    try:
        yield
    finally:
        for stand_in in installed:
            _unbind(stand_in)
        with _lock:
            _holders.extend(name for name in list(sys.modules) if name not in before)


def _tested(distribution: str) -> bool:
    """Whether ``distribution`` is installed within its :data:`TESTED` range."""
    try:
        version = importlib.metadata.version(distribution)
    except importlib.metadata.PackageNotFoundError:
        return False
    return within(version, *TESTED[distribution])


def pending() -> bool:
    """Whether some module still holds a stand-in (:func:`finish` not called yet)."""
    return bool(_stand_ins)


def finish() -> None:
    """Import the real modules behind the stand-ins and bind them (and their names)
    wherever a stand-in was bound. Safe from any thread, and again."""
    with _lock:
        stand_ins, holders = list(_stand_ins), list(_holders)
    if not stand_ins:
        return
    replacements: dict[int, object] = {}
    for stand_in in stand_ins:
        real = _real(stand_in)
        replacements[id(stand_in)] = real
        for name in DEFERRED.get(stand_in.__name__, ()):
            replacements[id(stand_in.__dict__[name])] = getattr(real, name)
    for name in holders:
        holder = sys.modules.get(name)
        if type(holder) is not types.ModuleType:  # (exact: never a lazy module's load)
            continue
        namespace = holder.__dict__
        for key, value in list(namespace.items()):
            if type(value) in (DeferredModule, DeferredName) and id(value) in replacements:
                namespace[key] = replacements[id(value)]
    with _lock:
        for stand_in in stand_ins:
            if stand_in in _stand_ins:
                _stand_ins.remove(stand_in)
        if not _stand_ins:
            _holders.clear()
