"""File → Export animation… and File → Export web page… in the real window."""

from __future__ import annotations

import re

import numpy as np
import pytest
from PIL import Image, ImageSequence

pytestmark = pytest.mark.gui


def _tab(window, wait_jobs, name: str):
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel

    panel = window.panel({"reconstruction": ReconstructionPanel, "smoothing": SmoothingPanel}[name])
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    return panel


def test_reconstruction_tab_exports_its_replay_as_a_gif(window, wait_jobs, tmp_path, qtbot):
    from mesh_duality.app.gui import share_actions

    texts = [a.text() for a in window.menuBar().actions()[0].menu().actions()]
    assert "Export &animation…" in texts and "Export &web page…" in texts

    _tab(window, wait_jobs, "reconstruction")
    assert share_actions.animation_kind(window) == "reconstruction"
    options = share_actions.animation_options(window, "reconstruction")
    assert options == {"mode": "newest faces", "method": "auto"}  # the tab's defaults
    mesh = window.document.mesh
    out = tmp_path / "rec.gif"
    job = share_actions.export_animation(
        window, out, "reconstruction", size=(320, 240), fps=4, seconds=1
    )
    results: list[bool] = []
    job.finished.connect(results.append)
    qtbot.waitUntil(lambda: bool(results), timeout=120000)
    assert results == [True], job.errors
    with Image.open(out) as image:
        frames = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(image)]
    assert len(frames) == 4 and frames[0].shape == (240, 320, 3)  # 4 fps × 1 s
    assert not np.array_equal(frames[0], frames[-1])  # the propagation advanced
    # the first frame shows the pale ghost of the whole mesh (a translucent actor, drawn
    # off-screen inside the GUI's process), the last the visited faces over the same area
    ghost = (frames[0][48:].min(axis=2) < 235).mean()
    f = frames[-1][48:].astype(float)
    visited = ((f.max(axis=2) - f.min(axis=2)) > 0.3 * np.maximum(f.max(axis=2), 1)).mean()
    assert ghost > 0.1 and abs(visited - ghost) < 0.1 * ghost
    assert window.document.mesh is mesh
    assert "saved" in window.statusBar().currentMessage()


def test_cancel_writes_nothing(window, wait_jobs, tmp_path, qtbot):
    from PySide6.QtCore import Qt

    from mesh_duality.app.gui import share_actions

    _tab(window, wait_jobs, "smoothing")
    options = share_actions.animation_options(window, "smoothing")
    assert options["iterations"] == 10 and options["noise"] == ("normal", 0.3)  # the tab's
    (tmp_path / "out").mkdir()
    out = tmp_path / "out" / "rec.mp4"
    # another tab's replay: the defaults; 300 frames, each a new step of eq. (3)
    job = share_actions.export_animation(
        window, out, "reconstruction", size=(320, 240), fps=15, seconds=20
    )
    results: list[bool] = []
    job.finished.connect(results.append)
    qtbot.waitUntil(lambda: job.dialog.value() >= 1, timeout=120000)  # the first frame
    from PySide6.QtWidgets import QPushButton

    qtbot.mouseClick(job.dialog.findChild(QPushButton), Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: bool(results), timeout=60000)
    assert results == [False] and job.cancelled
    assert not out.exists() and not list(out.parent.iterdir())  # no temporary file either
    assert "cancelled" in window.statusBar().currentMessage()


def test_web_page_carries_the_table1_counts_and_refuses_a_too_large_mesh(
    window, tmp_path, monkeypatch
):
    from mesh_duality.app.gui import share_actions
    from mesh_duality.app.share import web_page

    mesh = window.document.mesh
    out = tmp_path / "cow.html"
    assert share_actions.export_web_page(window, out)
    text = out.read_text(encoding="utf-8")
    # Table 1 classes from the faces alone: k = faces around a vertex
    k = np.bincount(np.asarray(mesh.faces).ravel(), minlength=mesh.n_vertices)
    expected = {
        "yellow": int((k == 1).sum()),
        "cyan": int(((k >= 2) & (k <= 5)).sum()),
        "blue": int((k == 6).sum()),
        "red": int(((k >= 7) & (k <= 9)).sum()),
        "black": int((k >= 10).sum()),
    }
    for name, count in expected.items():
        assert re.search(rf"{name}: [^<]*<b>{count}</b>", text), name
    assert f"{mesh.n_faces} faces" in text
    # above the limit: a dialog, and the mesh stays
    monkeypatch.setattr(web_page, "MAX_FACES", 1000)
    big = tmp_path / "big.html"
    assert not share_actions.export_web_page(window, big)
    assert "above the web page's limit of 1000" in window.last_error
    assert window.error_dialog.isVisible()
    window.error_dialog.close()
    assert window.document.mesh is mesh and not big.exists()
