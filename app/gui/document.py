"""The document: the current mesh and everything derived from it; views observe it.

A document holds one mesh and results keyed by name (``"reconstruction"``, ``"noise"``,
``"smoothing"``, …). Loading a mesh replaces every result; a failed load changes nothing.
Views and panels connect to the signals and never keep their own copy of the mesh, so
linked views cannot drift apart.
"""

from __future__ import annotations

from concurrent.futures import Future
from pathlib import Path
from typing import Any

from PySide6.QtCore import QObject, Signal

from ...core.dual import DualMesh, dual_mesh
from ...core.mesh import TriMesh


class Document(QObject):
    """Current mesh, its dual and named results, with change signals."""

    mesh_changed = Signal()
    """A new mesh (new topology): every view rebuilds."""
    geometry_changed = Signal()
    """Same faces, moved points (vertex editing): views update points in place."""
    result_changed = Signal(str)
    """A named result was set or cleared."""

    def __init__(self) -> None:
        super().__init__()
        self._mesh: TriMesh | None = None
        self.path: Path | None = None
        self.results: dict[str, Any] = {}
        self._dual: DualMesh | Future | None = None
        self._datasets: tuple[TriMesh, dict[str, Any]] | None = None
        """The mesh's view datasets built off the GUI thread, until a view takes them."""
        self.modified = False

    @property
    def mesh(self) -> TriMesh | None:
        return self._mesh

    @property
    def dual(self) -> DualMesh | None:
        """The barycentric dual of the current mesh, built once per mesh (waiting for it
        if a thread is still building it)."""
        if isinstance(self._dual, Future):
            self._dual = self._dual.result()
        if self._mesh is not None and self._dual is None:
            self._dual = dual_mesh(self._mesh)
        return self._dual

    def dual_ready(self) -> bool:
        """Whether :attr:`dual` answers without waiting for a thread."""
        return not isinstance(self._dual, Future) or self._dual.done()

    def set_mesh(
        self,
        mesh: TriMesh,
        path: Path | None = None,
        dual: DualMesh | Future | None = None,
        datasets: dict[str, Any] | None = None,
    ) -> None:
        """Replace the mesh. ``dual``: its dual, when already built off the GUI thread, or
        a future of it still being built there (the primal can be drawn meanwhile).
        ``datasets``: view datasets of this mesh built off the GUI thread too, by name
        (``"surface"``: :func:`app.scene.primal.primal_polydata`; ``"dual faces"``:
        :func:`app.scene.dual.dual_polydata` in the paper's palette, with corners), each
        a dataset or a future of one, for the view that shows it (:meth:`take_dataset`)."""
        self._mesh = mesh
        self._dual = dual
        self._datasets = (mesh, dict(datasets)) if datasets else None
        self.path = path
        self.results.clear()
        self.modified = False
        self.mesh_changed.emit()

    def file_name(self, unnamed: str) -> str:
        """The name of the mesh's file, or ``unnamed`` for a mesh not read from one."""
        return self.path.name if self.path else unnamed

    def dataset_pending(self, name: str) -> bool:
        """Whether the dataset ``name`` of the current mesh is still being built."""
        held = self._datasets
        if held is None or held[0] is not self._mesh:
            return False
        value = held[1].get(name)
        return isinstance(value, Future) and not value.done()

    def take_dataset(self, name: str) -> Any:
        """The current mesh's prebuilt dataset ``name``, once (a view then owns it and may
        change it in place); ``None`` when there is none, it is still being built (see
        :meth:`dataset_pending`) or building it failed (the view then builds its own)."""
        held = self._datasets
        if held is None or held[0] is not self._mesh:
            return None
        value = held[1].get(name)
        if isinstance(value, Future):
            if not value.done() or value.exception() is not None:
                return None
            value = value.result()
        held[1].pop(name, None)
        return value

    def move_points(self, points) -> None:
        """Replace the positions, keeping faces and cached relations (``with_points``)."""
        assert self._mesh is not None
        self._mesh = self._mesh.with_points(points)
        self._dual = None
        self.results.clear()
        self.modified = True
        self.geometry_changed.emit()

    def set_result(self, name: str, value: Any) -> None:
        """Store a derived result. Results recompute from the mesh, so they do not count as
        unsaved work; edits of the mesh itself (``move_points``) do."""
        self.results[name] = value
        self.result_changed.emit(name)
