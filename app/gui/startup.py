"""A window at once: the start-up window shown before VTK, PyVista and the mesh are loaded.

Importing the 3D stack (VTK, PyVista, pyvistaqt, matplotlib through PyVista) and reading,
validating and giving the mesh its relations and dual take seconds on a slow machine. The
:class:`StartupWindow` needs only Qt: it shows the main window's frame (title, menus, the
tabs, a placeholder in place of the views and a progress line in the status bar) within a
fraction of a second, while a worker thread imports the heavy modules and prepares the
mesh. When both are ready the real :class:`~app.gui.main_window.MainWindow` takes its place
at the same geometry and draws the mesh; the start-up window closes once the main window
has painted, so the screen is never blank in between.

The mesh's dual is still being built in the worker thread while the window draws the
primal (the document holds a future of it). What the first picture does not need waits
until it is drawn: matplotlib's pyplot and Agg canvas, which PyVista would
import (:mod:`app._compat.imports`), the other tabs (``defer_panels``), and, from
the entry point, the garbage collector (``pause_gc``). This module must not import
numpy, VTK, PyVista or the panels at module level.
"""

from __future__ import annotations

import gc
import importlib
import threading
import time
from collections.abc import Callable
from concurrent.futures import Future
from pathlib import Path

from PySide6.QtCore import QObject, QSettings, Qt, QTimer, Signal
from PySide6.QtGui import QIcon
from PySide6.QtWidgets import QLabel, QMainWindow, QProgressBar, QTabWidget

from ..sizes import LARGE_MESH_FACES, is_large_file

ICON = Path(__file__).resolve().parent.parent / "resources" / "mesh-duality.svg"
TAB_TITLES = (
    "Mesh && dual",
    "Reconstruction",
    "Noise (Fig. 6)",
    "Smoothing (Figs. 7, 9, 10)",
    "Inspector",
    "Claims",
    "Learn",
)
"""The main window's tabs, in order, as its panels title them (shown greyed out until the
views are ready)."""
MENU_TITLES = ("&File", "&Edit", "&View", "&Help")
STAGES = ("loading the 3D engine (VTK, PyVista)", "reading {name}", "showing {name}")
"""The progress line's steps; the bar moves one step per stage."""


PANELS_POLL_MS = 50
"""How often the start-up looks whether the first tab is complete (its dual drawn)."""
PANELS_WAIT = 30.0
"""The longest the other tabs wait for the first tab's dual (seconds)."""
KERNELS_WAIT = 1.0
"""The longest the 3D stack's import waits for numba's (seconds)."""
FIRST_PICTURE_MODULES = (
    "mesh_duality.app.gui.main_window",  # VTK, PyVista, the first tab: slow
    "mesh_duality.app.gui.editing",  # teaching mode (vertex dragging, undo, presentation)
    "mesh_duality.app.gui.history",
    "mesh_duality.app.gui.presentation",
    "vtkmodules.vtkInteractionWidgets",  # what PyVista imports as a view's interactor is made
    "vtkmodules.vtkInteractionStyle",  # (pyvistaqt 0.13 / pyvista 0.45 import it there too)
    "vtkmodules.vtkViewsContext2D",
)
"""What the window imports before its first picture, imported in the start-up's thread: on
the GUI thread, after the hand-over, the last five took 45 ms."""


def _needs_kernels(path: Path | None) -> bool:
    """Whether reading ``path`` will import numba for its kernels (a large file)."""
    return is_large_file(path)


class _Messenger(QObject):
    """Carries the worker thread's news to the GUI thread (queued signals)."""

    stage = Signal(int)
    done = Signal(object)
    failed = Signal(object)


class StartupWindow(QMainWindow):
    """The main window's frame with a progress line; replaced by the real window when ready."""

    def __init__(self, settings: QSettings) -> None:
        super().__init__()
        self.setObjectName("startupWindow")
        self.setWindowTitle("mesh-duality")
        self.setWindowIcon(QIcon(str(ICON)))
        self.resize(1600, 900)
        geometry = settings.value("window/geometry")
        if geometry is not None:
            self.restoreGeometry(geometry)
        for title in MENU_TITLES:
            action = self.menuBar().addMenu(title).addAction("Loading…")
            action.setEnabled(False)
        self.tabs = QTabWidget()
        self.placeholder = QLabel("Loading the 3D views…")
        self.placeholder.setObjectName("startupPlaceholder")
        self.placeholder.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.placeholder.setStyleSheet("color: #555; font-size: 15pt; background: white;")
        for i, title in enumerate(TAB_TITLES):
            page = self.placeholder if i == 0 else QLabel()
            self.tabs.addTab(page, title)
            self.tabs.setTabEnabled(i, i == 0)
        self.setCentralWidget(self.tabs)
        self.stage_label = QLabel("starting…")
        self.stage_label.setObjectName("startupStage")
        self.progress = QProgressBar()
        self.progress.setObjectName("startupProgress")
        self.progress.setRange(0, len(STAGES))
        self.progress.setValue(0)
        self.progress.setFormat("%v / %m")
        self.progress.setMinimumWidth(220)
        self.statusBar().addWidget(self.stage_label, 1)
        self.statusBar().addPermanentWidget(self.progress)
        self.name = "the default mesh"

    def set_stage(self, index: int) -> None:
        """Show stage ``index`` of :data:`STAGES` in the progress line."""
        text = STAGES[index].format(name=self.name)
        self.stage_label.setText(f"{text}…")
        self.placeholder.setText(f"Loading the 3D views…\n\n{text}")
        self.progress.setValue(index)


