"""Dockable panels (mesh information, messages) and the toolbar of the main window."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mesh_duality.core.generators import icosphere, uv_torus
from mesh_duality.core.io import write_mesh

BAD = Path(__file__).resolve().parents[1] / "data" / "bad"


@pytest.mark.parametrize(
    ("make", "expected"),
    [
        # an icosphere of level 3: V = 10·4³ + 2, E = 30·4³, F = 20·4³; 12 vertices of
        # valence 5 (cyan, 2 ≤ k ≤ 5), all the others 6 (blue)
        (
            lambda: icosphere(3),
            {"vertices": "642", "edges": "1,920", "faces": "1,280",
             "Euler characteristic χ": "2", "genus": "0", "boundary loops": "0",
             "closed": "yes", "Table 1 cyan (2 ≤ k ≤ 5)": "12", "Table 1 blue (k = 6)": "630"},
        ),
        # a 24 × 12 torus: 288 vertices, 576 faces, χ = 0, every valence 6
        (
            lambda: uv_torus(24, 12),
            {"vertices": "288", "faces": "576", "Euler characteristic χ": "0", "genus": "1",
             "Table 1 blue (k = 6)": "288", "Table 1 red (7 ≤ k ≤ 9)": "0"},
        ),
    ],
    ids=["icosphere", "torus"],
)  # fmt: skip
def test_information_panel_shows_the_opened_mesh(window, tmp_path, make, expected):
    path = tmp_path / "mesh.ply"
    write_mesh(path, make())
    window.info_dock.show()
    assert window.open_mesh(path)
    for name, value in expected.items():
        assert window.info_dock.value(name) == value, name
    assert window.info_dock.value("file") == "mesh.ply"


def test_messages_panel_logs_opens_jobs_and_errors(window, wait_jobs):
    assert any("opened" in line and "cow.off" in line for line in window.log_dock.lines())
    window.open_mesh(BAD / "bowtie.off")
    error_lines = [line for line in window.log_dock.lines() if "ERROR" in line]
    assert error_lines and "bow-tie" in error_lines[-1]
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel

    panel = window.panel(ReconstructionPanel)
    window.tabs.setCurrentWidget(panel)
    panel.run()
    wait_jobs(window)
    assert any(
        line.split("  ", 1)[-1].startswith("reconstruction:") for line in window.log_dock.lines()
    )


def test_toolbar_holds_the_file_and_camera_actions(window, qtbot):
    actions = window.toolbar.actions()
    for action in (
        window.open_action,
        window.save_result_action,
        window.reset_action,
        window.link_action,
        window.lod_action,
        *window.preset_actions.values(),
    ):
        assert action in actions  # fmt: skip
    window.preset_actions["+Z"].trigger()
    camera = window.cameras.created_views()[0].plotter.camera
    direction = np.array(camera.position) - np.array(camera.focal_point)
    np.testing.assert_allclose(direction / np.linalg.norm(direction), (0, 0, 1), atol=1e-9)


def test_panels_are_listed_in_the_view_menu_and_remembered(window, qtbot, tmp_path):
    from PySide6.QtCore import QSettings
    from PySide6.QtWidgets import QMenu

    from mesh_duality.app.gui.main_window import MainWindow

    # (menus by their parent: PySide 6.6 deletes the wrapper QAction.menu() returns)
    menus = {m.title(): m for m in window.menuBar().findChildren(QMenu)}
    assert "&View" in menus
    panels = menus["Pa&nels"]
    names = [a.text() for a in panels.actions()]
    assert names == ["Toolbar", "Mesh information", "Messages"]
    assert not window.info_dock.isVisible()  # a first run leaves the room to the views
    window.info_dock.toggleViewAction().trigger()
    assert window.info_dock.isVisible()
    window.close()  # saves the window state
    again = MainWindow(QSettings(window.settings.fileName(), QSettings.Format.IniFormat))
    again.confirm_discard = lambda: True
    qtbot.addWidget(again)
    again.show()
    try:
        assert again.info_dock.isVisible() and not again.log_dock.isVisible()
    finally:
        again.close()


def test_messages_panel_shows_the_newest_line(window, qtbot):
    window.log_dock.show()
    for i in range(60):
        window.log_dock.log(f"line {i}")
    qtbot.wait(50)
    bar = window.log_dock.text.verticalScrollBar()
    assert bar.maximum() > 0 and bar.value() == bar.maximum()
    window.log_dock.hide()
    window.log_dock.log("while hidden")
    window.log_dock.show()
    qtbot.wait(50)
    assert bar.value() == bar.maximum()
    assert window.log_dock.lines()[-1].endswith("while hidden")


def test_a_burst_of_slider_jobs_is_logged_once(window, wait_jobs):
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel

    panel = window.panel(SmoothingPanel)
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    before = len(window.log_dock.lines())
    for k in (11, 12, 13, 14):
        panel.k.set_value(k)
        wait_jobs(window)
    new = window.log_dock.lines()[before:]
    fast = [line for line in new if line.split("  ", 1)[-1].startswith("smoothing:")]
    assert len(fast) <= 1  # four quick steps of the k slider, at most one line
