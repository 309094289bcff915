"""Large closed meshes skip the faces they turn away from the camera, and look the same."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.app.gui.back_faces import hidden_side
from mesh_duality.core import generators
from mesh_duality.core.mesh import TriMesh

pytestmark = pytest.mark.gui


def _inverted(mesh: TriMesh) -> TriMesh:
    return TriMesh(mesh.points, mesh.faces[:, ::-1])


def test_the_hidden_side_of_closed_open_inverted_and_mixed_meshes():
    sphere = generators.icosphere(2)
    assert hidden_side(sphere) == "back"
    assert hidden_side(_inverted(sphere)) == "front"
    assert hidden_side(generators.grid(4, 4)) is None  # a boundary: its back can be seen
    far = sphere.with_points(sphere.points + 5.0)
    both = TriMesh(
        np.vstack([sphere.points, far.points]),
        np.vstack([sphere.faces, _inverted(far).faces + sphere.n_vertices]),
    )
    assert both.n_components == 2 and hidden_side(both) is None  # one outward, one inward


def _image(view) -> np.ndarray:
    view.plotter.render()
    image = view.plotter.grabFramebuffer()
    ptr = image.constBits()
    return np.array(ptr, copy=True).reshape(image.height(), image.bytesPerLine())


def _culled(view, key: str) -> str | None:
    prop = view.actors[key].GetProperty()
    return "back" if prop.GetBackfaceCulling() else "front" if prop.GetFrontfaceCulling() else None


@pytest.fixture
def large_cow(window, qtbot):
    """The cow counted as large (its 5,804 faces above the threshold), primal and dual drawn."""
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    window.cameras.lod.face_threshold, window.cameras.lod.proxy_faces = 1_000, 800
    panel = window.panel(MeshPanel)
    assert window.open_default()
    qtbot.waitUntil(lambda: not panel.dual_pending(), timeout=5000)
    return panel


def test_a_large_closed_mesh_culls_back_faces_with_the_same_picture(window, large_cow):
    views = {"surface": large_cow.primal, "dual faces": large_cow.dual_view}
    culled = {key: _image(view) for key, view in views.items()}
    assert {key: _culled(view, key) for key, view in views.items()} == {
        "surface": "back",
        "dual faces": "back",
    }
    window.culling_action.trigger()  # View → Cull hidden faces: off
    assert not window.culling_action.isChecked()
    assert window.settings.value("view/cull_hidden_faces", True, bool) is False
    full = {key: _image(view) for key, view in views.items()}
    assert {key: _culled(view, key) for key, view in views.items()} == {
        "surface": None,
        "dual faces": None,
    }
    for key in views:
        assert culled[key].shape == full[key].shape
        assert np.count_nonzero(full[key] != full[key][0, 0]) > 0.05 * full[key].size  # drawn
        # the same picture but for depth ties along the silhouette
        assert np.count_nonzero(culled[key] != full[key]) <= 0.001 * culled[key].size, key
    window.culling_action.trigger()
    _image(large_cow.primal)
    assert _culled(large_cow.primal, "surface") == "back"


def test_culling_stops_while_the_camera_is_inside_the_mesh_bounds(window, large_cow):
    view = large_cow.primal
    _image(view)
    assert _culled(view, "surface") == "back"
    camera = view.plotter.camera
    centre = np.mean(np.reshape(view.actors["surface"].GetBounds(), (3, 2)), axis=1)
    towards = np.subtract(camera.focal_point, camera.position)
    camera.position = tuple(centre)
    camera.focal_point = tuple(centre + towards / np.linalg.norm(towards))
    _image(view)
    assert _culled(view, "surface") is None  # inside, the inner sides are what one sees
    view.plotter.reset_camera()
    _image(view)
    assert _culled(view, "surface") == "back"


def test_small_or_open_meshes_are_never_culled(window, qtbot):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(MeshPanel)
    _image(panel.primal)
    assert _culled(panel.primal, "surface") is None  # the cow at the default threshold
    window.cameras.lod.face_threshold = 100
    window.document.set_mesh(generators.grid(12, 12))  # 288 faces, a boundary
    qtbot.waitUntil(lambda: not panel.dual_pending(), timeout=5000)
    _image(panel.primal)
    assert _culled(panel.primal, "surface") is None


def test_the_proxy_drawn_while_the_camera_moves_is_not_culled(window, large_cow, qtbot):
    from tests.gui.test_interaction_lod import _drag, _release

    lod, view = window.cameras.lod, large_cow.primal
    _drag(view)
    assert (
        lod.active
        and view.actors["surface"].GetMapper().GetInput() is not (view.datasets["surface"])
    )
    _image(view)
    assert _culled(view, "surface") is None  # a vertex-clustered proxy need not be closed
    _release(view)
    qtbot.waitUntil(lambda: not lod.active, timeout=3000)
    _image(view)
    assert _culled(view, "surface") == "back"
