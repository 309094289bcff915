"""File actions of the main window: open (in the background when large), repair, save the
result, the dual, a screenshot or plot data, recent files, drag and drop.

A file that fails to load shows the core's message in a dialog and leaves the current mesh.
Every file is written atomically (``core.io``)."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from PySide6.QtWidgets import (
    QFileDialog,
    QInputDialog,
    QMessageBox,
)

from ...core.errors import MeshError
from ...core.io import atomic_write, read_polygons
from ...core.io.dual import save_dual
from ..assets import default_mesh_path, is_default_mesh
from ..csv_columns import write_columns_csv
from ..loading import (
    REPAIRABLE,
    check_window_size,
    ensure_vtk_formats,
    generator_spec,
    load_mesh,
    prepare_mesh,
)
from ..sizes import GENERATED_BACKGROUND_FACES, is_large_file
from .document import Document
from .file_dialogs import open_dialog, save_dialog
from .guard import qt_virtual
from .panels.mesh_panel import MeshPanel

MESH_FILTER = "Meshes (*.ply *.obj *.stl *.off *.vtk *.vtp *.npz);;All files (*)"
DUAL_FILTER = "Dual (*.npz *.ply *.obj *.vtp)"
RESULT_FILTER = "Meshes (*.ply *.npz *.vtp *.vtk *.obj *.off)"
MAX_RECENT = 8


def _prepare_with_datasets(path: Path, progress) -> tuple:
    """Worker thread: :func:`app.loading.prepare_mesh`, then the views' datasets of the
    primal surface and of the dual's faces (:meth:`Document.take_dataset`), so the GUI
    thread only shows them (at 1,485,824 faces: 0.1 s and 0.2 s)."""
    from ..scene.dual import dual_polydata
    from ..scene.primal import primal_polydata

    mesh, dual = prepare_mesh(path, progress)
    datasets = {"surface": primal_polydata(mesh), "dual faces": dual_polydata(dual, corners=True)}
    return mesh, dual, datasets


def without_command_hints(message: str) -> str:
    """``message`` without its clauses (``; …``) that point to the command line or the
    library (```mesh-duality repair …```, ``core.io.read_polygons``): in the window a
    Repair… button does what they say."""
    clauses = message.split("; ")
    kept = [c for c in clauses if "`mesh-duality " not in c and "core.io." not in c]
    return "; ".join(kept) if kept else message


class FileActions:
    """File part of :class:`~app.gui.main_window.MainWindow` (a mixin)."""

    # ------------------------------------------------------------------ files
    def open_dialog(self) -> None:
        open_dialog(self, "Open mesh", MESH_FILTER, self.open_mesh)

    def open_mesh(
        self,
        path: Path,
        background: bool | None = None,
        then: Callable[[], None] | None = None,
    ) -> bool:
        """Load ``path`` (a file, or a generator spec such as ``icosphere:6`` that names
        no file); on failure show the core's message and keep the current mesh.

        A file of :data:`app.sizes.LARGE_FILE_BYTES` or more, a spec of
        :data:`app.sizes.GENERATED_BACKGROUND_FACES` or more (or ``background=True``) is
        read or built, validated and given its dual in a worker thread, with progress and
        Cancel in the status bar; the current mesh stays until the new one is ready. A
        spec beyond :func:`app.sizes.window_face_limit` is refused with a dialog naming the
        limit. ``then()`` runs once the mesh is shown (at once when it was loaded here).
        The newest open wins: one started here drops a background open still running.
        Returns False when the mesh failed to open (synchronously), True when it opened
        or its loading started."""
        path = Path(path)
        spec = generator_spec(path)
        if spec is not None:
            try:
                faces = check_window_size(spec)
            except MeshError as exc:
                self.show_error("Cannot make mesh", str(exc))
                return False
            if background is None:
                background = faces is not None and faces >= GENERATED_BACKGROUND_FACES
        elif background is None:
            background = is_large_file(path)
        if self.runner.busy("open"):
            self.runner.cancel("open")  # the newest request wins
        if background:
            self.loading = path
            self.statusBar().showMessage(f"opening {path.name}…")
            start = time.perf_counter()
            self.runner.submit(
                "open",
                lambda progress: _prepare_with_datasets(path, progress),
                on_done=lambda result: self._opened(path, *result[:2], start, result[2], then),
                on_error=lambda exc: self._open_failed(path, exc),
            )
            return True
        start = time.perf_counter()
        try:
            mesh = load_mesh(path)
        except MeshError as exc:
            self._open_failed(path, exc)
            return False
        self._opened(path, mesh, None, start, None, then)
        return True

    def _opened(self, path: Path, mesh, dual, start: float, datasets=None, then=None) -> None:
        self.loading = None
        self.statusBar().clearMessage()
        spec = generator_spec(path)
        self.document.set_mesh(mesh, None if spec else path, dual, datasets)
        self.setWindowTitle(f"mesh-duality — {spec or path.name}")
        elapsed = (time.perf_counter() - start) * 1000
        self.time_label.setText(f"open: {elapsed:.0f} ms")
        self.log_dock.log(
            f"{'made' if spec else 'opened'} {path} ({mesh.n_vertices:,} vertices, "
            f"{mesh.n_faces:,} faces) in {elapsed:.0f} ms"
        )
        if mesh.n_faces > self.panel(MeshPanel).edges_off_faces:
            note = (
                f"{mesh.n_faces:,} faces: edges and dual outlines are off (Mesh & dual → "
                "Edges, Dual edges)"
            )
            if mesh.n_faces > self.cameras.lod.face_threshold:
                note += ", and a coarse proxy is drawn while the camera moves"
            self.log_dock.log(note)
            self.statusBar().showMessage(note, 15000)
        if spec is None:
            self._remember(path)
        if then is not None:
            then()

    def _open_failed(self, path: Path, exc: Exception) -> None:
        self.loading = None
        self.statusBar().clearMessage()
        if isinstance(exc, REPAIRABLE):  # the dialog's Repair… button stands for the hints
            self.show_error("Cannot open mesh", without_command_hints(str(exc)))
            self._offer_repair(path)
        elif isinstance(exc, MeshError):
            self.show_error("Cannot open mesh", str(exc))
        else:  # a bug, not a bad file: still a dialog, and the current mesh stays
            self.show_error("Cannot open mesh", f"{path.name}: {type(exc).__name__}: {exc}")
        if self.document.mesh is None and not is_default_mesh(path):
            self.open_default()  # (never again after the default itself failed: no loop)

    def _offer_repair(self, path: Path) -> None:
        """A "Repair…" button on the error dialog: a file is never repaired silently."""
        box = self.error_dialog
        if box is None:
            return
        button = box.addButton("Repair…", QMessageBox.ButtonRole.ActionRole)
        box.setInformativeText(
            "mesh-duality can repair this file (the file itself is not changed)."
        )
        button.clicked.connect(lambda: self.repair_and_open(path))

    def repair_and_open(self, path: Path) -> bool:
        """Repair ``path`` in memory (core.mesh_repair), say what changed, and open the result."""
        from ...core.mesh_repair import repair_polygons

        try:
            ensure_vtk_formats(path)
            result = repair_polygons(read_polygons(path))
            mesh = result.mesh()
        except MeshError as exc:
            self.show_error("Cannot repair mesh", str(exc))
            return False
        changes = {k: v for k, v in result.report.as_dict().items() if v}
        self.document.set_mesh(mesh, None)
        self.document.modified = True  # the repaired mesh exists only in memory
        self.setWindowTitle(f"mesh-duality — {path.name} (repaired, unsaved)")
        self.last_repair = changes
        self.statusBar().showMessage(
            "repaired: " + ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in changes.items()),
            15000,
        )
        return True

    def open_default(self) -> bool:
        """Open the built-in mesh; if it is not installed, one dialog says so (False)."""
        try:
            path = default_mesh_path()
        except MeshError as exc:
            self.show_error("Cannot open the default mesh", str(exc))
            return False
        return self.open_mesh(path)

    def save_dual_dialog(self) -> None:
        if self.document.dual is not None:
            save_dialog(self, "Save dual", "dual.npz", DUAL_FILTER, self.save_dual)

    def save_dual(self, path: Path) -> bool:
        try:
            if path.suffix.lower() == ".vtp":
                from .. import dual_vtp  # noqa: F401
            save_dual(path, self.document.dual)
        except MeshError as exc:
            self.show_error("Cannot save dual", str(exc))
            return False
        self.statusBar().showMessage(f"saved {path}", 5000)
        return True

    def screenshot_dialog(self) -> None:
        path, _ = QFileDialog.getSaveFileName(self, "Export screenshot", "view.png", "PNG (*.png)")
        if not path:
            return
        scale, ok = QInputDialog.getInt(self, "Export screenshot", "Scale (× view size)", 2, 1, 8)
        if ok:
            self.screenshot(Path(path), scale)

    def save_result_dialog(self) -> None:
        panel = self.current_panel()
        result = panel.result_mesh() if panel else None
        if result is None:
            self.show_error("Nothing to save", "This tab has no computed mesh yet.")
            return
        save_dialog(self, "Save result", f"{result.name}.ply", RESULT_FILTER, self.save_result)

    def save_result(self, path: Path) -> bool:
        """Write the current tab's mesh with its fields (PLY/NPZ/VTK keep them)."""
        panel = self.current_panel()
        result = panel.result_mesh() if panel else None
        if result is None:
            self.show_error("Nothing to save", "This tab has no computed mesh yet.")
            return False
        from ...core.io import write_mesh

        with_fields = path.suffix.lower() in (".ply", ".npz", ".vtp", ".vtk")
        try:
            ensure_vtk_formats(path)
            write_mesh(
                path,
                result.points,
                result.faces,
                point_data=result.point_data if with_fields else None,
                face_data=result.face_data if with_fields else None,
            )
        except MeshError as exc:
            self.show_error("Cannot save result", str(exc))
            return False
        if _is_document_mesh(result, self.document):
            self.document.modified = False  # the edited or repaired mesh itself was written
        self.statusBar().showMessage(f"saved {path}", 5000)
        return True

    def export_csv_dialog(self) -> None:
        save_dialog(self, "Export plot data", "plot.csv", "CSV (*.csv)", self.export_csv)

    def export_csv(self, path: Path) -> bool:
        """The current tab's plot data as CSV; shorter columns are padded with blanks."""
        panel = self.current_panel()
        columns = panel.plot_data() if panel else {}
        if not columns:
            self.show_error("No plot data", "This tab has nothing to export yet.")
            return False
        try:
            write_columns_csv(path, columns)
        except OSError as exc:
            self.show_error("Cannot export", f"{path}: {exc}")
            return False
        return True

    def screenshot(self, path: Path, scale: int = 1) -> None:
        """Save the current tab's views side by side (``scale`` × their size) as one PNG."""
        from PIL import Image

        panel = self.tabs.currentWidget()
        images = [v.plotter.screenshot(None, return_img=True, scale=scale) for v in panel.views]
        image_format = None if path.suffix else "PNG"  # else the suffix says (.jpg, .tif…)
        if not images:
            pixmap = self.grab()

            def save_pixmap(tmp: Path) -> None:
                if not pixmap.save(str(tmp), image_format):
                    raise OSError(f"cannot write an image to {path}")

            atomic_write(path, save_pixmap)
            return
        height = max(i.shape[0] for i in images)
        padded = [
            np.pad(i, ((0, height - i.shape[0]), (0, 0), (0, 0)), constant_values=255)
            for i in images
        ]
        image = Image.fromarray(np.concatenate(padded, axis=1))
        atomic_write(path, lambda tmp: image.save(tmp, format=image_format))

    def _remember(self, path: Path) -> None:
        recent = [str(path.resolve())]
        recent += [p for p in self.settings.value("recent", [], list) if p != recent[0]]
        self.settings.setValue("recent", recent[:MAX_RECENT])
        self._refresh_recent()

    def _refresh_recent(self) -> None:
        self.recent_menu.clear()
        for p in self.settings.value("recent", [], list):
            self._action(self.recent_menu, p, lambda _=False, q=p: self.open_mesh(Path(q)))

    @qt_virtual()
    def dragEnterEvent(self, event) -> None:
        if event.mimeData().hasUrls():
            event.acceptProposedAction()

    @qt_virtual()
    def dropEvent(self, event) -> None:
        urls = event.mimeData().urls()
        if urls:
            self.open_mesh(Path(urls[0].toLocalFile()))


def _is_document_mesh(result, document: Document) -> bool:
    """Whether ``result`` holds the document's own mesh (same points and faces), so that
    writing it saves the document's unsaved edits; any other tab's result does not."""
    mesh = document.mesh
    return (
        mesh is not None
        and np.array_equal(np.asarray(result.faces), np.asarray(mesh.faces))
        and np.array_equal(np.asarray(result.points), np.asarray(mesh.points))
    )
