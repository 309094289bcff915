"""The main window: menus, toolbar, status bar and one tab per part of the paper."""

from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

from PySide6.QtCore import QSettings, Qt
from PySide6.QtGui import QAction, QIcon, QKeySequence
from PySide6.QtWidgets import (
    QFileDialog,
    QInputDialog,
    QLabel,
    QMainWindow,
    QMenu,
    QMessageBox,
    QProgressBar,
    QPushButton,
    QStyle,
    QTabWidget,
    QToolBar,
)

from app import __version__
from app.assets import ASSETS_DIR, default_mesh_path
from app.csv_columns import write_columns_csv
from app.gui.docks import InfoDock, LogDock
from app.gui.document import Document
from app.gui.panels.base import Panel
from app.gui.panels.mesh_panel import MeshPanel
from app.gui.views import VIEW_PRESETS, CameraLink
from app.gui.worker import TaskRunner
from app.loading import ensure_vtk_formats, load_mesh, prepare_mesh
from core.dual_io import save_dual
from core.errors import (
    DegenerateFaceError,
    DuplicateFaceError,
    InconsistentOrientationError,
    MeshError,
    NonManifoldEdgeError,
    NonManifoldVertexError,
    NonTriangleFaceError,
)
from core.io import atomic_write, read_polygons

REPAIRABLE = (
    DegenerateFaceError,
    DuplicateFaceError,
    InconsistentOrientationError,
    NonManifoldEdgeError,
    NonManifoldVertexError,
    NonTriangleFaceError,
)
"""Load failures that ``mesh-duality repair`` can fix; the GUI offers it for these."""

ICON = Path(__file__).resolve().parent.parent / "resources" / "mesh-duality.svg"
MESH_FILTER = "Meshes (*.ply *.obj *.stl *.off *.vtk *.vtp *.npz);;All files (*)"
MAX_RECENT = 8
LOGGED_JOB_SECONDS = 0.3
QUIET_SECONDS = 2.0
"""A job logged less than QUIET_SECONDS ago under the same key is logged again only when
it took LOGGED_JOB_SECONDS or more (slider bursts give one line, slow jobs all theirs)."""
BACKGROUND_BYTES = 4 * 2**20
"""Files larger than this open in a worker thread (about 2·10⁵ faces in binary PLY)."""


def _file_size(path: Path) -> int:
    try:
        return path.stat().st_size
    except OSError:
        return 0  # missing: the synchronous path reports it


