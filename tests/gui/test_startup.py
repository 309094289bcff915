"""Start-up: a window with a progress line at once, then the real window with the mesh."""

from __future__ import annotations

import sys

import pytest
from PySide6.QtCore import QSettings

pytestmark = pytest.mark.gui

PANELS = (
    "MeshPanel",
    "ReconstructionPanel",
    "NoisePanel",
    "SmoothingPanel",
    "InspectorPanel",
    "ClaimsPanel",
    "LearnPanel",
)
"""The window's panels in tab order."""


def _start(qtbot, tmp_path, mesh_path, **options):
    from mesh_duality.app.gui.startup import Startup

    settings = QSettings(str(tmp_path / "settings.ini"), QSettings.Format.IniFormat)
    ready = []
    startup = Startup(mesh_path, settings, on_ready=ready.append, **options)
    startup.start()
    shell = startup.shell
    return startup, shell, ready


def test_the_startup_window_has_menus_tabs_and_a_progress_line(qtbot, tmp_path):
    _startup, shell, ready = _start(qtbot, tmp_path, None)
    qtbot.waitExposed(shell)
    assert [a.text() for a in shell.menuBar().actions()] == ["&File", "&Edit", "&View", "&Help"]
    assert shell.tabs.count() == 7 and shell.tabs.tabText(0) == "Mesh && dual"
    assert shell.stage_label.isVisible() and shell.stage_label.text().endswith("…")
    assert shell.progress.isVisible() and shell.progress.maximum() == 3
    qtbot.waitUntil(lambda: bool(ready), timeout=120000)
    window = ready[0]
    try:
        assert window.isVisible() and not shell.isVisible()
        mesh = window.document.mesh
        assert (mesh.n_vertices, mesh.n_faces) == (2904, 5804)  # the paper's cow
        assert window.document.dual is not None and len(window.document.dual.barycenters) == 5804
        primal = window.cameras.views[0]
        assert primal.datasets["surface"].n_cells == 5804
    finally:
        window.confirm_discard = lambda: True
        window.close()


def test_a_bad_file_at_startup_gives_the_dialog_and_the_default_mesh(qtbot, tmp_path):
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")  # index 7 out of range
    _startup, _shell, ready = _start(qtbot, tmp_path, bad)
    qtbot.waitUntil(lambda: bool(ready), timeout=120000)
    window = ready[0]
    try:
        assert window.last_error is not None and "outside 0..2" in window.last_error
        assert window.document.mesh.n_faces == 5804  # the default mesh instead
    finally:
        window.confirm_discard = lambda: True
        window.close()


@pytest.fixture
def collector_on():
    """The garbage collector on before the test and again after it, whatever it did."""
    import gc

    was = gc.isenabled()
    gc.enable()
    yield gc
    if not was:
        gc.disable()
    else:
        gc.enable()


@pytest.mark.parametrize("bad_file", [False, True])
def test_pause_gc_stops_the_collector_until_the_first_picture(
    qtbot, tmp_path, collector_on, bad_file
):
    gc = collector_on
    path = None
    if bad_file:  # the dialog, then the default mesh: the collector comes back too
        path = tmp_path / "bad.off"
        path.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
    _startup, _shell, ready = _start(qtbot, tmp_path, path, pause_gc=True)
    assert not gc.isenabled()
    qtbot.waitUntil(lambda: bool(ready), timeout=120000)
    window = ready[0]
    try:
        assert gc.isenabled() and window.document.mesh.n_faces == 5804
    finally:
        window.confirm_discard = lambda: True
        window.close()


def test_a_startup_leaves_the_collector_alone_by_default_or_when_it_is_off(
    qtbot, tmp_path, collector_on
):
    gc = collector_on
    _startup, _shell, ready = _start(qtbot, tmp_path, None)
    assert gc.isenabled()  # not asked to pause it
    qtbot.waitUntil(lambda: bool(ready), timeout=120000)
    ready[0].confirm_discard = lambda: True
    ready[0].close()
    gc.disable()  # a process that turned it off itself: it stays off
    _startup, _shell, ready = _start(qtbot, tmp_path, None, pause_gc=True)
    qtbot.waitUntil(lambda: bool(ready), timeout=120000)
    try:
        assert not gc.isenabled()
    finally:
        ready[0].confirm_discard = lambda: True
        ready[0].close()


def test_the_startup_module_needs_only_qt():
    import subprocess

    code = (
        "import sys; import mesh_duality.app.gui.startup; "
        "print(sorted(m for m in ('pyvista', 'vtkmodules', 'matplotlib', 'pyvistaqt') "
        "if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, encoding="utf-8", check=True
    )
    assert out.stdout.strip() == "[]"


