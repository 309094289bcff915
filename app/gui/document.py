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

from core.dual import DualMesh, dual_mesh
from core.mesh import TriMesh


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
        self._surface: tuple[TriMesh, Any] | None = None
        """The mesh's surface dataset built off the GUI thread, until a view takes it."""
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

    def set_mesh(
        self,
        mesh: TriMesh,
        path: Path | None = None,
        dual: DualMesh | Future | None = None,
        surface: Any = None,
    ) -> None:
        """Replace the mesh. ``dual``: its dual, when already built off the GUI thread, or
        a future of it still being built there (the primal can be drawn meanwhile).
        ``surface``: its primal surface dataset (:func:`app.scene.primal.primal_polydata`)
        built off the GUI thread too, for the view that shows it (:meth:`take_surface`)."""
        self._mesh = mesh
        self._dual = dual
        self._surface = (mesh, surface) if surface is not None else None
        self.path = path
        self.results.clear()
        self.modified = False
        self.mesh_changed.emit()

    def take_surface(self) -> Any:
        """The current mesh's prebuilt surface dataset, once (a view then owns it and may
        change it in place); ``None`` when there is none."""
        surface, self._surface = self._surface, None
        if surface is None or surface[0] is not self._mesh:
            return None
        return surface[1]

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
