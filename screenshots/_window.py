"""What every screenshot script starts with: the real main window, 1600×900, fresh settings."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QApplication


def open_window():
    """``(app, window)``: a shown MainWindow on the default mesh (None if that failed)."""
    from app.gui.main_window import MainWindow

    app = QApplication.instance() or QApplication(sys.argv[:1])
    tmp = Path(tempfile.mkdtemp())
    window = MainWindow(QSettings(str(tmp / "settings.ini"), QSettings.Format.IniFormat))
    window.resize(1600, 900)
    window.show()
    return app, (window if window.open_default() else None)