@pytest.fixture
def win(deferred_window):
    return deferred_window


def test_a_deferred_window_has_the_same_tabs_and_builds_a_panel_when_its_tab_is_shown(
    qtbot, window, win
):
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel

    full_titles = [window.tabs.tabText(i) for i in range(window.tabs.count())]
    assert [win.tabs.tabText(i) for i in range(win.tabs.count())] == full_titles
    assert len(win.panels) == 1 and len(win.pending_panels()) == 6
    win.tabs.setCurrentIndex(1)  # Reconstruction
    page = win.tabs.currentWidget()
    assert isinstance(page, ReconstructionPanel) and win.tabs.tabText(1) == full_titles[1]
    assert win.panels[1] is page and len(win.pending_panels()) == 5
    qtbot.waitUntil(lambda: not win._running, timeout=60000)
    # built after the mesh was opened, it still shows that mesh once visible
    shown = [ds.n_cells for view in page.views for ds in view.datasets.values()]
    assert win.document.mesh.n_faces in shown


def test_asking_for_a_deferred_panel_builds_it_and_undo_watches_it(qtbot, win):
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel

    panel = win.panel(SmoothingPanel)
    assert win.tabs.widget(3) is panel and win.tabs.currentIndex() == 0
    assert [type(p).__name__ for p in win.panels] == ["MeshPanel", "SmoothingPanel"]
    before = len(win.history.undo_stack)
    panel.set_state({**panel.get_state(), "k": panel.get_state()["k"] + 1})
    win.history.watcher.flush()
    assert len(win.history.undo_stack) == before + 1


def test_deferred_panels_are_all_built_in_the_background(qtbot, win):
    win.build_pending_later()
    qtbot.waitUntil(lambda: not win.pending_panels(), timeout=120000)
    assert [type(p).__name__ for p in win.panels] == list(PANELS)
    assert [win.tabs.widget(i) for i in range(win.tabs.count())] == win.panels
    assert win.tabs.currentIndex() == 0


def test_the_document_waits_for_a_dual_still_being_built_in_a_thread():
    import threading
    from concurrent.futures import Future

    from mesh_duality.app.gui.document import Document
    from mesh_duality.core.dual import dual_mesh
    from mesh_duality.core.generators import octahedron

    mesh = octahedron()
    future: Future = Future()
    document = Document()
    document.set_mesh(mesh, None, future)
    assert document.mesh is mesh and not future.done()
    threading.Timer(0.2, lambda: future.set_result(dual_mesh(mesh))).start()
    dual = document.dual  # blocks until the thread has delivered
    assert len(dual.barycenters) == 8 and document.dual is dual  # one per face, kept


def test_a_session_of_a_deferred_window_holds_every_tab_and_claims_find_pending_tabs(win):
    from mesh_duality.app.gui.panels.claims_panel import ClaimsPanel

    claims = win.panel(ClaimsPanel)
    assert claims._tab_index("smoothing") == 3  # still pending: found by its module
    state = win.session_state()
    assert set(state["panels"]) == set(PANELS)
    assert win.pending_panels() == []


@pytest.mark.slow
def test_the_first_picture_waits_for_neither_pyplot_agg_imports_nor_the_collector(
    tmp_path,
):
    """A fresh process (modules are imported once per process) starts as the app does."""
    import subprocess
    import textwrap

    code = textwrap.dedent(
        f"""
        import gc, sys
        from PySide6.QtCore import QSettings, QTimer
        from PySide6.QtWidgets import QApplication
        from mesh_duality.app._compat import imports as deferred_imports
        from mesh_duality.app.gui.startup import Startup

        app = QApplication(sys.argv[:1])
        seen = {{}}
        names = ("matplotlib.pyplot", "matplotlib.backend_bases")
        hand_over = Startup._hand_over

        def watched(self, result):
            seen["loaded"] = [name for name in names if name in sys.modules]
            seen["collector"] = gc.isenabled()
            before = set(sys.modules)
            hand_over(self, result)
            seen["imported"] = sorted(set(sys.modules) - before)

        Startup._hand_over = watched
        settings = QSettings({str(tmp_path / "s.ini")!r}, QSettings.Format.IniFormat)

        def ready(window):
            def check():
                if deferred_imports.pending():
                    return QTimer.singleShot(50, check)
                import pyvista.plotting.charts as charts
                from matplotlib.backends.backend_agg import FigureCanvasAgg
                print(seen["loaded"], seen["imported"], seen["collector"], gc.isenabled(),
                      charts.FigureCanvasAgg is FigureCanvasAgg,
                      window.document.mesh.n_faces)
                window.close()
                app.quit()
            check()

        startup = Startup(None, settings, on_ready=ready, pause_gc=True)
        startup.start()
        app.exec()
        """
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, encoding="utf-8", timeout=120
    )
    assert out.returncode == 0, out.stderr
    # no import on the GUI thread from the hand-over to the first picture either
    assert out.stdout.strip().splitlines()[-1] == "[] [] False True True 5804"


