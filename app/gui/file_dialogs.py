"""The window's file dialogs: ask for a file, then act on it; nothing when cancelled."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from PySide6.QtWidgets import QFileDialog, QWidget


def save_dialog(
    parent: QWidget, title: str, name: str, filters: str, action: Callable[[Path], object]
) -> None:
    """A save dialog proposing ``name``; ``action(path)`` on the file chosen."""
    path, _ = QFileDialog.getSaveFileName(parent, title, name, filters)
    if path:
        action(Path(path))


def open_dialog(
    parent: QWidget,
    title: str,
    filters: str,
    action: Callable[[Path], object],
    start: Path | None = None,
) -> None:
    """An open dialog in ``start`` (the current folder by default); ``action(path)`` on the
    file chosen."""
    path, _ = QFileDialog.getOpenFileName(parent, title, str(start or Path.cwd()), filters)
    if path:
        action(Path(path))