def _prepare(path: Path | None) -> tuple[Path, object]:
    """Worker thread: read and validate the mesh and give it its relations; its dual is
    left to :func:`_prepare_dual` (the window draws the primal meanwhile).

    Returns ``(path, mesh)``; a mesh error is returned as ``(path, exception)`` so the
    main window reports it the way File → Open does (``dual`` then stays unset)."""
    from ...core.errors import MeshError
    from ..assets import default_mesh_path
    from ..loading import prepare_primal

    path = Path(path) if path is not None else default_mesh_path()
    try:
        return path, prepare_primal(path)
    except MeshError as exc:
        return path, exc


def _prepare_dual(mesh, dual: Future) -> None:
    """Worker thread: the dual of ``mesh`` into ``dual`` (an error goes there too), on one
    core: the GUI thread draws the primal on the other meanwhile, and a parallel pass that
    waited for it took 0.69 s instead of 0.49 s at 1.5·10⁶ faces."""
    from ...core import kernels
    from ..loading import prepare_dual

    kernels.one_thread_here(load=False)  # (a small mesh's start-up never imports numba)
    try:
        dual.set_result(prepare_dual(mesh))
    except BaseException as exc:  # raised again where the GUI reads the dual
        dual.set_exception(exc)


def _prepare_dual_faces(mesh, dual: Future, faces: Future, stack_ready: threading.Event) -> None:
    """Worker thread: the dual view's dataset (:func:`app.scene.dual.dual_polydata`, with
    corners) of a large mesh into ``faces``, once the 3D stack is imported, so the GUI
    thread only shows it (0.2 s at 1,485,824 faces); ``None`` for a smaller mesh (its
    view builds it in a few milliseconds) or when the dual failed."""
    try:
        stack_ready.wait()  # (one thread imports PyVista at a time)
        from ..scene.dual import dual_polydata

        if mesh.n_faces <= LARGE_MESH_FACES or dual.exception() is not None:
            faces.set_result(None)
            return
        faces.set_result(dual_polydata(dual.result(), corners=True))
    except BaseException as exc:  # the view then builds its own (Document.take_dataset)
        faces.set_exception(exc)