def test_a_large_meshs_other_tabs_are_built_only_once_its_dual_is_drawn(
    qtbot, tmp_path, monkeypatch
):
    """A large mesh's dual view follows its primal; the other panels (their imports and
    builds) wait for it, then are all built."""
    from mesh_duality.app.gui.main_window import MainWindow
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    monkeypatch.setattr(MeshPanel, "large", lambda self: True)  # the cow counts as large
    calls = []
    build = MainWindow.build_pending_later

    def recording(self):
        calls.append(self.panel(MeshPanel).dual_pending())
        build(self)

    monkeypatch.setattr(MainWindow, "build_pending_later", recording)
    _startup, _shell, ready = _start(qtbot, tmp_path, None)
    qtbot.waitUntil(lambda: bool(ready), timeout=120000)
    window = ready[0]
    try:
        qtbot.waitUntil(lambda: not window.pending_panels(), timeout=120000)
        assert calls == [False]  # once, with the dual already in its view
        assert "dual faces" in window.panel(MeshPanel).dual_view.actors
        assert [type(p).__name__ for p in window.panels] == list(PANELS)
    finally:
        window.confirm_discard = lambda: True
        window.close()


def test_for_a_large_file_numba_is_imported_before_the_3d_stack(qtbot, tmp_path, monkeypatch):
    """numba's import and the 3D stack's both hold the GIL: for a file large enough for
    the compiled kernels the reader imports numba first, then the 3D stack's import
    starts; a small file does not make the 3D stack wait."""
    import mesh_duality.app._compat.imports as deferred
    import mesh_duality.app.gui.startup as startup
    from mesh_duality.core import kernels

    events = []
    load, block = kernels.load, deferred.first_picture_imports

    def load_and_note(name, n_faces=None):
        if n_faces is None:  # the start-up's own load, whatever the size (not a small
            events.append("numba")  # mesh's numpy path, which asks with its size)
        return load(name, n_faces)

    monkeypatch.setattr(kernels, "load", load_and_note)
    monkeypatch.setattr(
        deferred, "first_picture_imports", lambda: events.append("3D stack") or block()
    )
    for size, expected in ((10**12, ["3D stack"]), (0, ["numba", "3D stack"])):
        monkeypatch.setattr("mesh_duality.app.sizes.LARGE_FILE_BYTES", size)
        events.clear()
        cow = startup.Path(__file__).resolve().parents[2] / "assets" / "cow.off"
        _startup, _shell, ready = _start(qtbot, tmp_path, cow)
        qtbot.waitUntil(lambda ready=ready: bool(ready), timeout=120000)
        try:
            assert events[:2] == expected
            assert startup._needs_kernels(cow) == (size == 0)
        finally:
            ready[0].confirm_discard = lambda: True
            ready[0].close()
    assert not startup._needs_kernels(tmp_path / "missing.ply")


def test_the_other_tabs_are_built_even_if_the_dual_never_comes(qtbot, tmp_path, monkeypatch):
    """A dual that failed never reaches its view: the other panels wait for it only up to
    the start-up's bound, then are built."""
    import mesh_duality.app.gui.startup as startup
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    monkeypatch.setattr(MeshPanel, "dual_pending", lambda self: True)
    monkeypatch.setattr(startup, "PANELS_WAIT", 0.3)
    _startup, _shell, ready = _start(qtbot, tmp_path, None)
    qtbot.waitUntil(lambda: bool(ready), timeout=120000)
    window = ready[0]
    try:
        assert window.pending_panels()  # still waiting at first
        qtbot.waitUntil(lambda: not window.pending_panels(), timeout=120000)
        assert [type(p).__name__ for p in window.panels] == list(PANELS)
    finally:
        window.confirm_discard = lambda: True
        window.close()


