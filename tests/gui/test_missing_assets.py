"""The window opens without its default mesh: one dialog naming the file, no retry loop."""

from __future__ import annotations

import pytest

import mesh_duality.app.assets as assets


@pytest.fixture
def bare_window(qtbot, tmp_path):
    from PySide6.QtCore import QSettings

    from mesh_duality.app.gui.main_window import MainWindow

    settings = QSettings(str(tmp_path / "settings.ini"), QSettings.Format.IniFormat)
    win = MainWindow(settings)
    win.confirm_discard = lambda: True
    qtbot.addWidget(win)
    win.show()
    qtbot.waitExposed(win)
    yield win
    win.runner.wait(30000)
    win.close()


def test_a_missing_default_mesh_is_one_dialog(bare_window, tmp_path, monkeypatch):
    monkeypatch.setattr(assets, "ASSETS_DIR", tmp_path / "not-installed")
    assert not bare_window.open_default()
    assert bare_window.document.mesh is None
    message = bare_window.error_dialog.text()
    assert "'cow.off' is missing" in message and "\n" not in message
    bare_window.error_dialog.close()


def test_an_unreadable_default_mesh_is_not_retried(bare_window, tmp_path, monkeypatch):
    folder = tmp_path / "broken"
    folder.mkdir()
    (folder / "cow.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")  # truncated
    monkeypatch.setattr(assets, "ASSETS_DIR", folder)
    calls = []
    original = bare_window.open_default
    bare_window.open_default = lambda: (calls.append(1), original())[1]
    assert not bare_window.open_mesh(folder / "cow.off")  # the default itself fails
    assert calls == []  # no fall-back to the default that just failed (was a RecursionError)
    assert bare_window.document.mesh is None and "cow.off" in bare_window.error_dialog.text()
    bare_window.error_dialog.close()
