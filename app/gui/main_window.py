"""The main window: menus, toolbar, status bar and one tab per part of the paper."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QSettings, Qt, QTimer, Signal
from PySide6.QtGui import QIcon
from PySide6.QtWidgets import (
    QLabel,
    QMainWindow,
    QMessageBox,
    QToolBar,
)

from .. import __version__
from .._compat import imports as deferred_imports
from .docks import InfoDock, LogDock
from .document import Document
from .file_actions import FileActions
from .guard import qt_virtual
from .job_status import JobStatus
from .menus import MenusAndToolbar
from .page_tabs import PageTabs
from .panels.base import Panel
from .panels.mesh_panel import MeshPanel
from .sessions import Sessions
from .startup import TAB_TITLES
from .update_hold import WindowRepaintHold
from .views import CameraLink
from .worker import TaskRunner

ICON = Path(__file__).resolve().parent.parent / "resources" / "mesh-duality.svg"
LATER_PANELS = tuple(
    (f"mesh_duality.app.gui.panels.{module}_panel", name, title)
    for (module, name), title in zip(
        (
            ("reconstruction", "ReconstructionPanel"),
            ("noise", "NoisePanel"),
            ("smoothing", "SmoothingPanel"),
            ("inspector", "InspectorPanel"),
            ("claims", "ClaimsPanel"),
            ("learn", "LearnPanel"),
        ),
        TAB_TITLES[1:],
        strict=True,
    )
)
"""The tabs after "Mesh & dual": module, class and tab title (the class's ``title``)."""


class PendingPanel(QLabel):
    """The page of a tab whose panel is not built yet (a window opened with
    ``defer_panels``): it is replaced by the real panel in the background, or at once when
    the tab is shown or the panel is asked for."""

    def __init__(self, module: str, name: str, title: str) -> None:
        super().__init__("Loading…")
        self.setObjectName("pendingPanel")
        self.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.setStyleSheet("color: #555; font-size: 15pt;")
        self.module, self.name, self.title = module, name, title
        self.views: list = []


class MainWindow(FileActions, Sessions, MenusAndToolbar, JobStatus, QMainWindow):
    """Shows the document in tabs; a file that fails to load leaves the current mesh."""

    panels_built = Signal()
    """Every deferred panel is built (:meth:`build_pending_later`)."""

    def __init__(self, settings: QSettings | None = None, defer_panels: bool = False) -> None:
        """``defer_panels``: build only the first tab now and the others once the window has
        drawn (their modules import scipy, matplotlib charts and more; the start-up path),
        each as soon as its tab is shown or :meth:`panel` asks for it."""
        super().__init__()
        self.setWindowTitle("mesh-duality")
        self.setWindowIcon(QIcon(str(ICON)))
        self.resize(1600, 900)
        self.setAcceptDrops(True)
        self.settings = settings or QSettings("mesh-duality", "mesh-duality")
        self.document = Document()
        self.runner = TaskRunner(self)
        self.repaint_hold = WindowRepaintHold(self)
        """Holds the window's repaints while a slider step computes and renders."""
        self.cameras = CameraLink()
        self.cameras.lod.enabled = self.settings.value("view/fast_interaction", True, bool)
        self.cameras.culling.enabled = self.settings.value("view/cull_hidden_faces", True, bool)
        if self.settings.contains("view/anti_aliasing"):  # else the renderer decides
            self.cameras.anti_aliasing.choice = self.settings.value(
                "view/anti_aliasing", True, bool
            )
        self.last_error: str | None = None
        self.loading: Path | None = None
        """The file being opened in the background, if any."""
        self.error_dialog: QMessageBox | None = None
        self.tabs = PageTabs()
        self.setCentralWidget(self.tabs)
        self.panels: list[Panel] = []
        if defer_panels:
            self.add_panel(MeshPanel(self.document, self.runner, self.cameras))
            for module, name, title in LATER_PANELS:
                self.tabs.addTab(PendingPanel(module, name, title), title)
        else:
            for panel_class in self.panel_classes():
                self.add_panel(panel_class(self.document, self.runner, self.cameras))
        self._build_status_bar()
        self._build_docks()
        self._build_teaching()
        self.toolbar = QToolBar("Toolbar", self)
        self.toolbar.setObjectName("mainToolbar")
        self._build_menus()
        self._build_toolbar()
        self._connect_status_bar()
        self.tabs.currentChanged.connect(self._tab_changed)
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
        for module, name, _title in LATER_PANELS:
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
        for i in range(self.tabs.count()):
            page = self.tabs.widget(i)
            if isinstance(page, PendingPanel) and page.name == panel_type.__name__:
                self.build_pending(i)
        return next(p for p in self.panels if isinstance(p, panel_type))

    def pending_panels(self) -> list[PendingPanel]:
        """Tabs whose panel is not built yet (see ``defer_panels``)."""
        pages = (self.tabs.widget(i) for i in range(self.tabs.count()))
        return [page for page in pages if isinstance(page, PendingPanel)]

    def build_pending(self, index: int) -> Panel | None:
        """Build the panel of tab ``index`` if it is still pending, in its place."""
        page = self.tabs.widget(index)
        if not isinstance(page, PendingPanel):
            return None
        import importlib

        deferred_imports.finish()  # (at once if the background thread has done it)
        panel_class = getattr(importlib.import_module(page.module), page.name)
        panel = panel_class(self.document, self.runner, self.cameras)
        panel.allow_narrow_controls()
        if self.document.mesh is not None:
            panel._stale = "mesh"  # drawn when first shown
        before = sum(1 for i in range(index) if isinstance(self.tabs.widget(i), Panel))
        self.panels.insert(before, panel)
        was_current = self.tabs.currentIndex() == index
        self.tabs.insertTab(index, panel, panel.title)  # the placeholder moves to index + 1
        self.tabs.setTabToolTip(index, self.tabs.tabToolTip(index + 1))
        if was_current:
            self.tabs.setCurrentIndex(index)
        self.tabs.removeTab(index + 1)
        page.deleteLater()
        if hasattr(self, "history"):
            self.history.watcher.add_panel(panel)
        return panel

    def build_all_pending(self) -> None:
        """Build every pending panel now (a session saved or opened needs them all)."""
        for i in range(self.tabs.count()):
            self.build_pending(i)

    def build_pending_later(self) -> None:
        """Build the pending panels one per event-loop turn, their modules imported in a
        thread first, so the window stays responsive meanwhile; that thread first imports
        what the start-up deferred (:mod:`app._compat.imports`)."""
        import concurrent.futures.thread  # noqa: F401  (registers its exit handler here)
        import threading

        modules = [page.module for page in self.pending_panels()]
        self._imported = []
        if modules:
            self._import_timer = QTimer(self)
            self._import_timer.setInterval(50)
            self._import_timer.timeout.connect(self._build_imported)
            self._import_timer.start()
        else:
            self.panels_built.emit()

        def work() -> None:
            import importlib
            import sys

            try:
                deferred_imports.finish()  # what the start-up left out of the first picture
                for module in modules:
                    importlib.import_module(module)
                    self._imported.append(module)
            except RuntimeError:
                # the window was closed within a second of the start: the interpreter is
                # shutting down under this daemon thread, and an import that registers an
                # exit handler refuses ("can't register atexit after shutdown"); nothing
                # is lost
                if not (sys.is_finalizing() or getattr(threading, "_SHUTTING_DOWN", False)):
                    raise

        threading.Thread(target=work, name="panel-imports", daemon=True).start()

    def _build_imported(self) -> None:
        pending = self.pending_panels()
        if not pending:
            self._import_timer.stop()
            self.panels_built.emit()
            return
        for page in pending:
            if page.module in self._imported:
                self.build_pending(self.tabs.indexOf(page))
                return  # one panel per turn

    def _tab_changed(self, index: int) -> None:
        if isinstance(self.tabs.widget(index), PendingPanel):
            self.build_pending(index)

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

    # ------------------------------------------------------------------ teaching mode
    def _build_teaching(self) -> None:
        """Undo/redo history, vertex dragging on the primal view, presentation mode."""
        from .editing import VertexEditor
        from .history import History
        from .presentation import PresentationMode

        self.history = History(self.document, self.panels, self)
        mesh_panel = self.panel(MeshPanel)
        self.editor = VertexEditor(mesh_panel.primal, self.document, self.history)
        mesh_panel.controls.insertWidget(mesh_panel.controls.count() - 3, self.editor.checkbox)
        self.presentation = PresentationMode(self)

    # ------------------------------------------------------------------ results, CSV, sessions
    def current_panel(self) -> Panel | None:
        panel = self.tabs.currentWidget()
        return panel if isinstance(panel, Panel) else None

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
            view.reset_camera()
        self.cameras.render_all()

    def toggle_parallel(self, checked: bool) -> None:
        self.cameras.set_parallel_projection(checked)

    def toggle_lod(self, checked: bool) -> None:
        self.cameras.lod.restore()
        self.cameras.lod.enabled = checked
        self.settings.setValue("view/fast_interaction", checked)

    def toggle_culling(self, checked: bool) -> None:
        self.cameras.culling.set_enabled(checked)
        self.settings.setValue("view/cull_hidden_faces", checked)
        self.cameras.render_all()

    def toggle_anti_aliasing(self, checked: bool) -> None:
        """View → Anti-aliasing: every view multisamples (or not) from its next frame; the
        choice is kept for the next start."""
        self.cameras.anti_aliasing.set_choice(checked)
        self.settings.setValue("view/anti_aliasing", checked)
        for panel in self.panels:
            for view in panel.views:
                if view.is_created and view.isVisible():
                    view.render()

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
        """Ask before quitting with an edited or repaired mesh that was not saved."""
        answer = QMessageBox.question(
            self,
            "Quit mesh-duality",
            "The mesh was edited or repaired and is not saved. Quit anyway?",
            QMessageBox.StandardButton.Discard | QMessageBox.StandardButton.Cancel,
        )
        return answer == QMessageBox.StandardButton.Discard

    @qt_virtual()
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