def test_freeze_gc_freezes_the_collector_once_every_tab_is_built(qtbot, tmp_path, monkeypatch):
    import gc

    from mesh_duality.app.gui.main_window import PendingPanel

    frozen = []

    def freeze():
        window = ready[0]
        pending = [i for i in range(window.tabs.count())
                   if isinstance(window.tabs.widget(i), PendingPanel)]  # fmt: skip
        frozen.append(pending)

    monkeypatch.setattr(gc, "freeze", freeze)  # the test process keeps its collector
    _startup, _shell, ready = _start(qtbot, tmp_path, None, freeze_gc=True)
    qtbot.waitUntil(lambda: bool(ready), timeout=120000)
    try:
        assert frozen == []  # not at the first picture: the other tabs are still coming
        qtbot.waitUntil(lambda: bool(frozen), timeout=60000)
        assert frozen == [[]]  # once, with no tab left to build
    finally:
        ready[0].confirm_discard = lambda: True
        ready[0].close()
    unfrozen = []
    monkeypatch.setattr(gc, "freeze", lambda: unfrozen.append(True))
    _startup, _shell, ready = _start(qtbot, tmp_path, None)
    qtbot.waitUntil(lambda: bool(ready), timeout=120000)
    try:
        qtbot.waitUntil(lambda: not ready[0].pending_panels(), timeout=60000)
        qtbot.wait(100)
        assert unfrozen == []  # by default the collector is left alone
    finally:
        ready[0].confirm_discard = lambda: True
        ready[0].close()


HELD_DUAL_S = 20.0
"""How long the test holds the dual's thread at most (it lets it go after one second of the
event loop; a window that waited for the thread would leave it held this long)."""


def test_a_large_meshs_dual_at_startup_never_holds_the_event_loop(qtbot, tmp_path, monkeypatch):
    """The dual of a large mesh is still being built when its primal is drawn: the window
    answers meanwhile (it looks again later instead of waiting for the thread), and the
    dual view shows the dataset the thread built after the dual, not one of its own."""
    import itertools
    import threading
    import time

    import mesh_duality.app.gui.interaction as interaction
    import mesh_duality.app.gui.panels.mesh_panel as mesh_panel
    import mesh_duality.app.gui.startup as startup_module
    import mesh_duality.app.loading as loading
    import mesh_duality.app.scene.dual as scene_dual
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    monkeypatch.setattr(MeshPanel, "large", lambda self: True)  # the cow counts as large
    monkeypatch.setattr(interaction, "FACE_THRESHOLD", 0)
    monkeypatch.setattr(startup_module, "LARGE_MESH_FACES", 0)  # for the start-up's thread too
    # the dual's thread works until the test lets it go (what a 10⁶-face dual costs, and
    # more): a window that waited for the thread would not turn its loop until then
    release = threading.Event()
    build_dual, build_faces = loading.prepare_dual, scene_dual.dual_polydata
    monkeypatch.setattr(
        loading, "prepare_dual", lambda mesh: (release.wait(HELD_DUAL_S), build_dual(mesh))[1]
    )
    built = []  # (on the GUI thread?, dataset)

    def recorded(*args, **kwargs):
        dataset = build_faces(*args, **kwargs)
        built.append((threading.current_thread() is threading.main_thread(), dataset))
        return dataset

    monkeypatch.setattr(scene_dual, "dual_polydata", recorded)
    monkeypatch.setattr(mesh_panel, "dual_polydata", recorded)
    _startup, _shell, ready = _start(qtbot, tmp_path, None)
    qtbot.waitUntil(lambda: bool(ready), timeout=120000)
    window = ready[0]
    try:
        panel = window.panel(MeshPanel)
        assert panel.dual_pending()  # the primal is on screen, the dual still to come
        ticks = [time.perf_counter()]
        while ticks[-1] - ticks[0] < 1.0:  # one second of the loop while the dual is held
            qtbot.wait(10)
            ticks.append(time.perf_counter())
        assert panel.dual_pending()
        release.set()
        while panel.dual_pending() and ticks[-1] - ticks[0] < 2 * HELD_DUAL_S:
            qtbot.wait(10)
            ticks.append(time.perf_counter())
        assert not panel.dual_pending()
        # The longest the event loop went without a turn. A window that waits for the
        # dual's thread goes without one until the release, or for HELD_DUAL_S when its
        # wait is where the release would come from; a turn delayed by a busy machine, or
        # the dual's own render once it is there, takes a fraction of a second: the margin
        # between the two is wide, not a speed check.
        assert max(b - a for a, b in itertools.pairwise(ticks)) < HELD_DUAL_S / 4
        assert [on_gui for on_gui, _ in built] == [False]
        shown = panel.dual_view.datasets["dual faces"]
        assert shown is built[0][1] and shown.n_cells == 2904
    finally:
        window.confirm_discard = lambda: True
        window.close()
