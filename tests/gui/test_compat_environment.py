"""The library leaves the process as it found it: ``import mesh_duality.app`` sets no
environment variable and applies no patch; QT_API is set (unless the user set it) only
where the GUI's views first import qtpy; and app._compat's switch, by name."""

from __future__ import annotations

import os

import pytest

from tests.cli_process import python_output

pytestmark = pytest.mark.slow


def test_importing_the_application_changes_neither_the_environment_nor_the_importers():
    env = {k: v for k, v in os.environ.items() if k not in ("QT_API", "MESH_DUALITY_NO_COMPAT")}
    out = python_output(
        """
        import os, sys
        environ, finders = dict(os.environ), list(sys.meta_path)
        import mesh_duality.app, mesh_duality.app.cli
        print(dict(os.environ) == environ, sys.meta_path == finders,
              [m for m in ("qtpy", "pyvistaqt", "PySide6") if m in sys.modules])
        """,
        env=env,
    )
    assert out == "True True []"


@pytest.mark.gui
@pytest.mark.parametrize(("given", "expected"), [(None, "pyside6"), ("PySide6", "pyside6")])
def test_qt_api_is_set_where_the_views_import_qtpy_and_a_users_choice_wins(given, expected):
    """(qtpy itself then writes the binding it took back to QT_API, in lower case.)"""
    env = {k: v for k, v in os.environ.items() if k != "QT_API"}
    if given:
        env["QT_API"] = given
    out = python_output(
        """
        import os
        import mesh_duality.app.gui.application, mesh_duality.app.gui.startup
        before = os.environ.get("QT_API")
        import mesh_duality.app.gui.views
        import qtpy
        print(before, os.environ["QT_API"], qtpy.API_NAME)
        """,
        env=env,
    ).split()
    assert out == [str(given), expected, "PySide6"]


def test_the_switch_turns_off_all_patches_or_those_named(monkeypatch):
    from mesh_duality.app._compat import enabled

    for value, expected in [
        ("", (True, True, True)),
        ("1", (False, False, False)),
        ("yes", (False, False, False)),
        ("pyvistaqt", (True, False, True)),
        ("qtpy, pyvistaqt", (True, False, False)),
        ("imports", (True, True, True)),
    ]:
        monkeypatch.setenv("MESH_DUALITY_NO_COMPAT", value)
        assert (enabled(), enabled("pyvistaqt"), enabled("qtpy")) == expected, value
    monkeypatch.setenv("MESH_DUALITY_NO_COMPAT", "imports")
    assert not enabled("imports") and enabled("pyvistaqt")


def test_vtk_files_are_read_and_refused_without_pyvistas_vtk_verbosity(tmp_path, monkeypatch):
    """pyvista before 0.45 has no ``vtk_verbosity``: app.meshio_vtk silences VTK's log
    through vtkLogger instead, and restores its level."""
    import numpy as np
    import pyvista as pv
    from vtkmodules.vtkCommonCore import vtkLogger

    from mesh_duality.app import meshio_vtk
    from mesh_duality.core.errors import MeshFileError
    from mesh_duality.core.io import PolygonMesh

    monkeypatch.delattr(pv, "vtk_verbosity")
    level = vtkLogger.GetCurrentVerbosityCutoff()
    points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    faces = np.array([0, 1, 2, 0, 2, 3], dtype=np.int64)
    mesh = PolygonMesh(points, np.array([0, 3, 6], dtype=np.int64), faces, None)
    path = tmp_path / "two.vtk"
    meshio_vtk.write_vtk(path, mesh, {}, {})
    read, _, _ = meshio_vtk.read_vtk(path)
    assert read.n_faces == 2 and np.array_equal(read.points, points)
    broken = tmp_path / "broken.vtk"
    broken.write_bytes(path.read_bytes()[:-40])
    with pytest.raises(MeshFileError):
        meshio_vtk.read_vtk(broken)
    assert vtkLogger.GetCurrentVerbosityCutoff() == level