class MainWindow(QMainWindow):
    """Shows the document in tabs; a file that fails to load leaves the current mesh."""

    def __init__(self, settings: QSettings | None = None) -> None:
        super().__init__()
        self.setWindowTitle("mesh-duality")
        self.setWindowIcon(QIcon(str(ICON)))
        self.resize(1600, 900)
        self.setAcceptDrops(True)
        self.settings = settings or QSettings("mesh-duality", "mesh-duality")
        self.document = Document()
        self.runner = TaskRunner(self)
        self.cameras = CameraLink()
        self.cameras.lod.enabled = self.settings.value("view/fast_interaction", True, bool)
        self.last_error: str | None = None
        self.loading: Path | None = None
        """The file being opened in the background, if any."""
        self.error_dialog: QMessageBox | None = None
        self.tabs = QTabWidget()
        self.setCentralWidget(self.tabs)
        self.panels: list[Panel] = []
        for panel_class in self.panel_classes():
            self.add_panel(panel_class(self.document, self.runner, self.cameras))
        self._build_status_bar()
        self._build_docks()
        self._build_teaching()
        self.toolbar = QToolBar("Toolbar", self)
        self.toolbar.setObjectName("mainToolbar")
        self._build_menus()
        self._build_toolbar()
        self.document.mesh_changed.connect(self._update_status)
        self.document.geometry_changed.connect(self._update_status)
        self.runner.started.connect(self._job_started)
        self.runner.finished.connect(self._job_finished)
        self.runner.progressed.connect(self._job_progress)
        for view in self.tabs.currentWidget().views:
            view.ensure_created()  # see MeshView.ensure_created; other tabs make theirs later
        state = self.settings.value("window/state")
        geometry = self.settings.value("window/geometry")
        if geometry is not None:
            self.restoreGeometry(geometry)
        if state is not None:
            self.restoreState(state)

    # ------------------------------------------------------------------ panels
    @staticmethod
    def panel_classes() -> list[type[Panel]]:
        """The tabs, in order; panels that are not written yet are simply absent."""
        classes: list[type[Panel]] = [MeshPanel]
        for module, name in (
            ("app.gui.panels.reconstruction_panel", "ReconstructionPanel"),
            ("app.gui.panels.noise_panel", "NoisePanel"),
            ("app.gui.panels.smoothing_panel", "SmoothingPanel"),
            ("app.gui.panels.inspector_panel", "InspectorPanel"),
            ("app.gui.panels.claims_panel", "ClaimsPanel"),
            ("app.gui.panels.learn_panel", "LearnPanel"),
        ):
            try:
                mod = __import__(module, fromlist=[name])
            except ModuleNotFoundError as exc:
                if exc.name != module:
                    raise
                continue
            classes.append(getattr(mod, name))
        return classes

    def add_panel(self, panel: Panel) -> None:
        panel.allow_narrow_controls()
        self.panels.append(panel)
        self.tabs.addTab(panel, panel.title)

    def panel(self, panel_type: type) -> Panel:
        return next(p for p in self.panels if isinstance(p, panel_type))

    # ------------------------------------------------------------------ status bar
    def _build_status_bar(self) -> None:
        bar = self.statusBar()
        self.counts_label = QLabel("no mesh")
        self.time_label = QLabel("")
        self.progress = QProgressBar()
        self.progress.setRange(0, 1000)
        self.progress.setMaximumWidth(220)
        self.progress.hide()
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.hide()
        self.cancel_button.clicked.connect(self._cancel_jobs)
        bar.addWidget(self.counts_label, 1)
        bar.addPermanentWidget(self.time_label)
        bar.addPermanentWidget(self.progress)
        bar.addPermanentWidget(self.cancel_button)
        self._running: set[str] = set()
        self._job_logged: dict[str, float] = {}  # key -> when it was last logged
        self._job_start: dict[str, float] = {}

    def _update_status(self) -> None:
        mesh = self.document.mesh
        if mesh is None:
            self.counts_label.setText("no mesh")
            return
        name = self.document.path.name if self.document.path else "mesh"
        self.counts_label.setText(
            f"{name}: {mesh.n_vertices} vertices, {mesh.n_edges} edges, {mesh.n_faces} faces"
            f" | χ = {mesh.euler_characteristic}, genus {mesh.genus}, "
            f"{mesh.n_boundary_loops} boundary loops"
        )

    def _job_started(self, key: str) -> None:
        self._running.add(key)
        self._job_start[key] = time.perf_counter()
        self.progress.setValue(0)

    def _job_progress(self, key: str, fraction: float) -> None:
        if time.perf_counter() - self._job_start.get(key, 0.0) > 0.3:
            self.progress.show()
            self.cancel_button.show()
        self.progress.setValue(int(1000 * fraction))

    def _job_finished(self, key: str, seconds: float) -> None:
        self._running.discard(key)
        if seconds:
            self.time_label.setText(f"{key}: {seconds * 1000:.0f} ms")
            now = time.perf_counter()
            quiet = now - self._job_logged.get(key, -QUIET_SECONDS) >= QUIET_SECONDS
            if quiet or seconds >= LOGGED_JOB_SECONDS:
                # a slider drag runs one job per step: log the burst once, not 50 lines
                self._job_logged[key] = now
                self.log_dock.log(f"{key}: {seconds * 1000:.0f} ms")
        if not self._running:
            self.progress.hide()
            self.cancel_button.hide()

    def _cancel_jobs(self) -> None:
        for key in list(self._running):
            self.runner.cancel(key)
        if self.loading is not None:
            self.statusBar().showMessage(f"opening {self.loading.name} cancelled", 5000)
            self.log_dock.log(f"opening {self.loading} cancelled", "warning")
            self.loading = None

    # ------------------------------------------------------------------ docks, toolbar
    def _build_docks(self) -> None:
        """Mesh information (right) and messages (bottom); both start hidden on a first
        run, so the paper's views get the room, and are remembered afterwards."""
        self.info_dock = InfoDock(self.document, self)
        self.log_dock = LogDock(self)
        self.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, self.info_dock)
        self.addDockWidget(Qt.DockWidgetArea.BottomDockWidgetArea, self.log_dock)
        for dock in (self.info_dock, self.log_dock):
            dock.hide()
        self.resizeDocks([self.info_dock], [300], Qt.Orientation.Horizontal)
        self.resizeDocks([self.log_dock], [140], Qt.Orientation.Vertical)

    def _build_toolbar(self) -> None:
        bar = self.toolbar
        style = self.style()
        icons = {
            self.open_action: QStyle.StandardPixmap.SP_DialogOpenButton,
            self.save_result_action: QStyle.StandardPixmap.SP_DialogSaveButton,
            self.undo_action: QStyle.StandardPixmap.SP_ArrowBack,
            self.redo_action: QStyle.StandardPixmap.SP_ArrowForward,
            self.reset_action: QStyle.StandardPixmap.SP_BrowserReload,
        }
        for action, pixmap in icons.items():
            action.setIcon(style.standardIcon(pixmap))
        bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        for action in (self.open_action, self.save_result_action, self.screenshot_action):
            bar.addAction(action)
        bar.addSeparator()
        for action in (self.undo_action, self.redo_action):
            bar.addAction(action)
        bar.addSeparator()
        bar.addAction(self.reset_action)
        for name, action in self.preset_actions.items():
            action.setIconText(name)
            bar.addAction(action)
        for action in (self.parallel_action, self.link_action, self.lod_action):
            bar.addAction(action)
        self.parallel_action.setIconText("Parallel")
        self.link_action.setIconText("Link")
        self.lod_action.setIconText("Fast")
        self.screenshot_action.setIconText("Screenshot")
        self.open_action.setIconText("Open")
        self.save_result_action.setIconText("Save")
        self.addToolBar(Qt.ToolBarArea.TopToolBarArea, bar)

    # ------------------------------------------------------------------ teaching mode
    def _build_teaching(self) -> None:
        """Undo/redo history, vertex dragging on the primal view, presentation mode."""
        from app.gui.editing import VertexEditor
        from app.gui.history import History
        from app.gui.presentation import PresentationMode

        self.history = History(self.document, self.panels, self)
        mesh_panel = self.panel(MeshPanel)
        self.editor = VertexEditor(mesh_panel.primal, self.document, self.history)
        mesh_panel.controls.insertWidget(mesh_panel.controls.count() - 3, self.editor.checkbox)
        self.presentation = PresentationMode(self)

    def _update_undo_actions(self) -> None:
        self.undo_action.setEnabled(self.history.can_undo())
        self.redo_action.setEnabled(self.history.can_redo())

    # ------------------------------------------------------------------ menus
    def _action(self, menu, text, slot, shortcut=None) -> QAction:
        action = QAction(text, self)
        if shortcut is not None:
            action.setShortcut(QKeySequence(shortcut))
        action.triggered.connect(slot)
        menu.addAction(action)
        return action

    def _build_menus(self) -> None:
        bar = self.menuBar()
        file_menu = bar.addMenu("&File")
        self.open_action = self._action(
            file_menu, "&Open…", self.open_dialog, QKeySequence.StandardKey.Open
        )
        self.recent_menu = file_menu.addMenu("Open &recent")
        examples = file_menu.addMenu("&Examples")
        for path in sorted(ASSETS_DIR.glob("*.off")):
            self._action(examples, path.name, lambda _=False, p=path: self.open_mesh(p))
        file_menu.addSeparator()
        self.save_result_action = self._action(
            file_menu, "&Save result…", self.save_result_dialog, QKeySequence.StandardKey.Save
        )
        self._action(file_menu, "Save &dual…", self.save_dual_dialog, "Ctrl+D")
        self._action(file_menu, "Save sessio&n…", self.save_session_dialog, "Ctrl+Shift+S")
        self._action(file_menu, "Open sess&ion…", self.open_session_dialog, "Ctrl+Shift+O")
        file_menu.addSeparator()
        self.screenshot_action = self._action(
            file_menu, "Export &screenshot…", self.screenshot_dialog, "Ctrl+P"
        )
        self._action(file_menu, "Export plot &data (CSV)…", self.export_csv_dialog, "Ctrl+E")
        file_menu.addSeparator()
        self._action(file_menu, "&Quit", self.close, QKeySequence.StandardKey.Quit)
        view_menu = bar.addMenu("&View")
        self.preset_actions = {
            name: self._action(
                view_menu,
                f"View {name}",
                lambda _=False, n=name: self.view_preset(n),
                f"Ctrl+{i + 1}",
            )
            for i, name in enumerate(VIEW_PRESETS)
        }
        self.reset_action = self._action(view_menu, "&Reset camera", self.reset_camera, "R")
        self.parallel_action = self._action(
            view_menu, "&Parallel projection", self.toggle_parallel, "Ctrl+Shift+P"
        )
        self.parallel_action.setCheckable(True)
        self.link_action = self._action(view_menu, "&Link cameras", self.toggle_link, "Ctrl+L")
        self.link_action.setCheckable(True)
        self.link_action.setChecked(True)
        self.lod_action = self._action(
            view_menu, "&Fast interaction on large meshes", self.toggle_lod
        )
        self.lod_action.setCheckable(True)
        self.lod_action.setChecked(self.cameras.lod.enabled)
        self.lod_action.setStatusTip(
            f"While the camera moves, surfaces above {self.cameras.lod.face_threshold:,} faces "
            "are drawn decimated, without edges and overlays"
        )
        self.presentation_action = self._action(
            view_menu, "Presentation &mode", self.presentation.toggle, "F11"
        )
        view_menu.addSeparator()
        panels = view_menu.addMenu("Pa&nels")
        panels.addAction(self.toolbar.toggleViewAction())
        for dock in (self.info_dock, self.log_dock):
            panels.addAction(dock.toggleViewAction())
        edit_menu = QMenu("&Edit", self)
        bar.insertMenu(view_menu.menuAction(), edit_menu)
        self.undo_action = self._action(edit_menu, "&Undo", self.history.undo, "Ctrl+Z")
        self.redo_action = self._action(edit_menu, "&Redo", self.history.redo, "Ctrl+Shift+Z")
        edit_menu.addSeparator()
        self._action(edit_menu, "Reset to &paper defaults", self.history.reset_to_paper_defaults)
        edit_menu.addAction(self.editor.displace_button.text(), self.editor.displace_dialog)
        for action in (self.presentation_action, self.undo_action, self.redo_action):
            self.addAction(action)  # shortcuts work with the menu bar hidden
        self.history.changed.connect(self._update_undo_actions)
        self._update_undo_actions()
        help_menu = bar.addMenu("&Help")
        self._action(help_menu, "&About mesh-duality", self.about)
        self._refresh_recent()

    # ------------------------------------------------------------------ files
    def open_dialog(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Open mesh", str(Path.cwd()), MESH_FILTER)
        if path:
            self.open_mesh(Path(path))

    def open_mesh(self, path: Path, background: bool | None = None) -> bool:
        """Load ``path``; on failure show the core's message and keep the current mesh.

        A file above :data:`BACKGROUND_BYTES` (or ``background=True``) is read, validated
        and given its dual in a worker thread, with progress and Cancel in the status bar;
        the current mesh stays until the new one is ready. Returns False when the file
        failed to open (synchronously), True when it opened or its loading started."""
        path = Path(path)
        if background is None:
            background = _file_size(path) > BACKGROUND_BYTES
        if background:
            self.loading = path
            self.statusBar().showMessage(f"opening {path.name}…")
            start = time.perf_counter()
            self.runner.submit(
                "open",
                lambda progress: prepare_mesh(path, progress),
                on_done=lambda result: self._opened(path, *result, start),
                on_error=lambda exc: self._open_failed(path, exc),
            )
            return True
        start = time.perf_counter()
        try:
            mesh = load_mesh(path)
        except MeshError as exc:
            self._open_failed(path, exc)
            return False
        self._opened(path, mesh, None, start)
        return True

    def _opened(self, path: Path, mesh, dual, start: float) -> None:
        self.loading = None
        self.statusBar().clearMessage()
        self.document.set_mesh(mesh, path, dual)
        self.setWindowTitle(f"mesh-duality — {path.name}")
        elapsed = (time.perf_counter() - start) * 1000
        self.time_label.setText(f"open: {elapsed:.0f} ms")
        self.log_dock.log(
            f"opened {path} ({mesh.n_vertices:,} vertices, {mesh.n_faces:,} faces) "
            f"in {elapsed:.0f} ms"
        )
        if mesh.n_faces > self.cameras.lod.face_threshold:
            note = (
                f"{mesh.n_faces:,} faces: edges and dual outlines are off (Mesh & dual → "
                "Edges, Dual edges), and a coarse proxy is drawn while the camera moves"
            )
            self.log_dock.log(note)
            self.statusBar().showMessage(note, 15000)
        self._remember(path)

    def _open_failed(self, path: Path, exc: Exception) -> None:
        self.loading = None
        self.statusBar().clearMessage()
        if isinstance(exc, MeshError):
            self.show_error("Cannot open mesh", str(exc))
            if isinstance(exc, REPAIRABLE):
                self._offer_repair(path)
        else:  # a bug, not a bad file: still a dialog, and the current mesh stays
            self.show_error("Cannot open mesh", f"{path.name}: {type(exc).__name__}: {exc}")
        if self.document.mesh is None:
            self.open_default()

    def _offer_repair(self, path: Path) -> None:
        """A "Repair…" button on the error dialog: never repaired silently (issue 8)."""
        box = self.error_dialog
        if box is None:
            return
        button = box.addButton("Repair…", QMessageBox.ButtonRole.ActionRole)
        box.setInformativeText(
            "mesh-duality can repair this file (the file itself is not changed)."
        )
        button.clicked.connect(lambda: self.repair_and_open(path))

    def repair_and_open(self, path: Path) -> bool:
        """Repair ``path`` in memory (core.repair), say what changed, and open the result."""
        from core.repair import repair_polygons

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
        return self.open_mesh(default_mesh_path())

    def save_dual_dialog(self) -> None:
        if self.document.dual is None:
            return
        path, _ = QFileDialog.getSaveFileName(
            self, "Save dual", "dual.npz", "Dual (*.npz *.ply *.obj *.vtp)"
        )
        if path:
            self.save_dual(Path(path))

    def save_dual(self, path: Path) -> bool:
        try:
            if path.suffix.lower() == ".vtp":
                import app.dual_vtp  # noqa: F401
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

    # ------------------------------------------------------------------ results, CSV, sessions
    def current_panel(self) -> Panel | None:
        panel = self.tabs.currentWidget()
        return panel if isinstance(panel, Panel) else None

    def save_result_dialog(self) -> None:
        panel = self.current_panel()
        result = panel.result_mesh() if panel else None
        if result is None:
            self.show_error("Nothing to save", "This tab has no computed mesh yet.")
            return
        path, _ = QFileDialog.getSaveFileName(
            self,
            "Save result",
            f"{result.name}.ply",
            "Meshes (*.ply *.npz *.vtp *.vtk *.obj *.off)",
        )
        if path:
            self.save_result(Path(path))

    def save_result(self, path: Path) -> bool:
        """Write the current tab's mesh with its fields (PLY/NPZ/VTK keep them)."""
        panel = self.current_panel()
        result = panel.result_mesh() if panel else None
        if result is None:
            self.show_error("Nothing to save", "This tab has no computed mesh yet.")
            return False
        from core.io import write_mesh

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
        self.document.modified = False
        self.statusBar().showMessage(f"saved {path}", 5000)
        return True

    def export_csv_dialog(self) -> None:
        path, _ = QFileDialog.getSaveFileName(self, "Export plot data", "plot.csv", "CSV (*.csv)")
        if path:
            self.export_csv(Path(path))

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

    def session_state(self) -> dict:
        camera = self.cameras.views[0].plotter.camera if self.cameras.views else None
        mesh_path = self.document.path
        return {
            "schema_version": 1,
            "mesh": str(mesh_path.resolve()) if mesh_path else None,
            "mesh_sha256": _sha256(mesh_path) if mesh_path else None,
            "tab": self.tabs.tabText(self.tabs.currentIndex()),
            "camera": None
            if camera is None
            else {
                "position": list(camera.position),
                "focal_point": list(camera.focal_point),
                "up": list(camera.up),
                "parallel": bool(camera.parallel_projection),
            },
            "panels": {type(p).__name__: p.get_state() for p in self.panels},
        }

    def save_session_dialog(self) -> None:
        path, _ = QFileDialog.getSaveFileName(
            self, "Save session", "demo.mdsession", "Sessions (*.mdsession *.json)"
        )
        if path:
            self.save_session(Path(path))

    def save_session(self, path: Path) -> bool:
        text = json.dumps(self.session_state(), indent=2)
        try:
            atomic_write(path, lambda tmp: tmp.write_text(text))
        except OSError as exc:
            self.show_error("Cannot save session", f"{path}: {exc}")
            return False
        return True

    def open_session_dialog(self) -> None:
        path, _ = QFileDialog.getOpenFileName(
            self, "Open session", str(Path.cwd()), "Sessions (*.mdsession *.json)"
        )
        if path:
            self.open_session(Path(path))

    def open_session(self, path: Path) -> bool:
        """Load the session's mesh (warning if its file changed), tab, parameters and camera."""
        try:
            state = json.loads(path.read_text())
            mesh = Path(state["mesh"]) if state.get("mesh") else None
        except (OSError, ValueError, KeyError, TypeError) as exc:
            self.show_error("Cannot open session", f"{path}: not a session file ({exc})")
            return False
        if mesh is not None:
            if not self.open_mesh(mesh, background=False):
                return False
            if state.get("mesh_sha256") and _sha256(mesh) != state["mesh_sha256"]:
                self.statusBar().showMessage(
                    f"warning: {mesh.name} changed since the session was saved", 10000
                )
        for panel in self.panels:
            panel.set_state(state.get("panels", {}).get(type(panel).__name__, {}))
        for i in range(self.tabs.count()):
            if self.tabs.tabText(i) == state.get("tab"):
                self.tabs.setCurrentIndex(i)
        camera = state.get("camera")
        if camera and self.cameras.views:
            cam = self.cameras.views[0].plotter.camera
            cam.position = camera["position"]
            cam.focal_point = camera["focal_point"]
            cam.up = camera["up"]
            cam.parallel_projection = camera["parallel"]
            self.cameras.render_all()
        return True

    def screenshot(self, path: Path, scale: int = 1) -> None:
        """Save the current tab's views side by side (``scale`` × their size) as one PNG."""
        import numpy as np
        from PIL import Image

        panel = self.tabs.currentWidget()
        images = [v.plotter.screenshot(None, return_img=True, scale=scale) for v in panel.views]
        if not images:
            self.grab().save(str(path))
            return
        height = max(i.shape[0] for i in images)
        padded = [
            np.pad(i, ((0, height - i.shape[0]), (0, 0), (0, 0)), constant_values=255)
            for i in images
        ]
        Image.fromarray(np.concatenate(padded, axis=1)).save(str(path))

    def _remember(self, path: Path) -> None:
        recent = [str(path.resolve())]
        recent += [p for p in self.settings.value("recent", [], list) if p != recent[0]]
        self.settings.setValue("recent", recent[:MAX_RECENT])
        self._refresh_recent()

    def _refresh_recent(self) -> None:
        self.recent_menu.clear()
        for p in self.settings.value("recent", [], list):
            self._action(self.recent_menu, p, lambda _=False, q=p: self.open_mesh(Path(q)))

    def dragEnterEvent(self, event) -> None:
        if event.mimeData().hasUrls():
            event.acceptProposedAction()

    def dropEvent(self, event) -> None:
        urls = event.mimeData().urls()
        if urls:
            self.open_mesh(Path(urls[0].toLocalFile()))

    # ------------------------------------------------------------------ views
    def current_views(self):
        panel = self.tabs.currentWidget()
        return panel.views if isinstance(panel, Panel) else []

    def view_preset(self, name: str) -> None:
        for view in self.current_views()[:1]:
            view.view_preset(name)
        self.cameras.render_all()

    def reset_camera(self) -> None:
        for view in self.current_views()[:1]:
            view.plotter.reset_camera()
        self.cameras.render_all()

    def toggle_parallel(self, checked: bool) -> None:
        self.cameras.set_parallel_projection(checked)

    def toggle_lod(self, checked: bool) -> None:
        self.cameras.lod.restore()
        self.cameras.lod.enabled = checked
        self.settings.setValue("view/fast_interaction", checked)

    def toggle_link(self, checked: bool) -> None:
        self.cameras.set_enabled(checked)

    # ------------------------------------------------------------------ dialogs
    def show_error(self, title: str, message: str) -> None:
        """A window-modal dialog with the core's message (non-blocking, so tests can read it)."""
        self.last_error = message
        self.log_dock.log(f"{title}: {message}", "error")
        box = QMessageBox(QMessageBox.Icon.Critical, title, message, parent=self)
        box.setWindowModality(Qt.WindowModality.WindowModal)
        box.open()
        self.error_dialog = box

    def about(self) -> None:
        import vtk
        from PySide6 import __version__ as pyside_version

        renderer = "unknown"
        views = self.cameras.views
        if views:
            info = views[0].plotter.render_window.ReportCapabilities()
            line = next((x for x in info.splitlines() if "OpenGL renderer" in x), "")
            renderer = line.split(":", 1)[-1].strip() or renderer
        software = any(s in renderer.lower() for s in ("llvmpipe", "softpipe", "swrast"))
        warning = (
            "\n\nRendering is in software (no GPU driver): large meshes will be slow."
            if software
            else ""
        )
        QMessageBox.about(
            self,
            "About mesh-duality",
            f"mesh-duality {__version__}\nTriangle mesh duality: reconstruction and smoothing "
            f"(G. Patané)\n\nVTK {vtk.vtkVersion.GetVTKVersion()}, PySide6 {pyside_version}\n"
            f"OpenGL renderer: {renderer}{warning}",
        )

    # ------------------------------------------------------------------ closing
    def confirm_discard(self) -> bool:
        """Ask before quitting with results that were not saved."""
        answer = QMessageBox.question(
            self,
            "Quit mesh-duality",
            "Some results were computed but not saved. Quit anyway?",
            QMessageBox.StandardButton.Discard | QMessageBox.StandardButton.Cancel,
        )
        return answer == QMessageBox.StandardButton.Discard

    def closeEvent(self, event) -> None:
        if self.document.modified and not self.confirm_discard():
            event.ignore()
            return
        if self.error_dialog is not None:
            self.error_dialog.close()
        self.settings.setValue("window/geometry", self.saveGeometry())
        self.settings.setValue("window/state", self.saveState())
        for key in list(self._running):
            self.runner.cancel(key)
        self.runner.wait(10000)
        for panel in self.panels:
            panel.close_views()
        super().closeEvent(event)


def _sha256(path: Path) -> str | None:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None
