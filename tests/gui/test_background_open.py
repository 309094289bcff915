"""Large files open in a worker thread: the window stays usable, the loaded mesh stays
until the new one is ready, errors show the dialog and Cancel keeps what was there."""

from __future__ import annotations

from pathlib import Path

import pytest

from mesh_duality.core.generators import icosphere
from mesh_duality.core.io import write_mesh

BAD = Path(__file__).resolve().parents[1] / "data" / "bad"


@pytest.fixture
def sphere_file(tmp_path):
    path = tmp_path / "sphere.ply"
    write_mesh(path, icosphere(4))  # 2,562 vertices, 5,120 faces
    return path


def test_background_open_keeps_the_old_mesh_until_the_new_one_is_ready(
    window, wait_jobs, sphere_file
):
    cow = window.document.mesh
    assert window.open_mesh(sphere_file, background=True)
    # results come back through the event loop: nothing has changed yet
    assert window.document.mesh is cow and window.loading == sphere_file
    wait_jobs(window)
    mesh = window.document.mesh
    assert (mesh.n_vertices, mesh.n_faces, mesh.euler_characteristic) == (2562, 5120, 2)
    assert window.document.path == sphere_file and window.loading is None
    assert window.document._dual is not None  # the dual was built in the worker
    assert window.document.dual.barycenters.shape == (5120, 3)  # one per face
    assert "5120 faces" in window.counts_label.text()
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    primal = window.panel(MeshPanel).primal
    assert primal.datasets["surface"].n_cells == 5120


def test_the_datasets_shown_after_a_background_open_were_built_in_the_worker(
    window, wait_jobs, sphere_file, monkeypatch
):
    """The primal surface's and the dual faces' datasets are built in the worker and
    handed over with the mesh: the GUI thread only shows them."""
    import threading

    import mesh_duality.app.gui.panels.mesh_panel as mesh_panel
    import mesh_duality.app.scene.dual as dual_module
    import mesh_duality.app.scene.primal as primal_module
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    built = {"surface": [], "dual faces": []}  # (on the GUI thread?, dataset)

    def recording(name, real):
        def recorded(*args, **kwargs):
            dataset = real(*args, **kwargs)
            built[name].append((threading.current_thread() is threading.main_thread(), dataset))
            return dataset

        return recorded

    surface = recording("surface", primal_module.primal_polydata)
    faces = recording("dual faces", dual_module.dual_polydata)
    for module in (primal_module, mesh_panel):
        monkeypatch.setattr(module, "primal_polydata", surface)
    for module in (dual_module, mesh_panel):
        monkeypatch.setattr(module, "dual_polydata", faces)
    assert window.open_mesh(sphere_file, background=True)
    wait_jobs(window)
    assert window.document.mesh.n_faces == 5120
    panel = window.panel(MeshPanel)
    for name, view, cells in (
        ("surface", panel.primal, 5120),
        ("dual faces", panel.dual_view, 2562),
    ):
        assert [on_gui for on_gui, _ in built[name]] == [False], name
        shown = view.datasets[name]
        assert shown is built[name][0][1] and shown.n_cells == cells
        assert window.document.take_dataset(name) is None  # handed over once


def test_a_prebuilt_dataset_is_taken_once_only_for_its_own_mesh_and_when_built():
    from concurrent.futures import Future

    from mesh_duality.app.gui.document import Document
    from mesh_duality.core.generators import octahedron

    document, mesh, other = Document(), icosphere(1), octahedron()
    document.set_mesh(mesh, datasets={"surface": "surface of the icosphere"})
    assert document.take_dataset("surface") == "surface of the icosphere"
    assert document.take_dataset("surface") is None
    assert document.take_dataset("dual faces") is None  # never given
    document.set_mesh(mesh, datasets={"surface": "surface of the icosphere"})
    document.set_mesh(other)  # a newer mesh: the older one's surface is not its own
    assert document.take_dataset("surface") is None
    # a dataset still being built in a thread: pending, not taken until it is there
    building, failing = Future(), Future()
    document.set_mesh(other, datasets={"dual faces": building, "surface": failing})
    assert document.dataset_pending("dual faces") and document.take_dataset("dual faces") is None
    building.set_result("faces of the octahedron's dual")
    assert not document.dataset_pending("dual faces")
    assert document.take_dataset("dual faces") == "faces of the octahedron's dual"
    failing.set_exception(MemoryError())  # the view then builds its own
    assert not document.dataset_pending("surface") and document.take_dataset("surface") is None


def test_a_bad_file_opened_in_the_background_shows_the_dialog_and_keeps_the_mesh(window, wait_jobs):
    bad = BAD / "bowtie.off"  # two tetrahedra sharing one vertex (tests/data/bad)
    cow = window.document.mesh
    assert window.open_mesh(bad, background=True)
    wait_jobs(window)
    assert window.document.mesh is cow
    assert window.error_dialog is not None and window.error_dialog.isVisible()
    assert "bow-tie" in window.last_error
    assert any(b.text() == "Repair…" for b in window.error_dialog.buttons())
    assert window.loading is None


def test_cancel_keeps_the_loaded_mesh(window, wait_jobs, sphere_file, qtbot, monkeypatch):
    import threading

    import mesh_duality.app.gui.file_actions as file_actions  # where the window calls prepare_mesh

    cow = window.document.mesh
    release = threading.Event()
    prepare = file_actions.prepare_mesh

    def held_prepare(path, progress):
        # the worker finishes only after Cancel, without a progress call that would stop
        # it: its result does arrive, and must be dropped
        assert release.wait(30)
        return prepare(path, lambda fraction: None)

    monkeypatch.setattr(file_actions, "prepare_mesh", held_prepare)
    window.open_mesh(sphere_file, background=True)
    window.cancel_button.click()
    with qtbot.waitSignal(window.runner.signals.done, timeout=30000) as delivered:
        release.set()
    assert delivered.args[0] == "open"  # the stale result reached the GUI thread…
    assert window.document.mesh is cow  # …and was dropped
    assert window.loading is None
    assert "cancelled" in window.statusBar().currentMessage()


def test_large_files_choose_the_background_by_themselves(window, wait_jobs, sphere_file):
    import mesh_duality.app.sizes as sizes

    cow = window.document.mesh
    threshold = sizes.LARGE_FILE_BYTES
    sizes.LARGE_FILE_BYTES = sphere_file.stat().st_size  # (a file of that size or more)
    try:
        assert window.open_mesh(sphere_file)
        assert window.document.mesh is cow  # not yet: it went to the worker
    finally:
        sizes.LARGE_FILE_BYTES = threshold
    wait_jobs(window)
    assert window.document.mesh.n_faces == 5120
