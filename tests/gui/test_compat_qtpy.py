"""pyvistaqt takes its Qt classes through qtpy; app._compat.qtpy answers them lazily.

Fresh processes: which modules an import makes is decided once per process.
"""

from __future__ import annotations

import pytest

from tests.cli_process import python_output

pytestmark = pytest.mark.gui


def test_pyvistaqt_gets_the_pyside6_classes_without_qtpys_star_imports():
    out = python_output(
        """
        import sys
        import PySide6.QtCore, PySide6.QtGui, PySide6.QtOpenGLWidgets, PySide6.QtWidgets
        from mesh_duality.app._compat import qtpy as qtpy_compat
        assert qtpy_compat.install()  # as the window's entry point does, before the views
        import mesh_duality.app.gui.views
        import pyvistaqt.rwi
        core, gui, widgets = (sys.modules[f"qtpy.{n}"] for n in ("QtCore", "QtGui", "QtWidgets"))
        print(type(widgets).__name__)
        print(widgets.QAction is PySide6.QtGui.QAction,
              widgets.QOpenGLWidget is PySide6.QtOpenGLWidgets.QOpenGLWidget,
              widgets.QWidget is PySide6.QtWidgets.QWidget,
              core.Signal is PySide6.QtCore.Signal,
              gui.QSurfaceFormat is PySide6.QtGui.QSurfaceFormat,
              pyvistaqt.rwi.QOpenGLWidget is PySide6.QtOpenGLWidgets.QOpenGLWidget)
        print("QAction" in widgets.__all__, "QWidget" in widgets.__all__)
        try:
            widgets.NoSuchClass
        except AttributeError as exc:
            print("AttributeError", exc)
        # qtpy's own modules did not run: their Qt 5 patches are absent
        print(hasattr(PySide6.QtGui.QFontMetrics, "width"), hasattr(PySide6.QtCore.Qt, "MidButton"))
        """
    ).splitlines()
    assert out[0] == "QtNames"
    assert out[1] == "True True True True True True"
    assert out[2] == "True True"
    assert out[3].startswith("AttributeError") and "NoSuchClass" in out[3]
    assert out[4] == "False False"


def test_a_qtpy_imported_before_is_left_as_it_is():
    out = python_output(
        """
        import sys
        import PySide6.QtWidgets
        import qtpy.QtCore
        from mesh_duality.app._compat import qtpy as qtpy_compat
        print(qtpy_compat.install(), type(sys.modules["qtpy.QtCore"]).__name__)
        """
    ).splitlines()
    assert out == ["False module"]


@pytest.mark.parametrize(("version", "switch"), [("2.5.0", ""), ("2.3.1", ""), ("", "qtpy")])
def test_outside_the_tested_versions_or_switched_off_qtpy_is_left_as_it_is(version, switch):
    import os

    env = dict(os.environ, MESH_DUALITY_NO_COMPAT=switch)
    out = python_output(
        f"""
        import sys
        import PySide6.QtWidgets
        import qtpy
        qtpy.__version__ = {version!r} or qtpy.__version__
        from mesh_duality.app._compat import qtpy as qtpy_compat
        print(qtpy_compat.install(), "qtpy.QtCore" in sys.modules)
        import qtpy.QtCore
        print(type(sys.modules["qtpy.QtCore"]).__name__)
        """,
        env=env,
    ).splitlines()
    assert out == ["False False", "module"]  # qtpy's own modules, imported plainly