class Startup:
    """Show :class:`StartupWindow`, prepare everything in a thread, then hand over.

    ``on_ready(window)`` is called with the shown :class:`MainWindow` (for tests and the
    benchmark).

    ``pause_gc``: no automatic garbage collection until the first picture is drawn (or the
    start-up failed). The imports of VTK, PyVista and matplotlib make about a million
    objects, and Python's collector walks them all in each full collection: about 390
    collections, three of them full, took 0.15 s of the 1.6 s to the first picture, under
    the GIL that both start-up threads need. Cycles made meanwhile are collected
    afterwards, as usual. ``freeze_gc``: once every tab is built, what the start-up made
    is moved out of the collector's reach (:func:`gc.freeze`). A full collection of those
    ~2·10⁵ objects took 86 ms of the GUI thread whenever one fell due (in a slider step,
    for instance); it now walks only what was made since. The price: cyclic garbage the
    start-up left stays. The application's entry point passes ``True`` for both; a
    start-up within a process that manages its own collector (a test run) leaves it
    alone."""

    def __init__(
        self,
        mesh_path: str | Path | None,
        settings: QSettings | None = None,
        on_ready: Callable[[object], None] | None = None,
        pause_gc: bool = False,
        freeze_gc: bool = False,
    ) -> None:
        self.started = time.perf_counter()
        self._freeze_gc = freeze_gc
        self._gc_paused = pause_gc and gc.isenabled()
        if self._gc_paused:
            gc.disable()
        self.settings = settings or QSettings("mesh-duality", "mesh-duality")
        self.mesh_path = Path(mesh_path) if mesh_path else None
        self.on_ready = on_ready
        self.shell = StartupWindow(self.settings)
        if self.mesh_path is not None:
            self.shell.name = self.mesh_path.name
        self.window = None
        self._messenger = _Messenger()
        self._messenger.done.connect(self._hand_over)
        self._messenger.failed.connect(self._crashed)
        self._messenger.stage.connect(self.shell.set_stage)
        self._thread: threading.Thread | None = None

    def start(self) -> None:
        self.shell.show()
        self.shell.set_stage(0)
        self._thread = threading.Thread(target=self._work, name="startup", daemon=True)
        self._thread.start()

    def _work(self) -> None:
        """Import the 3D stack here while another thread reads and prepares the mesh: on
        two cores the two overlap (numpy and the compiled kernels release the GIL). The
        reader goes on with the dual after handing the mesh over."""
        prepared: list = []
        mesh_ready = threading.Event()
        kernels_ready = threading.Event()
        stack_ready = threading.Event()
        dual: Future = Future()
        dual_faces: Future = Future()

        def prepare() -> None:
            try:
                try:
                    if _needs_kernels(self.mesh_path):
                        # numba's import holds the GIL (0.2 s) as the 3D stack's does:
                        # first alone, then the compiled passes beside the 3D stack's
                        from ...core import kernels

                        kernels.load("mesh")
                finally:
                    kernels_ready.set()
                prepared.append(_prepare(self.mesh_path))
            except BaseException as exc:  # reported in the GUI thread, never lost
                prepared.append(exc)
            mesh_ready.set()
            result = prepared[0]
            if isinstance(result, tuple) and not isinstance(result[1], Exception):
                _prepare_dual(result[1], dual)
                _prepare_dual_faces(result[1], dual, dual_faces, stack_ready)

        reader = threading.Thread(target=prepare, name="startup-read", daemon=True)
        reader.start()
        kernels_ready.wait(KERNELS_WAIT)
        try:
            from .._compat.imports import first_picture_imports

            with first_picture_imports():  # without what the first picture does not need
                for name in FIRST_PICTURE_MODULES:
                    importlib.import_module(name)
        except BaseException as exc:
            self._messenger.failed.emit(exc)
            return
        finally:
            stack_ready.set()
        self._messenger.stage.emit(1)
        mesh_ready.wait()
        result = prepared[0]
        if isinstance(result, BaseException):
            self._messenger.failed.emit(result)
            return
        self._messenger.done.emit((*result, dual, dual_faces))

    def _resume_gc(self) -> None:
        if self._gc_paused:
            self._gc_paused = False
            gc.enable()

    def _crashed(self, exc: BaseException) -> None:
        self._resume_gc()
        raise exc

    def _hand_over(self, result: tuple[Path, object, Future, Future]) -> None:
        """GUI thread: the real window at the shell's place, then the mesh drawn in it."""
        try:
            self._show_window(result)
        except BaseException:
            self._resume_gc()  # a bug: never left without a collector
            raise

    def _show_window(self, result: tuple[Path, object, Future, Future]) -> None:
        """The body of :meth:`_hand_over`."""
        from .main_window import MainWindow

        path, prepared, dual, dual_faces = result
        self.shell.set_stage(2)
        self.shell.repaint()
        window = MainWindow(self.settings, defer_panels=True)  # the other tabs follow
        if self.settings.value("window/geometry") is None:
            window.setGeometry(self.shell.geometry())
        self.window = window
        if isinstance(prepared, Exception):
            window.show()
            window._open_failed(path, prepared)  # the dialog, then the default mesh
        else:
            mesh = prepared
            # the mesh first: the first paint of the views draws it (one render each,
            # not an empty one first)
            window._opened(path, mesh, dual, self.started, {"dual faces": dual_faces})
            window.show()
            status = window.statusBar()
            message = status.currentMessage()
            if message:  # set before show, when it could not hide the mesh counts yet
                status.clearMessage()
                status.showMessage(message, 15000)
        # close the frame only after the real window has painted over it
        QTimer.singleShot(0, self._close_shell)

    def _close_shell(self) -> None:
        self._resume_gc()  # the first picture is on screen
        self.shell.close()
        self.shell.deleteLater()
        self._build_panels_once_drawn(time.perf_counter() + PANELS_WAIT)
        if self.on_ready is not None:
            self.on_ready(self.window)

    def _build_panels_once_drawn(self, deadline: float) -> None:
        """The other tabs (their imports in a thread, then one panel per event-loop turn)
        once the first tab is complete: a large mesh's dual view follows its primal, and
        building the panels meanwhile would take the cores and the GIL from it. Built at
        ``deadline`` (a ``perf_counter`` time) in any case, should the dual never come."""
        from .panels.mesh_panel import MeshPanel

        if self.window.panel(MeshPanel).dual_pending() and time.perf_counter() < deadline:
            QTimer.singleShot(PANELS_POLL_MS, lambda: self._build_panels_once_drawn(deadline))
            return
        if self._freeze_gc:
            self.window.panels_built.connect(gc.freeze)
        self.window.build_pending_later()
