"""The window on the plain path: with ``MESH_DUALITY_NO_COMPAT=1`` no patch of
``app._compat`` is applied, and the window still opens and draws the cow.

A fresh process (the patches are process-wide and are decided when the modules are first
imported), started through the window's entry point (``run_application``) on this test's
Xvfb display (pytest-xvfb sets ``DISPLAY``)."""

from __future__ import annotations

import json
import os

import pytest

from tests.cli_process import python_output

pytestmark = [pytest.mark.gui, pytest.mark.slow]

CHILD = """
import json, os, sys, types
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication
import mesh_duality.app.gui.startup as startup

seen = {}
init = startup.Startup.__init__


def ready(window):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(MeshPanel)
    if panel.dual_pending() or window.pending_panels():
        return QTimer.singleShot(50, lambda: ready(window))
    primal = panel.primal.actors["surface"].GetMapper().GetInput()
    dual = panel.dual_view.actors["dual faces"].GetMapper().GetInput()
    seen["primal"] = [primal.GetNumberOfCells(), primal.GetNumberOfPoints()]
    seen["dual"] = [dual.GetNumberOfCells(), dual.GetNumberOfPoints()]
    seen["mesh"] = [window.document.mesh.n_faces, window.document.mesh.n_vertices]
    seen["rendered"] = [
        not view.plotter.render_window.GetNeverRendered()
        for view in (panel.primal, panel.dual_view)
    ]
    image = panel.primal.plotter.grabFramebuffer()  # what the widget shows
    seen["colours"] = len({image.pixel(x, y) for x in range(0, image.width(), 7)
                           for y in range(0, image.height(), 7)})
    # nothing patched: every library as its plain import left it
    import pyvista.plotting.colors as colors
    from pyvistaqt import rwi
    from mesh_duality.app._compat import imports, numba_startup
    from mesh_duality.app.gui import views

    feature = sys.modules["shibokensupport.feature"]
    seen["plain"] = {
        "pyside": not hasattr(feature._mod_uses_pyside, "pyside_own"),
        "qtpy": all(type(sys.modules[f"qtpy.{n}"]) is types.ModuleType
                    for n in ("QtCore", "QtGui", "QtWidgets")),
        "pyvistaqt": "_blit" not in views._Interactor.__dict__ and rwi.GL_LINEAR == 0x2601,
        "imports": type(colors.plt) is types.ModuleType and not imports.pending(),
        "numba_startup": not any(
            isinstance(f, numba_startup._NumbaHook) for f in sys.meta_path
        ) and not getattr(
            getattr(sys.modules.get("numba.core.caching"), "Cache", None),
            "_loads_without_refresh", False,
        ),
    }
    print(json.dumps(seen))
    window.confirm_discard = lambda: True
    window.close()
    QApplication.instance().quit()


def with_ready(self, *args, **kwargs):
    init(self, *args, **kwargs)
    self.on_ready = ready


startup.Startup.__init__ = with_ready
from mesh_duality.app.gui.application import run_application

sys.exit(run_application(None))
"""


@pytest.mark.parametrize("switch", ["1", ""], ids=["every patch off", "every patch on"])
def test_the_window_opens_and_draws_the_cow_without_any_patch(tmp_path, switch):
    """With every patch on, the same checks of the libraries' state all say "patched": they
    see the difference that the plain path must not have."""
    env = dict(os.environ, MESH_DUALITY_NO_COMPAT=switch, XDG_CONFIG_HOME=str(tmp_path))
    env.pop("QT_API", None)
    assert env.get("DISPLAY"), "pytest-xvfb gives this test a display"
    seen = json.loads(python_output(CHILD, env=env, timeout=240).splitlines()[-1])
    assert seen["mesh"] == [5804, 2904]  # the cow
    assert seen["primal"] == [5804, 2904]  # the primal view's PolyData: every face
    dual_faces, dual_points = seen["dual"]
    assert dual_faces > 0 and dual_points > 0  # the dual view's dataset
    assert seen["rendered"] == [True, True]
    assert seen["colours"] > 3  # more than the background: a mesh on it
    plain = switch == "1"
    assert seen["plain"] == {
        **dict.fromkeys(("pyside", "qtpy", "pyvistaqt", "numba_startup"), plain),
        "imports": True,  # patched or not: once drawn, the real pyplot is bound everywhere
    }
