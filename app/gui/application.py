"""Start the Qt application and show the main window."""

from __future__ import annotations

import os
import sys
from pathlib import Path


def run_application(mesh_path: str | None = None) -> int:
    """Open the main window on ``mesh_path`` (the built-in default when ``None``): a
    start-up window with a progress line first, the real window when VTK and the mesh are
    ready (:mod:`app.gui.startup`)."""
    if sys.platform == "linux" and os.environ.get("WAYLAND_DISPLAY") and os.environ.get("DISPLAY"):
        os.environ.setdefault("QT_QPA_PLATFORM", "xcb")  # VTK renders through GLX/X11
    from PySide6.QtWidgets import QApplication

    from .. import huge_pages
    from .._compat import numba_startup, pyside, qtpy

    huge_pages.avoid_compaction_stalls()  # (done already when started by app.cli.main)
    numba_startup.install()  # (likewise)
    pyside.lighten()  # before the modules that follow Qt are imported (app._compat.pyside)
    qtpy.install()  # before the views import pyvistaqt, which takes Qt through qtpy
    from .startup import Startup

    app = QApplication.instance() or QApplication(sys.argv[:1])
    from . import guard

    guard.install_excepthook()  # a slot's exception: the error dialog and a log line
    app.setApplicationName("mesh-duality")
    app.setOrganizationName("mesh-duality")
    # no garbage collection until the first picture, and none of what the start-up made
    # once every tab is built (see Startup's pause_gc and freeze_gc)
    path = Path(mesh_path) if mesh_path else None
    startup = Startup(path, pause_gc=True, freeze_gc=True)
    startup.start()  # a window at once; the views and the mesh follow
    return app.exec()
